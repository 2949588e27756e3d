#include "model_store.hpp"

#include <fcntl.h>
#include <unistd.h>
#include <algorithm>
#include <chrono>
#include <condition_variable>

#include <cerrno>
#include <cstring>

#include "atelier/error.hpp"
#include "atelier/scene_json.hpp"
#include "import/importer_pool.hpp"
#include "sha256.hpp"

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

bool inside(const fs::path& root, const fs::path& p) {
  const fs::path rel = p.lexically_relative(root);
  return !rel.empty() && *rel.begin() != "..";
}

std::string versionOf(const fs::path& file) {
  std::error_code ec;
  const auto size = fs::file_size(file, ec);
  const auto time = fs::last_write_time(file, ec).time_since_epoch().count();
  return std::to_string(size) + "-" + std::to_string(time);
}

std::string sanitise(const std::string& name) {
  std::string base = fs::path(name).filename().string(), out;
  for (char c : base)
    out +=
        (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '_') ? c : '_';
  if (out.empty() || out[0] == '.') out = "model" + out;
  return out.substr(0, 100);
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

}  // namespace

std::string displayName(const std::string& id) {
  if (id.rfind("uploads/", 0) != 0) return id;
  const std::size_t slash = id.find('/', 8);
  return slash == std::string::npos ? id : id.substr(slash + 1);
}

ModelStore::ModelStore(fs::path modelsDir, fs::path uploadsDir, std::size_t cacheBytes,
                       ImportOptions options, ImporterPool* importer)
    : options_(options), importer_(importer), cache_(cacheBytes) {
  std::error_code ec;
  modelsDir_ = fs::canonical(modelsDir, ec);
  if (ec || !fs::is_directory(modelsDir_))
    throw Error(ErrorCode::kInvalidArgument,
                "models directory " + modelsDir.string() + " does not exist");
  if (!uploadsDir.empty()) {
    fs::create_directories(uploadsDir, ec);
    uploadsDir_ = fs::canonical(uploadsDir, ec);
    if (ec) throw Error(ErrorCode::kIo, "cannot create upload directory " + uploadsDir.string());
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
      if (!inside(root, fs::canonical(it->path(), real)) || real)
        continue;  // symlinks out are not served
      const fs::path rel = it->path().lexically_relative(root);
      out.push_back({prefix + rel.generic_string(), it->path(), versionOf(it->path())});
    }
  };
  scan(modelsDir_, "");
  if (!uploadsDir_.empty()) scan(uploadsDir_, "uploads/");
  std::sort(out.begin(), out.end(),
            [](const ModelRef& a, const ModelRef& b) { return a.id < b.id; });
  return out;
}

ModelRef ModelStore::resolve(const std::string& id) const {
  if (id.empty() || id.size() > 1024 || id[0] == '/' || id.find('\\') != std::string::npos ||
      id.find('\0') != std::string::npos)
    notFound(id);
  fs::path rel(id);
  for (const auto& part : rel)
    if (part.empty() || part.string()[0] == '.') notFound(id);  // "..", ".", hidden files
  fs::path root = modelsDir_;
  if (id.rfind("uploads/", 0) == 0 && !uploadsDir_.empty()) {
    root = uploadsDir_;
    rel = fs::path(id.substr(8));
  }
  std::error_code ec;
  const fs::path real = fs::canonical(root / rel, ec);
  if (ec || !inside(root, real) || !fs::is_regular_file(real, ec)) notFound(id);
  return {id, real, versionOf(real)};
}

std::shared_ptr<const Scene> ModelStore::scene(const ModelRef& ref, double* importMs,
                                               std::chrono::steady_clock::time_point deadline) {
  const std::string key = ref.id + "@" + ref.version;
  if (importMs) *importMs = 0;
  if (auto hit = cache_.get(key)) return *hit;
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
      ImportOptions options = options_;
      options.displayName = displayName(ref.id);  // never the server's path
      // In a sandbox that may read only the model's own directory tree.
      auto scene = importer_ ? importer_->import(ref.file, ref.file.parent_path(), options)
                             : loadScene(ref.file, options);
      cache_.put(key, scene, scene->bytes());
      pending->scene = scene;
    } catch (...) {
      pending->error = std::current_exception();
    }
    if (importMs)
      *importMs =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
              .count();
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

ModelRef ModelStore::storeUpload(const std::string& filename, const std::string& bytes) {
  if (uploadsDir_.empty()) throw Error(ErrorCode::kInternal, "uploads are not configured");
  const std::string name = sanitise(filename);
  if (!isModelFile(name))
    throw Error(ErrorCode::kInvalidArgument,
                "'" + name + "' is not a model format Assimp reads (by its extension)", "file");
  const std::string hash = sha256Hex(bytes).substr(0, 32);
  const std::string id = "uploads/" + hash + "/" + name;
  const fs::path dir = uploadsDir_ / hash;
  const fs::path file = dir / name;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) storeFailed(ec.value());
  if (fs::exists(file, ec)) {  // published before: validated then, never replaced
    ModelRef ref{id, file, versionOf(file)};
    scene(ref);
    return ref;
  }
  // A temporary name of our own (concurrent uploads of the same bytes each write theirs),
  // ending in the model's name so that the importer picks the same format.
  std::string tmpl = (dir / (".tmp-XXXXXX-" + name)).string();
  const int suffix = static_cast<int>(name.size() + 1);
  const int fd = mkstemps(tmpl.data(), suffix);
  if (fd < 0) storeFailed(errno);
  const fs::path tmp = tmpl;
  const auto discard = [&] {
    std::error_code ignored;
    fs::remove(tmp, ignored);  // only our own file
  };
  if (const int err = writeAll(fd, bytes)) {
    ::close(fd);
    discard();
    storeFailed(err);
  }
  if (::close(fd) != 0) {
    const int err = errno;
    discard();
    storeFailed(err);
  }
  try {
    scene({id, tmp, versionOf(tmp)});  // validates: a file that does not import is refused
  } catch (...) {
    discard();
    throw;
  }
  // Publish atomically and without replacing: link() fails with EEXIST when a concurrent
  // upload of the same bytes published first, and that file is as good as ours.
  if (::link(tmp.c_str(), file.c_str()) != 0 && errno != EEXIST) {
    const int err = errno;
    discard();
    storeFailed(err);
  }
  discard();
  return {id, file, versionOf(file)};
}

ModelRef ModelStore::storeBundle(std::vector<UploadFile> files, std::size_t main) {
  if (uploadsDir_.empty()) throw Error(ErrorCode::kInternal, "uploads are not configured");
  const std::string mainPath = files.at(main).path;
  std::sort(files.begin(), files.end(),
            [](const UploadFile& a, const UploadFile& b) { return a.path < b.path; });
  // The id is the hash of every path and content, so the same bundle is stored once.
  std::string identity = "bundle";
  for (std::size_t i = 0; i < files.size(); ++i) {
    if (i && files[i].path == files[i - 1].path)
      throw Error(ErrorCode::kInvalidArgument,
                  "two uploaded files are both named '" + files[i].path + "'", "file");
    identity += '\0' + files[i].path + '\0' + sha256Hex(files[i].bytes);
  }
  const std::string hash = sha256Hex(identity).substr(0, 32);
  const std::string id = "uploads/" + hash + "/" + mainPath;
  const fs::path dir = uploadsDir_ / hash;
  std::error_code ec;
  if (fs::exists(dir / mainPath, ec)) {  // published before: validated then, never replaced
    ModelRef ref{id, dir / mainPath, versionOf(dir / mainPath)};
    scene(ref);
    return ref;
  }
  // Written into a hidden folder of our own, validated there, then published whole by one
  // rename: no reader ever sees half a bundle.
  std::string tmpl = (uploadsDir_ / ".tmp-XXXXXX").string();
  if (!::mkdtemp(tmpl.data())) storeFailed(errno);
  const fs::path tmp = tmpl;
  const auto discard = [&] {
    std::error_code ignored;
    fs::remove_all(tmp, ignored);
  };
  for (const UploadFile& f : files) {
    const fs::path target = tmp / f.path;
    fs::create_directories(target.parent_path(), ec);
    const int fd = ec ? -1 : ::open(target.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    int err = fd < 0 ? (ec ? ec.value() : errno) : writeAll(fd, f.bytes);
    if (fd >= 0 && ::close(fd) != 0 && !err) err = errno;
    if (err) {
      discard();
      storeFailed(err);
    }
  }
  try {
    scene({id, tmp / mainPath, versionOf(tmp / mainPath)});  // a bundle that does not import
  } catch (...) {                                            // is refused
    discard();
    throw;
  }
  if (::rename(tmp.c_str(), dir.c_str()) != 0) {
    const int err = errno;
    discard();
    if (err != EEXIST && err != ENOTEMPTY) storeFailed(err);  // else a concurrent upload won
  }
  return {id, dir / mainPath, versionOf(dir / mainPath)};
}

nlohmann::json ModelStore::describe(const ModelRef& ref) {
  nlohmann::json d = describeScene(*scene(ref));
  std::error_code ec;
  d["id"] = ref.id;
  d["name"] = displayName(ref.id);
  d["bytes"] = fs::file_size(ref.file, ec);
  return d;
}

}  // namespace atelier::server
