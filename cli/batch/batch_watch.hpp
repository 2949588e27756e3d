#pragma once
// `atelier batch --watch`: after a run, wait for a change to the models' folders (inotify),
// let it settle, and run again; resume's content keys then redo exactly the jobs whose model
// changed (a texture, a .bin, the model itself) and skip the rest.
#include <atomic>
#include <filesystem>
#include <set>
#include <vector>

namespace atelier::batch {

class FolderWatch {
 public:
  // Watches `folders` and their subfolders (at most kMaxFolders in all; hidden ones are left
  // out). Throws Error(kIo) when inotify is unavailable or no folder can be watched.
  explicit FolderWatch(const std::vector<std::filesystem::path>& folders);
  ~FolderWatch();
  FolderWatch(const FolderWatch&) = delete;
  FolderWatch& operator=(const FolderWatch&) = delete;

  // Blocks until a file changes (written and closed, created, moved, deleted) that is not in
  // `ignore` (the batch's own outputs), not a folder, and whose name does not start with '.'
  // (temporary files, resume sidecars), then until `quietMs` pass without another (an editor saving
  // several files, an export writing a .gltf and its .bin). False when `stop` is set first.
  bool waitForChange(int quietMs, const std::atomic<bool>* stop,
                     const std::set<std::filesystem::path>& ignore);

  std::size_t folders() const { return watched_.size(); }
  static constexpr std::size_t kMaxFolders = 1024;

 private:
  // True when a relevant change was read; false when nothing (or only ignored ones) came
  // within `timeoutMs`.
  bool readChange(int timeoutMs, const std::set<std::filesystem::path>& ignore);
  int fd_ = -1;
  std::vector<std::pair<int, std::filesystem::path>> watched_;  // descriptor, folder
};

}  // namespace atelier::batch
