// `atelier`: a small static launcher for atelier-bin (the real program, in the same directory).
// It turns on glibc's transparent-huge-page malloc tunable before atelier-bin starts, because
// the tunable is read only at process start. Fresh pages are the main cold-start cost on the VMs
// Atelier runs on (about 10 us per 4 KiB fault: llvmpipe's framebuffers, its JIT, Assimp's
// import), and 2 MiB pages cut the faults about four times: a cold `atelier render` 0.38 ->
// 0.20 s (docs/PERFORMANCE.md). A launcher rather than a re-exec of atelier-bin itself: starting
// atelier-bin (30 shared libraries) twice would cost ~25 ms; this one starts in ~1 ms.
// The tunable is left alone when THP is off or always on in the kernel, when GLIBC_TUNABLES
// already mentions it, or when ATELIER_HUGE_PAGES=0.
#define _GNU_SOURCE
#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static const char kTunable[] = "glibc.malloc.hugetlb=1";

static int kernelHugePagesOnRequest(void) {
  FILE* f = fopen("/sys/kernel/mm/transparent_hugepage/enabled", "r");
  if (!f) return 0;
  char modes[128] = "";
  const int found = fgets(modes, sizeof modes, f) && strstr(modes, "[madvise]");
  fclose(f);
  return found;
}

static void preferHugePages(void) {
  const char* optOut = getenv("ATELIER_HUGE_PAGES");
  if (optOut && strcmp(optOut, "0") == 0) return;
  const char* tunables = getenv("GLIBC_TUNABLES");
  if (tunables && strstr(tunables, "glibc.malloc.hugetlb")) return;  // the user chose
  if (!kernelHugePagesOnRequest()) return;
  if (!tunables || !*tunables) {
    setenv("GLIBC_TUNABLES", kTunable, 1);
    return;
  }
  char value[4096];
  if (snprintf(value, sizeof value, "%s:%s", tunables, kTunable) < (int)sizeof value)
    setenv("GLIBC_TUNABLES", value, 1);
}

int main(int argc, char** argv) {
  (void)argc;
  char path[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", path, sizeof path - 16);
  if (n <= 0) {
    fprintf(stderr, "atelier: internal error: cannot read /proc/self/exe: %s\n", strerror(errno));
    return 1;
  }
  path[n] = '\0';
  char* slash = strrchr(path, '/');
  strcpy(slash ? slash + 1 : path, "atelier-bin");
  preferHugePages();
  execv(path, argv);
  fprintf(stderr, "atelier: internal error: cannot run %s: %s\n", path, strerror(errno));
  return 1;
}
