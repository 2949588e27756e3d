#include "atelier/importers/sandbox.hpp"

#include <fcntl.h>
#include <linux/landlock.h>
#include <seccomp.h>
#include <sys/ioctl.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace atelier::engine {

namespace {

int landlockAbi() {
  const long abi =
      syscall(SYS_landlock_create_ruleset, nullptr, 0, LANDLOCK_CREATE_RULESET_VERSION);
  return abi < 0 ? 0 : static_cast<int>(abi);
}

void setLimit(int resource, rlim_t value) {
  const rlimit r{value, value};
  setrlimit(resource, &r);
}

// Read-only access below `root`; every other file-system access this ABI knows is denied.
bool restrictFiles(const std::filesystem::path& root, int abi, std::string& notes) {
  std::uint64_t handled =
      LANDLOCK_ACCESS_FS_EXECUTE | LANDLOCK_ACCESS_FS_WRITE_FILE | LANDLOCK_ACCESS_FS_READ_FILE |
      LANDLOCK_ACCESS_FS_READ_DIR | LANDLOCK_ACCESS_FS_REMOVE_DIR | LANDLOCK_ACCESS_FS_REMOVE_FILE |
      LANDLOCK_ACCESS_FS_MAKE_CHAR | LANDLOCK_ACCESS_FS_MAKE_DIR | LANDLOCK_ACCESS_FS_MAKE_REG |
      LANDLOCK_ACCESS_FS_MAKE_SOCK | LANDLOCK_ACCESS_FS_MAKE_FIFO | LANDLOCK_ACCESS_FS_MAKE_BLOCK |
      LANDLOCK_ACCESS_FS_MAKE_SYM;
#ifdef LANDLOCK_ACCESS_FS_REFER
  if (abi >= 2) handled |= LANDLOCK_ACCESS_FS_REFER;
#endif
#ifdef LANDLOCK_ACCESS_FS_TRUNCATE
  if (abi >= 3) handled |= LANDLOCK_ACCESS_FS_TRUNCATE;
#endif
  landlock_ruleset_attr attr{};
  attr.handled_access_fs = handled;
  const int ruleset = static_cast<int>(syscall(SYS_landlock_create_ruleset, &attr, sizeof attr, 0));
  if (ruleset < 0) {
    notes += "landlock: cannot create a ruleset (" + std::string(std::strerror(errno)) + "); ";
    return false;
  }
  landlock_path_beneath_attr beneath{};
  beneath.allowed_access = LANDLOCK_ACCESS_FS_READ_FILE | LANDLOCK_ACCESS_FS_READ_DIR;
  beneath.parent_fd = open(root.c_str(), O_PATH | O_CLOEXEC);
  bool ok = beneath.parent_fd >= 0 &&
            syscall(SYS_landlock_add_rule, ruleset, LANDLOCK_RULE_PATH_BENEATH, &beneath, 0) == 0 &&
            syscall(SYS_landlock_restrict_self, ruleset, 0) == 0;
  if (!ok) notes += "landlock: " + std::string(std::strerror(errno)) + "; ";
  if (beneath.parent_fd >= 0) close(beneath.parent_fd);
  close(ruleset);
  return ok;
}

// What a model import does: memory, reading (and stat-ing, seeking, mapping) files it may
// open, writing its result to descriptors it already has, time, exiting. Calls that name a
// process (signals, limits, affinity) are allowed on this process alone: seccomp compares the
// pid argument. Nothing else (ptrace, process_vm_*, kcmp, personality, keyctl, bpf,
// userfaultfd, unshare, mount, sockets, exec, fork) is reachable.
bool allowImportCalls(std::string& notes) {
  scmp_filter_ctx ctx = seccomp_init(SCMP_ACT_ERRNO(EPERM));
  if (!ctx) {
    notes += "seccomp: cannot initialise; ";
    return false;
  }
  const int allowed[] = {
      SCMP_SYS(read),          SCMP_SYS(pread64),
      SCMP_SYS(readv),         SCMP_SYS(write),
      SCMP_SYS(writev),        SCMP_SYS(close),
      SCMP_SYS(fstat),         SCMP_SYS(newfstatat),
      SCMP_SYS(stat),          SCMP_SYS(lstat),
      SCMP_SYS(statx),         SCMP_SYS(lseek),
      SCMP_SYS(getdents64),    SCMP_SYS(readlink),
      SCMP_SYS(readlinkat),    SCMP_SYS(access),
      SCMP_SYS(faccessat),     SCMP_SYS(faccessat2),
      SCMP_SYS(getcwd),        SCMP_SYS(mmap),
      SCMP_SYS(munmap),        SCMP_SYS(mremap),
      SCMP_SYS(mprotect),      SCMP_SYS(madvise),
      SCMP_SYS(brk),           SCMP_SYS(futex),
      SCMP_SYS(rt_sigaction),  SCMP_SYS(rt_sigprocmask),
      SCMP_SYS(rt_sigreturn),  SCMP_SYS(sigaltstack),
      SCMP_SYS(clock_gettime), SCMP_SYS(clock_nanosleep),
      SCMP_SYS(nanosleep),     SCMP_SYS(gettimeofday),
      SCMP_SYS(getpid),        SCMP_SYS(gettid),
      SCMP_SYS(getrandom),     SCMP_SYS(sched_yield),
      SCMP_SYS(getrlimit),     SCMP_SYS(exit),
      SCMP_SYS(exit_group),    SCMP_SYS(uname),
      SCMP_SYS(sysinfo),       SCMP_SYS(membarrier),
  };
  bool ok = true;
  for (int call : allowed) ok = ok && seccomp_rule_add(ctx, SCMP_ACT_ALLOW, call, 0) == 0;
  const auto self = static_cast<scmp_datum_t>(getpid());
  // abort() raises with tgkill(getpid(), gettid(), ...); limits and affinity are read as 0/self.
  ok = ok &&
       seccomp_rule_add(ctx, SCMP_ACT_ALLOW, SCMP_SYS(tgkill), 1, SCMP_A0(SCMP_CMP_EQ, self)) == 0;
  for (scmp_datum_t pid : {scmp_datum_t{0}, self}) {
    ok = ok && seccomp_rule_add(ctx, SCMP_ACT_ALLOW, SCMP_SYS(prlimit64), 1,
                                SCMP_A0(SCMP_CMP_EQ, pid)) == 0;
    ok = ok && seccomp_rule_add(ctx, SCMP_ACT_ALLOW, SCMP_SYS(sched_getaffinity), 1,
                                SCMP_A0(SCMP_CMP_EQ, pid)) == 0;
  }
  // Files are opened for reading only (Landlock says where; this holds without it too): no
  // creating, truncating or writing, so a kernel without Landlock still loses no file.
  constexpr scmp_datum_t kWriting = O_ACCMODE | O_CREAT | O_TRUNC | O_APPEND;
  ok = ok && seccomp_rule_add(ctx, SCMP_ACT_ALLOW, SCMP_SYS(openat), 1,
                              SCMP_A2(SCMP_CMP_MASKED_EQ, kWriting, 0)) == 0;
  ok = ok && seccomp_rule_add(ctx, SCMP_ACT_ALLOW, SCMP_SYS(open), 1,
                              SCMP_A1(SCMP_CMP_MASKED_EQ, kWriting, 0)) == 0;
  // fcntl for flags and locks on its own descriptors, not F_SETOWN (signals to others).
  for (scmp_datum_t cmd : {F_GETFD, F_SETFD, F_GETFL, F_SETFL, F_DUPFD, F_DUPFD_CLOEXEC})
    ok = ok &&
         seccomp_rule_add(ctx, SCMP_ACT_ALLOW, SCMP_SYS(fcntl), 1, SCMP_A1(SCMP_CMP_EQ, cmd)) == 0;
  // ioctl only as isatty() asks (stdio's buffering); no terminal injection, no device control.
  ok = ok && seccomp_rule_add(ctx, SCMP_ACT_ALLOW, SCMP_SYS(ioctl), 1,
                              SCMP_A1(SCMP_CMP_EQ, scmp_datum_t{TCGETS})) == 0;
  ok = ok && seccomp_load(ctx) == 0;
  if (!ok) notes += "seccomp: cannot load the filter; ";
  seccomp_release(ctx);
  return ok;
}

}  // namespace

SandboxReport probeSandbox() {
  SandboxReport r;
  r.landlock = landlockAbi() > 0;
  r.seccomp = true;  // libseccomp is linked; the kernel's seccomp is checked when loading
  if (!r.landlock) r.notes = "landlock: not supported by this kernel; ";
  return r;
}

SandboxReport enterSandbox(const std::filesystem::path& readRoot, const SandboxLimits& limits) {
  SandboxReport r;
  // A sanitizer build's runtime reserves terabytes of shadow address space, so RLIMIT_AS
  // would stop it at its first allocation: the import's heap budget (and RLIMIT_CPU) still
  // hold there. Release builds always get it.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  if (limits.addressSpaceBytes) r.notes += "RLIMIT_AS: left out in a sanitizer build; ";
#else
  if (limits.addressSpaceBytes) setLimit(RLIMIT_AS, limits.addressSpaceBytes);
#endif
  setLimit(RLIMIT_CPU, static_cast<rlim_t>(limits.cpuSeconds));
  setLimit(RLIMIT_NOFILE, static_cast<rlim_t>(limits.openFiles));
  setLimit(RLIMIT_FSIZE, 0);  // no file is written (the result goes to a pipe)
  setLimit(RLIMIT_CORE, 0);
  prctl(PR_SET_NO_NEW_PRIVS, 1, 0, 0, 0);
  const int abi = landlockAbi();
  if (abi > 0)
    r.landlock = restrictFiles(readRoot, abi, r.notes);
  else
    r.notes += "landlock: not supported by this kernel; ";
  r.seccomp = allowImportCalls(r.notes);
  return r;
}

}  // namespace atelier::engine
