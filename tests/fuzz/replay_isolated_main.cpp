// replay_main.cpp for targets that hand uninstrumented third-party code to runIsolated
// (isolate.hpp): that part of each input runs in a forked child confined like the import
// worker's (sandbox.hpp), so a crash inside Debian's Assimp is reported, not fatal to the
// replay. A child that dies by a signal, or hangs, with Assimp on its stack is expected only
// for inputs listed in KNOWN_ASSIMP_CRASHES of a crashes/ directory; any other crash, hang or
// non-zero exit (a sanitizer report) fails the replay.
#include <dlfcn.h>
#include <execinfo.h>
#include <fcntl.h>
#include <link.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cxxabi.h>
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "atelier/api/server_options.hpp"
#include "atelier/importers/importer_pool.hpp"
#include "atelier/importers/sandbox.hpp"
#include "isolate.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

namespace fs = std::filesystem;
using atelier::engine::SandboxLimits;

constexpr const char* kKnownList = "KNOWN_ASSIMP_CRASHES";

// Sanitizer builds (ASan and UBSan come together, see CMakeLists.txt): their runtime needs
// calls the seccomp list refuses (UBSan's vptr check probes memory through a pipe and reports
// every object as invalid) and files Landlock hides (/proc/self/maps), so their children get
// the sandbox's rlimits only.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitizers = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kSanitizers = true;
#else
constexpr bool kSanitizers = false;
#endif
#else
constexpr bool kSanitizers = false;
#endif

// What the server gives a worker's child (api_server.cpp, importer_pool.cpp).
const atelier::server::ServerOptions kServer;
const std::chrono::milliseconds kTimeout(kServer.importTimeoutMs);

atelier::engine::SandboxLimits childLimits() {
  return atelier::engine::ImporterOptions::forTimeout(1, kServer.importTimeoutMs).limits;
}

void setLimit(int resource, rlim_t value) {
  const rlimit r{value, value};
  setrlimit(resource, &r);
}

// The child's confinement: enterSandbox, or in sanitizer builds its rlimits (not RLIMIT_AS:
// ASan's shadow memory is reserved address space far beyond it).
void confine(const fs::path& root) {
  const atelier::engine::SandboxLimits limits = childLimits();
  if (!kSanitizers) {
    atelier::engine::enterSandbox(root, limits);
    return;
  }
  setLimit(RLIMIT_CPU, static_cast<rlim_t>(limits.cpuSeconds));
  setLimit(RLIMIT_NOFILE, static_cast<rlim_t>(limits.openFiles));
  setLimit(RLIMIT_FSIZE, 0);
  setLimit(RLIMIT_CORE, 0);
  prctl(PR_SET_NO_NEW_PRIVS, 1, 0, 0, 0);
}

// The child's last words: the signal and its stack, one atomic pipe write.
constexpr int kMaxFrames = 64;
struct Record {
  int signal = 0;
  int frames = 0;
  void* pc[kMaxFrames] = {};
};
static_assert(sizeof(Record) <= PIPE_BUF);

int gRecordFd = -1;
alignas(16) char gAltStack[1 << 16];  // a stack overflow still gets its handler

void onFatalSignal(int sig, siginfo_t*, void*) {
  Record r;
  r.signal = sig;
  r.frames = backtrace(r.pc, kMaxFrames);  // preloaded in main: no dlopen here
  (void)!write(gRecordFd, &r, sizeof r);
  raise(sig);  // SA_RESETHAND: die by it, as the worker's child would
}

// A sanitizer report ends the child through Die(), not a signal: record where, likewise.
extern "C" [[gnu::weak]] void __sanitizer_set_death_callback(void (*callback)());

void onSanitizerDeath() {
  Record r;
  r.frames = backtrace(r.pc, kMaxFrames);
  (void)!write(gRecordFd, &r, sizeof r);
}

// gcc links each sanitizer's runtime as a shared library with its own copy of the callback.
int setDeathCallbacks(dl_phdr_info* info, std::size_t, void*) {
  if (!info->dlpi_name || !std::strstr(info->dlpi_name, "san.so")) return 0;
  if (void* lib = dlopen(info->dlpi_name, RTLD_LAZY | RTLD_NOLOAD)) {
    if (void* set = dlsym(lib, "__sanitizer_set_death_callback"))
      reinterpret_cast<void (*)(void (*)())>(set)(onSanitizerDeath);
    dlclose(lib);
  }
  return 0;
}

void installHandlers() {
  if (__sanitizer_set_death_callback) __sanitizer_set_death_callback(onSanitizerDeath);
  dl_iterate_phdr(setDeathCallbacks, nullptr);
  stack_t ss{};
  ss.ss_sp = gAltStack;
  ss.ss_size = sizeof gAltStack;
  sigaltstack(&ss, nullptr);
  struct sigaction sa {};
  sa.sa_sigaction = onFatalSignal;
  sa.sa_flags = SA_SIGINFO | SA_ONSTACK | SA_RESETHAND | SA_NODEFER;
  sigemptyset(&sa.sa_mask);
  // SIGUSR1: the parent's poke at the timeout, to learn where it hangs.
  for (int sig : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT, SIGTRAP, SIGSYS, SIGXCPU, SIGUSR1})
    sigaction(sig, &sa, nullptr);
  signal(SIGXFSZ, SIG_IGN);  // RLIMIT_FSIZE is 0: stderr on a file must not kill the child
}

// Where libassimp's code lies (the child is a fork: the same addresses).
struct Range {
  std::uintptr_t begin, end;
};
std::vector<Range> gAssimp;

int collectAssimp(dl_phdr_info* info, std::size_t, void*) {
  if (!info->dlpi_name || !std::strstr(info->dlpi_name, "libassimp")) return 0;
  for (int i = 0; i < info->dlpi_phnum; ++i) {
    const ElfW(Phdr)& p = info->dlpi_phdr[i];
    if (p.p_type == PT_LOAD && (p.p_flags & PF_X))
      gAssimp.push_back({info->dlpi_addr + p.p_vaddr, info->dlpi_addr + p.p_vaddr + p.p_memsz});
  }
  return 0;
}

bool inAssimp(void* pc) {
  const auto a = reinterpret_cast<std::uintptr_t>(pc);
  for (const Range& r : gAssimp)
    if (a >= r.begin && a < r.end) return true;
  return false;
}

// "function at file:line" from binutils' addr2line, where the module has debug information.
std::string addr2line(const std::string& module, std::uintptr_t offset) {
  std::ostringstream cmd;
  cmd << "addr2line -Cfpe '" << module << "' 0x" << std::hex << offset << " 2>/dev/null";
  FILE* p = popen(cmd.str().c_str(), "r");
  if (!p) return "";
  char line[512] = "";
  if (!std::fgets(line, sizeof line, p)) line[0] = 0;
  pclose(p);
  std::string s = line;
  while (!s.empty() && s.back() == '\n') s.pop_back();
  // Without line information it names the nearest exported symbol too: not trusted.
  return s.rfind("??", 0) == 0 || s.find(" at ??:") != std::string::npos ? "" : s;
}

// `pc` exact (the faulting frame) or a return address (the call is just before it).
std::string describeFrame(void* pc, bool returnAddress) {
  Dl_info info{};
  const ElfW(Sym)* symbol = nullptr;
  if (!dladdr1(pc, &info, const_cast<void**>(reinterpret_cast<const void**>(&symbol)),
               RTLD_DL_SYMENT) ||
      !info.dli_fname)
    return "?";
  // dladdr names the nearest exported symbol below pc: misleading inside hidden functions.
  if (info.dli_saddr && symbol &&
      reinterpret_cast<std::uintptr_t>(pc) >=
          reinterpret_cast<std::uintptr_t>(info.dli_saddr) + symbol->st_size)
    info.dli_sname = nullptr;
  const auto offset = reinterpret_cast<std::uintptr_t>(pc) -
                      reinterpret_cast<std::uintptr_t>(info.dli_fbase) - (returnAddress ? 1 : 0);
  Dl_info self{};
  dladdr(reinterpret_cast<void*>(&addr2line), &self);
  std::error_code ec;
  const std::string module = info.dli_fbase == self.dli_fbase
                                 ? fs::read_symlink("/proc/self/exe", ec).string()
                                 : std::string(info.dli_fname);
  std::ostringstream out;
  out << fs::path(module).filename().string() << "+0x" << std::hex << offset;
  std::string name = addr2line(module, offset);
  if (name.empty() && info.dli_sname) {
    int status = 0;
    char* demangled = abi::__cxa_demangle(info.dli_sname, nullptr, nullptr, &status);
    name = status == 0 && demangled ? demangled : info.dli_sname;
    std::free(demangled);
  }
  if (name.size() > 160) name = name.substr(0, 157) + "...";
  if (!name.empty()) out << " " << name;
  return out.str();
}

struct Outcome {
  enum Kind { kOk, kExit, kSignal, kHang } kind = kOk;
  int code = 0;  // exit status or signal
  bool assimp = false;
  std::vector<void*> frames;

  std::string text() const {
    const std::string where = assimp ? " inside Assimp" : frames.empty() ? "" : " outside Assimp";
    switch (kind) {
      case kOk: return "ok";
      case kExit:
        return "exited with " + std::to_string(code) +
               (frames.empty() ? " (a sanitizer report?)" : " after a sanitizer report" + where);
      case kSignal: return std::string("died by ") + sigabbrev_np(code) + where;
      case kHang: return "hung (killed after " + std::to_string(kTimeout.count()) + " ms)" + where;
    }
    return "?";
  }
  // What ImporterPool::import answers for it.
  std::string server() const {
    if (kind == kSignal)
      return std::string("422 'the importer crashed on this file (") + strsignal(code) + ")'";
    if (kind == kHang)
      return "422 'import took longer than " + std::to_string(kTimeout.count() / 1000) + " s'";
    if (kind == kExit) return "422 'the importer crashed on this file' (without sanitizers)";
    return "?";
  }
};

Outcome runChild(const fs::path& root, const std::function<void()>& body) {
  // The record, and the child's stdout+stderr: relayed, as RLIMIT_FSIZE 0 would drop what it
  // writes to a file (a log the replay's output is redirected to).
  int rec[2], out[2];
  if (pipe2(rec, O_CLOEXEC) != 0 || pipe2(out, O_CLOEXEC) != 0) {
    std::perror("replay: pipe");
    std::exit(2);
  }
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t pid = fork();
  if (pid < 0) {
    std::perror("replay: fork");
    std::exit(2);
  }
  if (pid == 0) {
    dup2(out[1], 1);
    dup2(out[1], 2);
    close(out[0]);
    close(out[1]);
    close(rec[0]);
    gRecordFd = rec[1];
    installHandlers();
    confine(root);
    body();
    _exit(0);
  }
  close(rec[1]);
  close(out[1]);
  Record record;
  std::size_t got = 0;
  bool poked = false;
  auto deadline = std::chrono::steady_clock::now() + kTimeout;
  pollfd fds[2] = {{rec[0], POLLIN, 0}, {out[0], POLLIN, 0}};
  while (fds[0].fd >= 0 || fds[1].fd >= 0) {  // until the child is gone: both at EOF
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    const int ready = poll(fds, 2, static_cast<int>(std::max<long long>(0, left.count())));
    if (ready < 0 && errno == EINTR) continue;
    if (ready == 0) {
      if (poked) {
        kill(pid, SIGKILL);
        break;
      }
      kill(pid, SIGUSR1);  // the handler records where it is, then dies
      poked = true;
      deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
      continue;
    }
    if (fds[0].revents) {
      const ssize_t n = read(rec[0], reinterpret_cast<char*>(&record) + got, sizeof record - got);
      if (n > 0) got += static_cast<std::size_t>(n);
      if (n <= 0 || got == sizeof record) fds[0].fd = -1;
    }
    if (fds[1].revents) {
      char buf[4096];
      const ssize_t n = read(out[0], buf, sizeof buf);
      if (n > 0)
        (void)!write(2, buf, static_cast<std::size_t>(n));
      else
        fds[1].fd = -1;
    }
  }
  close(rec[0]);
  close(out[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  Outcome o;
  if (got == sizeof record)
    for (int i = 0; i < std::min(record.frames, kMaxFrames); ++i) {
      o.frames.push_back(record.pc[i]);
      o.assimp = o.assimp || inAssimp(record.pc[i]);
    }
  if (poked || (WIFSIGNALED(status) && WTERMSIG(status) == SIGXCPU)) {
    o.kind = Outcome::kHang;
  } else if (WIFSIGNALED(status)) {
    o.kind = Outcome::kSignal;
    o.code = WTERMSIG(status);
  } else if (WEXITSTATUS(status) != 0) {
    o.kind = Outcome::kExit;
    o.code = WEXITSTATUS(status);
  }
  return o;
}

// The input being replayed and what its isolated part did.
struct Current {
  fs::path file;
  Outcome outcome;
} gCurrent;

// KNOWN_ASSIMP_CRASHES: "<file> <crash|hang> <note>" per line, '#' starts a comment.
struct Known {
  std::string kind, note;
};
std::map<fs::path, Known> gKnown;
std::vector<std::string> gListErrors;

void readKnownList(const fs::path& dir) {
  static std::set<fs::path> read;
  std::error_code ec;
  if (!read.insert(fs::weakly_canonical(dir, ec)).second) return;
  bool underCrashes = false;  // a known crash is only ever a saved finding, never a seed
  for (const auto& part : fs::absolute(dir)) underCrashes = underCrashes || part == "crashes";
  std::ifstream in(dir / kKnownList);
  if (!in) return;
  if (!underCrashes) {
    gListErrors.push_back((dir / kKnownList).string() + ": only crashes/ directories may have one");
    return;
  }
  std::string line;
  while (std::getline(in, line)) {
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::istringstream words(line);
    std::string name, kind, note;
    if (!(words >> name)) continue;
    words >> kind;
    std::getline(words >> std::ws, note);
    if ((kind != "crash" && kind != "hang") || note.empty())
      gListErrors.push_back((dir / kKnownList).string() + ": '" + name +
                            "' needs 'crash' or 'hang' and a note");
    else if (!fs::is_regular_file(dir / name))
      gListErrors.push_back((dir / kKnownList).string() + ": '" + name + "' is not there");
    else
      gKnown[fs::canonical(dir / name)] = {kind, note};
  }
}

void printFrames(const Outcome& o) {
  // Frame 0 is the handler; then the signal trampoline (or the sanitizer's death path).
  for (std::size_t i = 1; i < o.frames.size() && i <= 24; ++i)
    std::fprintf(stderr, "    #%zu %s\n", i - 1, describeFrame(o.frames[i], i > 2).c_str());
}

}  // namespace

namespace atelier::fuzz {

void runIsolated(const fs::path& readRoot, const std::function<void()>& body) {
  gCurrent.outcome = runChild(readRoot, body);
}

}  // namespace atelier::fuzz

int main(int argc, char** argv) {
  setvbuf(stdout, nullptr, _IOLBF, 0);  // in order with stderr in a log
  void* warm[1];
  backtrace(warm, 1);  // loads libgcc_s now: the sandboxed child could not
  dl_iterate_phdr(collectAssimp, nullptr);

  std::vector<fs::path> files;
  for (int i = 1; i < argc; ++i) {
    std::error_code ec;
    if (fs::is_directory(argv[i], ec)) {
      readKnownList(argv[i]);
      for (const auto& e : fs::recursive_directory_iterator(argv[i])) {
        if (e.is_directory() && fs::exists(e.path() / kKnownList)) readKnownList(e.path());
        if (e.is_regular_file() && e.path().filename() != "README" &&
            e.path().filename() != kKnownList)
          files.push_back(e.path());
      }
    } else if (fs::is_regular_file(argv[i], ec)) {
      readKnownList(fs::path(argv[i]).parent_path().empty() ? "."
                                                            : fs::path(argv[i]).parent_path());
      files.push_back(argv[i]);
    }
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) {
    std::fprintf(stderr, "replay: no inputs under the given paths\n");
    return 1;
  }
  if (kSanitizers)
    std::printf("replay: sanitizer build: children get the sandbox's rlimits only\n");
  else if (const auto sandbox = atelier::engine::probeSandbox(); !sandbox.notes.empty())
    std::printf("replay: sandbox: %s\n", sandbox.notes.c_str());

  int failures = 0, expected = 0;
  for (const std::string& e : gListErrors) {
    std::fprintf(stderr, "replay: %s\n", e.c_str());
    ++failures;
  }
  for (const fs::path& f : files) {
    std::ifstream in(f, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), {});
    gCurrent = Current{};
    gCurrent.file = f;
    LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
    const Outcome& o = gCurrent.outcome;
    std::error_code ec;
    const auto known = gKnown.find(fs::canonical(f, ec));
    if (known != gKnown.end()) {
      const bool matches =
          o.assimp && ((known->second.kind == "crash" && o.kind == Outcome::kSignal) ||
                       (known->second.kind == "hang" && o.kind == Outcome::kHang) ||
                       // a sanitizer may stop Assimp's bug earlier, where it uses our code
                       // (operator new, std::string instances interposed by this executable)
                       (known->second.kind == "crash" && kSanitizers && o.kind == Outcome::kExit &&
                        !o.frames.empty()));
      if (matches) {
        ++expected;
        std::printf("replay: %s: %s, as known (%s): the server answers %s\n", f.c_str(),
                    o.text().c_str(), known->second.note.c_str(), o.server().c_str());
        continue;
      }
      if (o.kind == Outcome::kOk) {  // Assimp got fixed: the entry may go
        std::printf("replay: %s: listed as a known Assimp %s but imports cleanly now\n", f.c_str(),
                    known->second.kind.c_str());
        continue;
      }
    }
    if (o.kind == Outcome::kOk) continue;
    ++failures;
    std::fprintf(stderr, "replay: %s: %s%s\n", f.c_str(), o.text().c_str(),
                 known != gKnown.end() ? " (listed, but not as this)" : "");
    printFrames(o);
    if (o.assimp && known == gKnown.end())
      std::fprintf(stderr,
                   "replay: if that is Assimp's own bug (not ours), list the file in %s of its "
                   "crashes/ directory\n",
                   kKnownList);
  }
  if (failures) {
    std::fprintf(stderr, "replay: %zu inputs, %d failed\n", files.size(), failures);
    return 1;
  }
  std::printf("replay: %zu inputs, %d known Assimp crashes or hangs as expected, no other crash\n",
              files.size(), expected);
  return 0;
}
