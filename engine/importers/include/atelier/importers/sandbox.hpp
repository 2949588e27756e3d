#pragma once
// Confinement for a process that parses untrusted model files: resource limits, no new
// privileges, file-system reads limited to one directory tree (Landlock, where the kernel has
// it) and a system-call allow-list (seccomp). Applied by the import worker's child before it
// opens the model; irreversible.
#include <cstddef>
#include <filesystem>
#include <string>

namespace atelier::engine {

struct SandboxLimits {
  std::size_t addressSpaceBytes = std::size_t{4} << 30;  // RLIMIT_AS; 0 = leave it
  int cpuSeconds = 30;                                   // RLIMIT_CPU (then SIGXCPU/SIGKILL)
  int openFiles = 64;                                    // RLIMIT_NOFILE
};

struct SandboxReport {
  bool landlock = false;  // file-system confinement in force
  bool seccomp = false;   // the allow-list in force
  std::string notes;      // why a part is missing ("landlock: not supported by this kernel")
};

// Confines the calling (single-threaded) process: rlimits (address space, CPU, open files, no
// file writes, no core dumps), PR_SET_NO_NEW_PRIVS, Landlock read-only access to `readRoot`
// and nothing else, then seccomp allowing only what an import needs (memory, reading files,
// writing to already open descriptors, exiting); other calls fail with EPERM (no sockets, no
// exec, no new processes). Parts the kernel lacks are skipped and named in the report.
SandboxReport enterSandbox(const std::filesystem::path& readRoot, const SandboxLimits& limits);

// What enterSandbox would get on this kernel (health reports it), without confining anyone.
SandboxReport probeSandbox();

}  // namespace atelier::engine
