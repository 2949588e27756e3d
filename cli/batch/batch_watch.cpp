#include "batch_watch.hpp"

#include <poll.h>
#include <sys/inotify.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>

#include "atelier/core/error.hpp"

namespace atelier::batch {

namespace fs = std::filesystem;

namespace {

constexpr std::uint32_t kEvents =
    IN_CLOSE_WRITE | IN_CREATE | IN_DELETE | IN_MOVED_FROM | IN_MOVED_TO | IN_DELETE_SELF;

}  // namespace

FolderWatch::FolderWatch(const std::vector<fs::path>& folders) {
  fd_ = inotify_init1(IN_NONBLOCK | IN_CLOEXEC);
  if (fd_ < 0)
    throw Error(ErrorCode::kIo,
                std::string("--watch: inotify is unavailable: ") + std::strerror(errno));
  std::set<fs::path> seen;
  const auto add = [&](const fs::path& folder) {
    std::error_code ec;
    const fs::path real = fs::weakly_canonical(folder, ec);
    if (ec || !seen.insert(real).second || watched_.size() >= kMaxFolders) return;
    const int wd = inotify_add_watch(fd_, real.c_str(), kEvents);
    if (wd >= 0) watched_.emplace_back(wd, real);
  };
  for (const fs::path& folder : folders) {
    add(folder);
    std::error_code ec;
    for (auto it = fs::recursive_directory_iterator(
             folder, fs::directory_options::skip_permission_denied, ec);
         !ec && it != fs::recursive_directory_iterator() && watched_.size() < kMaxFolders;
         it.increment(ec)) {
      if (!it->is_directory(ec)) continue;
      if (it->path().filename().string()[0] == '.') {
        it.disable_recursion_pending();
        continue;
      }
      add(it->path());
    }
  }
  if (watched_.empty()) {
    ::close(fd_);
    throw Error(ErrorCode::kIo, "--watch: no folder of the models could be watched");
  }
}

FolderWatch::~FolderWatch() {
  if (fd_ >= 0) ::close(fd_);
}

bool FolderWatch::readChange(int timeoutMs, const std::set<fs::path>& ignore) {
  pollfd p{fd_, POLLIN, 0};
  if (::poll(&p, 1, timeoutMs) <= 0) return false;
  alignas(inotify_event) char buffer[16384];
  bool relevant = false;
  for (;;) {
    const ssize_t n = ::read(fd_, buffer, sizeof buffer);
    if (n <= 0) break;
    for (ssize_t at = 0; at < n;) {
      const auto* e = reinterpret_cast<const inotify_event*>(buffer + at);
      at += static_cast<ssize_t>(sizeof(inotify_event) + e->len);
      // Folders coming and going change no model by themselves (a run makes its output
      // folders); files put in a new folder are seen from the next run's watch on.
      if (e->len == 0 || e->name[0] == '.' || (e->mask & IN_ISDIR)) continue;
      fs::path folder;
      for (const auto& [wd, path] : watched_)
        if (wd == e->wd) folder = path;
      if (!folder.empty() && ignore.count(folder / e->name)) continue;
      relevant = true;
    }
  }
  return relevant;
}

bool FolderWatch::waitForChange(int quietMs, const std::atomic<bool>* stop,
                                const std::set<fs::path>& ignore) {
  const auto stopped = [&] { return stop && stop->load(); };
  // A change...
  while (!readChange(200, ignore))
    if (stopped()) return false;
  // ... then quiet: every further change restarts the wait.
  auto last = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - last < std::chrono::milliseconds(quietMs)) {
    if (stopped()) return false;
    if (readChange(50, ignore)) last = std::chrono::steady_clock::now();
  }
  return !stopped();
}

}  // namespace atelier::batch
