#include "model_store.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <fstream>
#include <set>

#include <cerrno>
#include <cstring>

#include "atelier/core/error.hpp"
#include "atelier/core/scene_json.hpp"
#include "atelier/core/sha256.hpp"
#include "atelier/core/source_files.hpp"
#include "atelier/import/scene_import.hpp"
#include "atelier/importers/importer_pool.hpp"
#include "folder_paths.hpp"

namespace atelier::server {

namespace fs = std::filesystem;

struct ModelStore::Pending {
  std::mutex mutex;
  std::condition_variable done;
  bool finished = false;
  std::shared_ptr<const Scene> scene;
  std::exception_ptr error;
};

namespace {

[[noreturn]] void notFound(const std::string& id) {
  throw Error(ErrorCode::kNotFound, "unknown model '" + id + "' (GET /api/v1/models lists them)",
              "model");
}

// ENOSPC and EDQUOT are the client's "507, try elsewhere"; the rest is the server's fault.
[[noreturn]] void storeFailed(int err) {
  if (err == ENOSPC || err == EDQUOT)
    throw Error(ErrorCode::kNoSpace, "the server has no space left to store the upload");
  throw Error(ErrorCode::kIo, std::string("cannot store the upload: ") + std::strerror(err));
}

// Writes all of `bytes` to `fd`: 0, or the errno that stopped it.
int writeAll(int fd, std::string_view bytes) {
  for (std::size_t done = 0; done < bytes.size();) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return n < 0 ? errno : EIO;
    done += static_cast<std::size_t>(n);
  }
  return 0;
}

// Whether `dir`'s filesystem does what publishing an upload needs: a folder renamed into place
// whole, and a rename onto a published folder refused (EEXIST or ENOTEMPTY), never replacing
// it. Some shared filesystems (object-store FUSE mounts) cannot rename folders, or do it file
// by file; serving uploads there would fail on the first upload, or expose half a bundle.
// Throws Error(kIo) naming what failed; leaves nothing behind.
void checkPublishable(const fs::path& dir) {
  std::string first = (dir / ".probe-XXXXXX").string(), second = first;
  const bool madeFirst = ::mkdtemp(first.data()) != nullptr;
  const bool madeSecond = madeFirst && ::mkdtemp(second.data()) != nullptr;
  const int made = errno;
  const fs::path published = first + "-published";
  std::error_code ignored;
  const auto cleanUp = [&] {
    if (madeFirst) fs::remove_all(first, ignored);
    if (madeSecond) fs::remove_all(second, ignored);
    if (madeFirst) fs::remove_all(published, ignored);
  };
  const auto cannotWrite = [&](int err) {
    cleanUp();
    throw Error(ErrorCode::kIo,
                "cannot write in the upload directory " + dir.string() + ": " + std::strerror(err));
  };
  if (!madeSecond) cannotWrite(made);
  // Both hold a file: rename may replace an empty folder, and a bundle is never empty.
  for (const std::string& folder : {first, second}) {
    std::ofstream probe(fs::path(folder) / "f");
    probe << "probe";
    probe.flush();
    if (!probe) cannotWrite(errno ? errno : EIO);  // a full disk: not the filesystem's fault
  }
  int err = 0;
  if (::rename(first.c_str(), published.c_str()) != 0) err = errno;
  const bool replaced = !err && ::rename(second.c_str(), published.c_str()) == 0;
  if (!err && !replaced && errno != EEXIST && errno != ENOTEMPTY) err = errno;
  cleanUp();
  if (err || replaced)
    throw Error(
        ErrorCode::kIo,
        "the upload directory " + dir.string() + " cannot publish uploads: its filesystem " +
            (replaced ? std::string("lets a folder replace another by rename")
                      : "cannot rename a folder (" + std::string(std::strerror(err)) + ")") +
            "; give --data-dir a filesystem with POSIX rename (ext4, XFS, NFS, CephFS)");
}

}  // namespace

std::string displayName(const std::string& id) {
  if (id.rfind("uploads/", 0) != 0) return id;
  const std::size_t slash = id.find('/', 8);
  return slash == std::string::npos ? id : id.substr(slash + 1);
}

ModelStore::ModelStore(const fs::path& modelsDir, const fs::path& uploadsDir,
                       std::size_t cacheBytes, ImportOptions options,
                       engine::ImporterPool* importer)
    : options_(std::move(options)), importer_(importer), cache_(cacheBytes) {
  std::error_code ec;
  modelsDir_ = fs::canonical(modelsDir, ec);
  if (ec || !fs::is_directory(modelsDir_))
    throw Error(ErrorCode::kInvalidArgument,
                "models directory " + modelsDir.string() + " does not exist");
  if (!uploadsDir.empty()) {
    fs::create_directories(uploadsDir, ec);
    uploadsDir_ = fs::canonical(uploadsDir, ec);
    if (ec) throw Error(ErrorCode::kIo, "cannot create upload directory " + uploadsDir.string());
    checkPublishable(uploadsDir_);
  }
}

std::vector<ModelRef> ModelStore::list() const {
  std::vector<ModelRef> out;
  const auto scan = [&](const fs::path& root, const std::string& prefix) {
    std::error_code ec;
    int seen = 0;
    for (auto it = fs::recursive_directory_iterator(root, ec);
         !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
      if (++seen > 20000) break;
      if (it->path().filename().string()[0] == '.') {  // uploads being written
        if (it->is_directory()) it.disable_recursion_pending();
        continue;
      }
      if (!it->is_regular_file() || !isModelFile(it->path())) continue;
      std::error_code real;
      if (!isInside(root, fs::canonical(it->path(), real)) || real)
        continue;  // symlinks out are not served
      const fs::path rel = it->path().lexically_relative(root);
      out.push_back({prefix + rel.generic_string(), it->path(), fileVersion(it->path()),
                     prefix.empty() ? fs::path() : root / *rel.begin()});
    }
  };
  scan(modelsDir_, "");
  if (!uploadsDir_.empty()) scan(uploadsDir_, "uploads/");
  std::sort(out.begin(), out.end(),
            [](const ModelRef& a, const ModelRef& b) { return a.id < b.id; });
  return out;
}

ModelRef ModelStore::resolve(const std::string& id) const {
  if (!isSafeId(id)) notFound(id);
  fs::path root = modelsDir_;
  fs::path rel(id);
  if (id.rfind("uploads/", 0) == 0 && !uploadsDir_.empty()) {
    rel = fs::path(id.substr(8));
    root = uploadsDir_ / *rel.begin();  // the bundle's own folder
    rel = rel.lexically_relative(*rel.begin());
  }
  const auto real = fileInside(root, rel.generic_string());
  if (!real) notFound(id);
  return {id, *real, fileVersion(*real), root == modelsDir_ ? fs::path() : root};
}

std::optional<std::string> ModelStore::contentKey(const ModelRef& ref) {
  const auto known = contents_.get(ref.id);
  if (!known) return std::nullopt;
  // A stat of each file its last import read: a texture or .bin replaced beside the model
  // changes the key as surely as the model file itself.
  if (!sourcesUnchanged(ref.file, (*known)->sources)) {
    contents_.erase(ref.id);
    return std::nullopt;
  }
  return (*known)->key;
}

std::shared_ptr<const Scene> ModelStore::loadedScene(const ModelRef& ref) {
  const auto content = contentKey(ref);
  if (!content) return nullptr;
  auto hit = cache_.get(ref.id + "@" + *content);
  return hit ? *hit : nullptr;
}

std::shared_ptr<const Scene> ModelStore::lookUp(const ModelRef& ref) {
  auto hit = loadedScene(ref);
  if (hit && lookups_) lookups_(true);
  return hit;
}

std::shared_ptr<const Scene> ModelStore::scene(const ModelRef& ref, double* importMs,
                                               std::chrono::steady_clock::time_point deadline) {
  if (importMs) *importMs = 0;
  auto hit = loadedScene(ref);
  if (lookups_) lookups_(hit != nullptr);
  if (hit) return hit;
  // Concurrent importers of one model version share one import.
  const std::string key = ref.id + "@" + ref.version;
  std::shared_ptr<Pending> pending;
  bool owner = false;
  {
    std::lock_guard lock(pendingMutex_);
    auto& slot = pending_[key];
    if (!slot) {
      slot = std::make_shared<Pending>();
      owner = true;
    }
    pending = slot;
  }
  if (owner) {
    const auto start = std::chrono::steady_clock::now();
    try {
      if (start >= deadline)  // the request waited for a thread past its deadline: no import
        throw Error(ErrorCode::kTimeout,
                    displayName(ref.id) + ": the request waited past its deadline; retry shortly");
      ImportOptions options = options_;
      options.displayName = displayName(ref.id);  // never the server's path
      // An upload's own bundle folder, or a first-party model's folder: never one a client named.
      options.readRoot = ref.root.empty() ? ref.file.parent_path() : ref.root;
      // The owner waits for a free importer until its deadline; the import itself, once
      // started, runs to its end (--import-timeout) and its scene is kept.
      auto scene = importer_ ? importer_->import(ref.file, options.readRoot, options, deadline)
                             : loadScene(ref.file, options);
      cache_.put(ref.id + "@" + scene->contentKey, scene, scene->bytes());
      auto content =
          std::make_shared<KnownContent>(KnownContent{scene->sources, scene->contentKey});
      contents_.put(ref.id, content, content->cost());
      pending->scene = scene;
    } catch (...) {
      pending->error = std::current_exception();
    }
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    if (importMs) *importMs = ms;
    if (imports_) imports_(ms / 1000.0);
    {
      std::lock_guard lock(pending->mutex);
      pending->finished = true;
    }
    pending->done.notify_all();
    std::lock_guard lock(pendingMutex_);
    pending_.erase(key);
  } else {
    // Waiters do not hold a handler thread past their deadline (the owner's import has its own).
    std::unique_lock lock(pending->mutex);
    const auto finished = [&] { return pending->finished; };
    if (deadline == std::chrono::steady_clock::time_point::max())
      pending->done.wait(lock, finished);
    else if (!pending->done.wait_until(lock, deadline, finished))
      throw Error(ErrorCode::kTimeout, ref.id + ": still importing; retry shortly");
  }
  if (pending->error) std::rethrow_exception(pending->error);
  return pending->scene;
}

namespace {

// Refuses two files of one path, and a file whose path is another's folder ("a" and "a/m.obj"),
// naming them; `files` is sorted by path.
void checkPathsDistinct(const std::vector<UploadFile>& files) {
  std::set<std::string> folders;
  for (const UploadFile& f : files)
    for (std::size_t slash = f.path.find('/'); slash != std::string::npos;
         slash = f.path.find('/', slash + 1))
      folders.insert(f.path.substr(0, slash));
  for (std::size_t i = 0; i < files.size(); ++i) {
    if (i && files[i].path == files[i - 1].path)
      throw Error(ErrorCode::kInvalidArgument,
                  "two uploaded files are both named '" + files[i].path + "'", "file");
    if (folders.count(files[i].path))
      throw Error(ErrorCode::kInvalidArgument,
                  "the upload holds a file '" + files[i].path +
                      "' and a folder of the same name: rename one",
                  "file");
  }
}

// Writes `bytes` as `path` (already checked by uploadPath) below the open folder `root`,
// creating its folders. Every step is relative to a descriptor of ours, without following
// symlinks, so nothing is created outside `root` whatever the path says. 0 or an errno.
int writeBelow(int root, const std::string& path, std::string_view bytes) {
  int dir = ::dup(root);
  if (dir < 0) return errno;
  std::size_t start = 0;
  for (std::size_t slash; (slash = path.find('/', start)) != std::string::npos; start = slash + 1) {
    const std::string part = path.substr(start, slash - start);
    if (::mkdirat(dir, part.c_str(), 0755) != 0 && errno != EEXIST) {
      const int err = errno;
      ::close(dir);
      return err;
    }
    const int next = ::openat(dir, part.c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
    const int err = errno;
    ::close(dir);
    if (next < 0) return err;
    dir = next;
  }
  const int fd = ::openat(dir, path.c_str() + start,
                          O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  int err = fd < 0 ? errno : writeAll(fd, bytes);
  if (fd >= 0 && ::close(fd) != 0 && !err) err = errno;
  ::close(dir);
  return err;
}

}  // namespace

ModelRef ModelStore::storeBundle(std::vector<UploadFile> files, std::size_t main,
                                 std::chrono::steady_clock::time_point deadline) {
  if (uploadsDir_.empty()) throw Error(ErrorCode::kInternal, "uploads are not configured");
  for (const UploadFile& f : files)  // the route checked them; a second caller must too
    if (f.path.empty() || uploadPath(f.path) != f.path)
      throw Error(ErrorCode::kInternal, "an upload path was not checked by uploadPath");
  const std::string mainPath = files.at(main).path;
  std::sort(files.begin(), files.end(),
            [](const UploadFile& a, const UploadFile& b) { return a.path < b.path; });
  checkPathsDistinct(files);
  // The id is the hash of every path and content, so the same bundle is stored once.
  std::string identity = "bundle";
  for (const UploadFile& f : files) identity += '\0' + f.path + '\0' + sha256Hex(f.bytes);
  const std::string hash = sha256Hex(identity).substr(0, 32);
  const std::string id = "uploads/" + hash + "/" + mainPath;
  const fs::path dir = uploadsDir_ / hash;
  std::error_code ec;
  if (fs::is_regular_file(dir / mainPath, ec)) {  // published before: validated then, kept
    ModelRef ref{id, dir / mainPath, fileVersion(dir / mainPath), dir};
    scene(ref, nullptr, deadline);
    return ref;
  }
  // Written into a hidden folder of our own, validated there (the importer may read that
  // folder alone), then published whole by one rename: no reader ever sees half a bundle, and
  // a refused upload leaves nothing.
  std::string tmpl = (uploadsDir_ / ".tmp-XXXXXX").string();
  if (!::mkdtemp(tmpl.data())) storeFailed(errno);
  const fs::path tmp = tmpl;
  const auto discard = [&] {
    std::error_code ignored;
    fs::remove_all(tmp, ignored);
  };
  const int root = ::open(tmp.c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
  if (root < 0) {
    const int err = errno;
    discard();
    storeFailed(err);
  }
  for (const UploadFile& f : files)
    if (const int err = writeBelow(root, f.path, f.bytes)) {
      ::close(root);
      discard();
      storeFailed(err);
    }
  ::close(root);
  try {
    scene({id, tmp / mainPath, fileVersion(tmp / mainPath), tmp}, nullptr,
          deadline);  // a bundle that does not
  } catch (...) {     // import is refused
    discard();
    throw;
  }
  if (::rename(tmp.c_str(), dir.c_str()) != 0) {
    const int err = errno;
    discard();
    if (err != EEXIST && err != ENOTEMPTY) storeFailed(err);  // else a concurrent upload won
  }
  return {id, dir / mainPath, fileVersion(dir / mainPath), dir};
}

nlohmann::json ModelStore::describe(const ModelRef& ref,
                                    std::chrono::steady_clock::time_point deadline) {
  nlohmann::json d = describeScene(*scene(ref, nullptr, deadline));
  std::error_code ec;
  d["id"] = ref.id;
  d["name"] = displayName(ref.id);
  d["bytes"] = fs::file_size(ref.file, ec);
  return d;
}

}  // namespace atelier::server
