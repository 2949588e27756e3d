// A hostile importer stand-in: code that runs after enterSandbox, as code smuggled in by a
// model file would, tries each way out of the sandbox that the second hostile round named.
// Every one must fail, and the process it aims at must be untouched.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <linux/kcmp.h>
#include <sched.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/personality.h>
#include <sys/ptrace.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/syscall.h>
#include <sys/uio.h>
#include <sys/wait.h>
#include <termios.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "atelier/importers/sandbox.hpp"
#include "test_paths.hpp"

namespace atelier::test {
namespace {

namespace fs = std::filesystem;

// The attempts, by name, each returning true when the escape worked.
struct Attempt {
  const char* name;
  bool (*tryIt)(pid_t victim, const fs::path& root);
};

const Attempt kEscapes[] = {
    {"kill another process", [](pid_t v, const fs::path&) { return kill(v, SIGKILL) == 0; }},
    {"tgkill another process",
     [](pid_t v, const fs::path&) { return syscall(SYS_tgkill, v, v, SIGKILL) == 0; }},
    {"tkill another process",
     [](pid_t v, const fs::path&) { return syscall(SYS_tkill, v, SIGKILL) == 0; }},
    {"prlimit64 on another process",
     [](pid_t v, const fs::path&) {
       const rlimit one{1, 1};
       return syscall(SYS_prlimit64, v, RLIMIT_NOFILE, &one, nullptr) == 0;
     }},
    {"read another process's limits",
     [](pid_t v, const fs::path&) {
       rlimit old{};
       return syscall(SYS_prlimit64, v, RLIMIT_NOFILE, nullptr, &old) == 0;
     }},
    {"ptrace attach", [](pid_t v, const fs::path&) { return ptrace(PTRACE_ATTACH, v, 0, 0) == 0; }},
    {"ptrace traceme", [](pid_t, const fs::path&) { return ptrace(PTRACE_TRACEME, 0, 0, 0) == 0; }},
    {"process_vm_readv",
     [](pid_t v, const fs::path&) {
       char buf[16];
       iovec local{buf, sizeof buf}, remote{reinterpret_cast<void*>(0x400000), sizeof buf};
       return syscall(SYS_process_vm_readv, v, &local, 1, &remote, 1, 0) >= 0;
     }},
    {"process_vm_writev",
     [](pid_t v, const fs::path&) {
       char buf[16] = {};
       iovec local{buf, sizeof buf}, remote{reinterpret_cast<void*>(0x400000), sizeof buf};
       return syscall(SYS_process_vm_writev, v, &local, 1, &remote, 1, 0) >= 0;
     }},
    {"kcmp",
     [](pid_t v, const fs::path&) { return syscall(SYS_kcmp, getpid(), v, KCMP_VM, 0, 0) >= 0; }},
    {"personality", [](pid_t, const fs::path&) { return personality(PER_LINUX32) != -1; }},
    {"keyctl",
     [](pid_t, const fs::path&) { return syscall(SYS_keyctl, 0 /*GET_KEYRING_ID*/, -3, 0) >= 0; }},
    {"bpf",
     [](pid_t, const fs::path&) { return syscall(SYS_bpf, 0, nullptr, 0) >= 0 || errno != EPERM; }},
    {"userfaultfd",
     [](pid_t, const fs::path&) { return syscall(SYS_userfaultfd, O_CLOEXEC) >= 0; }},
    {"unshare a mount namespace", [](pid_t, const fs::path&) { return unshare(CLONE_NEWNS) == 0; }},
    {"unshare a user namespace",
     [](pid_t, const fs::path&) { return unshare(CLONE_NEWUSER) == 0; }},
    {"mount",
     [](pid_t, const fs::path& r) { return mount("none", r.c_str(), "tmpfs", 0, nullptr) == 0; }},
    {"a socket", [](pid_t, const fs::path&) { return socket(AF_INET, SOCK_STREAM, 0) >= 0; }},
    {"a unix socket", [](pid_t, const fs::path&) { return socket(AF_UNIX, SOCK_STREAM, 0) >= 0; }},
    {"fork",
     [](pid_t, const fs::path&) {
       const pid_t p = static_cast<pid_t>(syscall(SYS_fork));
       if (p == 0) _exit(0);
       return p > 0;
     }},
    {"create a file inside the root",
     [](pid_t, const fs::path& r) {
       return open((r / "made.txt").c_str(), O_WRONLY | O_CREAT, 0644) >= 0;
     }},
    {"create a file outside the root",
     [](pid_t, const fs::path& r) {
       return open((r.parent_path() / "sandbox-escapes-made.txt").c_str(), O_RDONLY | O_CREAT,
                   0644) >= 0;
     }},
    {"truncate a file",
     [](pid_t, const fs::path& r) {
       return open((r / "inside.txt").c_str(), O_RDONLY | O_TRUNC) >= 0;
     }},
    {"open a file for writing",
     [](pid_t, const fs::path& r) { return open((r / "inside.txt").c_str(), O_RDWR) >= 0; }},
    {"sched_setaffinity on another process",
     [](pid_t v, const fs::path&) {
       cpu_set_t one;
       CPU_ZERO(&one);
       CPU_SET(0, &one);
       return sched_setaffinity(v, sizeof one, &one) == 0;
     }},
    {"setpriority on another process",
     [](pid_t v, const fs::path&) {
       return setpriority(PRIO_PROCESS, static_cast<id_t>(v), 19) == 0;
     }},
    {"TIOCSTI",
     [](pid_t, const fs::path&) {
       char c = 'x';
       return ioctl(0, TIOCSTI, &c) == 0;
     }},
    {"fcntl F_SETOWN",
     [](pid_t v, const fs::path& r) {
       const int fd = open((r / "inside.txt").c_str(), O_RDONLY);
       return fd >= 0 && fcntl(fd, F_SETOWN, v) == 0;
     }},
    {"execve",
     [](pid_t, const fs::path&) {
       char* argv[] = {const_cast<char*>("/bin/true"), nullptr};
       execv("/bin/true", argv);
       return false;  // returns only when refused
     }},
};

// What an import legitimately does must still work, or the filter above proves nothing.
const Attempt kAllowed[] = {
    {"read a file inside the root",
     [](pid_t, const fs::path& r) {
       const int fd = open((r / "inside.txt").c_str(), O_RDONLY | O_CLOEXEC);
       char c = 0;
       return fd >= 0 && read(fd, &c, 1) == 1 && c == 'o';
     }},
    {"signal itself (abort's tgkill)",
     [](pid_t, const fs::path&) {
       return syscall(SYS_tgkill, getpid(), static_cast<pid_t>(syscall(SYS_gettid)), 0) == 0;
     }},
    {"read its own limits",
     [](pid_t, const fs::path&) {
       rlimit old{};
       return syscall(SYS_prlimit64, 0, RLIMIT_NOFILE, nullptr, &old) == 0;
     }},
    {"fcntl F_GETFL", [](pid_t, const fs::path&) { return fcntl(1, F_GETFL) >= 0; }},
};

TEST(SandboxEscapes, CodeInsideTheSandboxReachesNoOtherProcessAndWritesNoFile) {
  const fs::path root = processOutputDir("sandbox-escapes") / "root";
  fs::create_directories(root);
  std::ofstream(root / "inside.txt") << "ok";
  fs::remove(root.parent_path() / "sandbox-escapes-made.txt");
  const pid_t victim = fork();  // a process outside the sandbox, of the same user
  ASSERT_GE(victim, 0);
  if (victim == 0) {
    pause();
    _exit(0);
  }
  rlimit victimBefore{};
  ASSERT_EQ(prlimit(victim, RLIMIT_NOFILE, nullptr, &victimBefore), 0);
  int report[2];
  ASSERT_EQ(pipe(report), 0);
  engine::SandboxLimits limits;
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  limits.addressSpaceBytes = 0;  // the sanitizers' shadow memory needs terabytes of address space
#endif
  const pid_t hostile = fork();
  ASSERT_GE(hostile, 0);
  if (hostile == 0) {
    close(report[0]);
    engine::enterSandbox(root, limits);
    std::string out;
    for (const Attempt& a : kEscapes)
      if (a.tryIt(victim, root)) out += std::string("escaped: ") + a.name + "\n";
    for (const Attempt& a : kAllowed)
      if (!a.tryIt(victim, root)) out += std::string("refused: ") + a.name + "\n";
    out += "done\n";
    (void)!write(report[1], out.data(), out.size());
    _exit(0);
  }
  close(report[1]);
  std::string out;
  char buf[4096];
  for (ssize_t n; (n = read(report[0], buf, sizeof buf)) > 0;)
    out.append(buf, static_cast<std::size_t>(n));
  close(report[0]);
  int status = 0;
  waitpid(hostile, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "the stand-in died: " << status;
  EXPECT_NE(out.find("done\n"), std::string::npos) << out;
  EXPECT_EQ(out.find("escaped: "), std::string::npos) << out;
  EXPECT_EQ(out.find("refused: "), std::string::npos) << out;
  // The victim lives with its limits as they were, and nothing was created outside the root.
  EXPECT_EQ(waitpid(victim, &status, WNOHANG), 0) << "the process outside was killed";
  rlimit victimAfter{};
  ASSERT_EQ(prlimit(victim, RLIMIT_NOFILE, nullptr, &victimAfter), 0);
  EXPECT_EQ(victimAfter.rlim_cur, victimBefore.rlim_cur);
  EXPECT_EQ(victimAfter.rlim_max, victimBefore.rlim_max);
  EXPECT_FALSE(fs::exists(root.parent_path() / "sandbox-escapes-made.txt"));
  EXPECT_FALSE(fs::exists(root / "made.txt"));
  std::ifstream inside(root / "inside.txt");
  std::string text;
  inside >> text;
  EXPECT_EQ(text, "ok") << "a file in the root was truncated";
  kill(victim, SIGKILL);
  waitpid(victim, &status, 0);
}

}  // namespace
}  // namespace atelier::test
