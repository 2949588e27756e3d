#include "huge_pages.hpp"

#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>

namespace atelier::cli {

namespace {

constexpr const char* kTunable = "glibc.malloc.hugetlb=1";

bool kernelHugePagesOnRequest() {
  std::ifstream in("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string modes;
  std::getline(in, modes);
  return modes.find("[madvise]") != std::string::npos;
}

}  // namespace

void restartWithHugePages(char** argv) {
  const char* optOut = std::getenv("ATELIER_HUGE_PAGES");
  if (optOut && std::strcmp(optOut, "0") == 0) return;
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  // Present in any form (even =0): the user chose, and this also stops a second restart.
  if (tunables && std::strstr(tunables, "glibc.malloc.hugetlb")) return;
  if (!kernelHugePagesOnRequest()) return;
  const std::string value =
      tunables && *tunables ? std::string(tunables) + ":" + kTunable : std::string(kTunable);
  if (setenv("GLIBC_TUNABLES", value.c_str(), 1) != 0) return;
  execv("/proc/self/exe", argv);
  // Only reached when the exec failed: carry on in this process with the ordinary page size.
  if (tunables)
    setenv("GLIBC_TUNABLES", tunables, 1);
  else
    unsetenv("GLIBC_TUNABLES");
}

}  // namespace atelier::cli
