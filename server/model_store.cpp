#include "model_store.hpp"

#include <assimp/Importer.hpp>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <fstream>

#include "atelier/error.hpp"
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

bool isModelFile(const fs::path& p) {
  static Assimp::Importer importer;  // only queried for extensions; guarded by the caller
  std::string ext = p.extension().string();
  if (ext.size() < 2) return false;
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  if (ext == ".bin" || ext == ".png" || ext == ".jpg" || ext == ".mtl" || ext == ".txt" ||
      ext == ".json")
    return false;
  return importer.IsExtensionSupported(ext);
}

std::string sanitise(const std::string& name) {
  std::string base = fs::path(name).filename().string(), out;
  for (char c : base)
    out +=
        (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '_') ? c : '_';
  if (out.empty() || out[0] == '.') out = "model" + out;
  return out.substr(0, 100);
}

}  // namespace

ModelStore::ModelStore(fs::path modelsDir, fs::path uploadsDir, std::size_t cacheBytes,
                       ImportOptions options)
    : options_(options), cache_(cacheBytes) {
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
  static std::mutex importerMutex;
  std::lock_guard lock(importerMutex);
  std::vector<ModelRef> out;
  const auto scan = [&](const fs::path& root, const std::string& prefix) {
    std::error_code ec;
    int seen = 0;
    for (auto it = fs::recursive_directory_iterator(root, ec);
         !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
      if (++seen > 20000) break;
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
    if (part == ".." || part == ".") notFound(id);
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

std::shared_ptr<const Scene> ModelStore::scene(const ModelRef& ref, double* importMs) {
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
      auto scene = loadScene(ref.file, options_);
      size_t bytes = 1024;
      for (const Mesh& m : scene->meshes)
        bytes += m.vertices.size() * sizeof(Vertex) + m.indices.size() * 4;
      for (const TextureImage& t : scene->textures) bytes += t.rgba.size();
      cache_.put(key, scene, bytes);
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
    std::unique_lock lock(pending->mutex);
    pending->done.wait(lock, [&] { return pending->finished; });
  }
  if (pending->error) std::rethrow_exception(pending->error);
  return pending->scene;
}

ModelRef ModelStore::storeUpload(const std::string& filename, const std::string& bytes) {
  if (uploadsDir_.empty()) throw Error(ErrorCode::kInternal, "uploads are not configured");
  const std::string name = sanitise(filename);
  if (!isModelFile(name))
    throw Error(ErrorCode::kInvalidArgument,
                "'" + filename + "' is not a model format Assimp reads", "file");
  const std::string hash = sha256Hex(bytes).substr(0, 32);
  const fs::path dir = uploadsDir_ / hash;
  fs::create_directories(dir);
  const fs::path file = dir / name;
  if (!fs::exists(file)) {
    const fs::path tmp = dir / ("." + name + ".tmp");
    {
      std::ofstream out(tmp, std::ios::binary);
      out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
      if (!out) throw Error(ErrorCode::kIo, "cannot store the upload");
    }
    fs::rename(tmp, file);
  }
  ModelRef ref{"uploads/" + hash + "/" + name, file, versionOf(file)};
  try {
    scene(ref);
  } catch (...) {
    std::error_code ec;
    fs::remove_all(dir, ec);
    throw;
  }
  return ref;
}

nlohmann::json ModelStore::describe(const ModelRef& ref) {
  const auto s = scene(ref);
  nlohmann::json textures = nlohmann::json::array();
  size_t found = 0;
  for (const TextureReport& t : s->textureReports) {
    textures.push_back({{"reference", t.reference}, {"found", t.found}});
    found += t.found;
  }
  const Bounds& b = s->bounds;
  std::error_code ec;
  return {{"id", ref.id},
          {"format", s->stats.format},
          {"bytes", fs::file_size(ref.file, ec)},
          {"meshes", s->stats.meshes},
          {"instances", s->stats.instances},
          {"triangles", s->stats.triangles},
          {"materials", s->materials.size()},
          {"bounds",
           {{"min", {b.min.x, b.min.y, b.min.z}},
            {"max", {b.max.x, b.max.y, b.max.z}},
            {"radius", b.radius}}},
          {"textures",
           {{"found", found}, {"missing", s->textureReports.size() - found}, {"list", textures}}},
          {"warnings", s->warnings}};
}

}  // namespace atelier::server
