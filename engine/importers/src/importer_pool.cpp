#include "atelier/importers/importer_pool.hpp"
#include "atelier/import/scene_import.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <nlohmann/json.hpp>

#include "atelier/core/error.hpp"
#include "atelier/core/scene_blob.hpp"
#include "import_protocol.hpp"

namespace atelier::engine {

namespace {

using nlohmann::json;
constexpr std::size_t kMaxBlob = std::size_t{8} << 30;

// The worker's whole environment: what the C runtime and the sanitizers read, nothing of the
// server's (its token, its secrets), so code that runs in a hostile import has none to leak.
std::vector<std::string> workerEnvironment() {
  static const char* const kKept[] = {"GLIBC_TUNABLES", "MALLOC_ARENA_MAX", "ASAN_OPTIONS",
                                      "UBSAN_OPTIONS",  "LSAN_OPTIONS",     "TSAN_OPTIONS"};
  std::vector<std::string> env = {"PATH=/usr/bin:/bin", "LC_ALL=C"};
  for (const char* name : kKept)
    if (const char* value = std::getenv(name)) env.push_back(std::string(name) + "=" + value);
  return env;
}

// The importer's own words (Assimp's message) for developers: one short printable line, so a
// hostile import cannot hand back a page of its memory.
std::string detailOf(const json& e) {
  std::string detail = e.is_object() ? e.value("detail", std::string()) : std::string();
  if (detail.size() > 300) detail = detail.substr(0, 300) + "...";
  for (char& c : detail)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = ' ';
  return detail;
}

}  // namespace

ImporterPool::ImporterPool(ImporterOptions options)
    : options_(options),
      sandbox_(probeSandbox()),
      workers_(static_cast<std::size_t>(std::max(1, options.workers))) {
  for (Worker& w : workers_) spawn(w);  // pre-spawned: a first import pays no process start
}

ImporterPool::~ImporterPool() {
  killAll();
}

void ImporterPool::spawn(Worker& w) {
  int in[2], out[2];
  if (pipe2(in, O_CLOEXEC) != 0) throw Error(ErrorCode::kInternal, "cannot start an importer");
  if (pipe2(out, O_CLOEXEC) != 0) {
    close(in[0]);
    close(in[1]);
    throw Error(ErrorCode::kInternal, "cannot start an importer");
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, in[0], 0);
  posix_spawn_file_actions_adddup2(&actions, out[1], 1);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  posix_spawnattr_setpgroup(&attr, 0);  // its own group: a timeout kills it and its child
  sigset_t none;
  sigemptyset(&none);
  posix_spawnattr_setsigmask(&attr, &none);  // the server blocks SIGTERM; the worker must not
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGMASK);
  char arg0[] = "atelier-bin", arg1[] = "import-worker";
  char* argv[] = {arg0, arg1, nullptr};
  std::vector<std::string> env = workerEnvironment();
  std::vector<char*> envp;
  envp.reserve(env.size() + 1);
  for (std::string& e : env) envp.push_back(e.data());
  envp.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, "/proc/self/exe", &actions, &attr, argv, envp.data());
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  close(in[0]);
  close(out[1]);
  if (rc != 0) {
    close(in[1]);
    close(out[0]);
    throw Error(ErrorCode::kInternal,
                std::string("cannot start an importer: ") + std::strerror(rc));
  }
  w.pid = pid;
  w.toWorker = in[1];
  w.fromWorker = out[0];
}

void ImporterPool::reap(Worker& w, bool kill) {
  if (w.pid > 0) {
    if (kill) ::kill(-w.pid, SIGKILL);
    close(w.toWorker);  // a live worker exits when its input closes
    while (waitpid(w.pid, nullptr, 0) < 0 && errno == EINTR) {
    }
    close(w.fromWorker);
  }
  w.pid = -1;
  w.toWorker = w.fromWorker = -1;
}

ImporterPool::Worker& ImporterPool::acquire(std::chrono::steady_clock::time_point deadline,
                                            const std::string& name) {
  std::unique_lock lock(mutex_);
  for (;;) {
    if (stopped_) throw Error(ErrorCode::kInvalidModel, "the server is shutting down");
    for (Worker& w : workers_)
      if (!w.busy) {
        w.busy = true;
        return w;
      }
    if (deadline == std::chrono::steady_clock::time_point::max())
      freed_.wait(lock);
    else if (freed_.wait_until(lock, deadline) == std::cv_status::timeout)
      throw Error(ErrorCode::kTimeout,
                  name + ": every importer is busy with other models; retry shortly");
  }
}

void ImporterPool::release(Worker& w) {
  {
    std::lock_guard lock(mutex_);
    w.busy = false;
  }
  freed_.notify_one();
}

std::shared_ptr<const Scene> ImporterPool::import(const std::filesystem::path& file,
                                                  const std::filesystem::path& root,
                                                  const ImportOptions& options,
                                                  std::chrono::steady_clock::time_point deadline) {
  const std::string name = options.displayName.empty() ? file.string() : options.displayName;
  Worker& w = acquire(deadline, name);
  struct Release {
    ImporterPool& pool;
    Worker& worker;
    ~Release() { pool.release(worker); }
  } release{*this, w};
  if (w.pid < 0) spawn(w);
  const json request = {{"file", file.string()},
                        {"root", root.string()},
                        {"display", name},
                        {"max_triangles", options.maxTriangles},
                        {"max_texture_side", options.maxTextureSide},
                        {"max_texture_pixels", options.maxTexturePixels},
                        {"max_memory", options_.limits.addressSpaceBytes},
                        {"cpu_seconds", options_.limits.cpuSeconds}};
  const auto importEnds = std::chrono::steady_clock::now() + options_.timeout;
  import::Frame answer;
  import::ReadStatus status = import::ReadStatus::kClosed;
  if (import::writeFrame(w.toWorker, 'Q',
                         request.dump(-1, ' ', false, json::error_handler_t::replace)))
    status = import::readFrame(w.fromWorker, answer, importEnds, kMaxBlob);
  if (status == import::ReadStatus::kTimeout) {
    reap(w, true);
    std::lock_guard lock(mutex_);
    ++timeouts_;
    throw Error(ErrorCode::kInvalidModel, name + ": import took longer than " +
                                              numberText(options_.timeout.count() / 1000.0) +
                                              " s (--import-timeout)");
  }
  if (status != import::ReadStatus::kOk || answer.kind == 'C') {
    std::string how;
    if (answer.kind == 'C') {
      const json died = json::parse(answer.payload, nullptr, false);
      if (died.is_object() && died.contains("signal"))
        how = std::string(" (") + strsignal(died["signal"].get<int>()) + ")";
    }
    // The child died but the worker answered: it stays. Otherwise the worker itself is gone.
    if (status != import::ReadStatus::kOk) reap(w, true);
    std::lock_guard lock(mutex_);
    ++crashes_;
    throw Error(ErrorCode::kInvalidModel, name + ": the importer crashed on this file" + how);
  }
  if (answer.kind == 'E') {
    const json e = json::parse(answer.payload, nullptr, false);
    const int code = e.is_object() ? e.value("code", -1) : -1;
    const bool known = code == static_cast<int>(ErrorCode::kInvalidModel) ||
                       code == static_cast<int>(ErrorCode::kLimitExceeded);
    throw Error(known ? static_cast<ErrorCode>(code) : ErrorCode::kInvalidModel,
                e.is_object() ? e.value("message", name + ": the import failed")
                              : name + ": the import failed",
                {}, detailOf(e));
  }
  if (answer.kind != 'S')
    throw Error(ErrorCode::kInvalidModel, name + ": the importer's answer is corrupt");
  SceneBlobLimits limits;
  limits.maxTriangles = options.maxTriangles;
  return deserializeScene(answer.payload, limits);
}

void ImporterPool::killAll() {
  std::lock_guard lock(mutex_);
  stopped_ = true;
  for (Worker& w : workers_)
    if (w.pid > 0) ::kill(-w.pid, SIGKILL);  // a busy caller sees EOF and reaps it
  for (Worker& w : workers_)
    if (!w.busy) reap(w, false);
  freed_.notify_all();
}

std::size_t ImporterPool::crashes() const {
  std::lock_guard lock(mutex_);
  return crashes_;
}

std::size_t ImporterPool::timeouts() const {
  std::lock_guard lock(mutex_);
  return timeouts_;
}

std::vector<pid_t> ImporterPool::workerPids() const {
  std::lock_guard lock(mutex_);
  std::vector<pid_t> pids;
  for (const Worker& w : workers_)
    if (w.pid > 0) pids.push_back(w.pid);
  return pids;
}

}  // namespace atelier::engine
