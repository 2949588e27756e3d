#pragma once
// The models a server can render: files under --models (and uploads under the data
// directory), imported once and kept in an LRU of CPU-side scenes, re-imported when the file
// changes on disk.
#include <chrono>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "atelier/core/scene.hpp"
#include "atelier/import/scene_import.hpp"
#include "lru_cache.hpp"
#include "upload_bundle.hpp"

namespace atelier::engine {
class ImporterPool;
}  // namespace atelier::engine

namespace atelier::server {

struct ModelRef {
  std::string id;              // relative path with '/', e.g. "knot.obj", "uploads/ab12.../x.glb"
  std::filesystem::path file;  // canonical path inside a root
  std::string version;         // changes when the file changes (size + mtime)
  std::filesystem::path root;  // the tree its import may read: an upload's bundle folder;
                               // empty = the file's own folder
};

// The name people read for a model: its id, or for uploads the path after the hash
// ("uploads/<hash>/duck/duck.gltf" is "duck/duck.gltf").
std::string displayName(const std::string& id);

class ModelStore {
 public:
  // Throws Error(kInvalidArgument) when `modelsDir` is not a directory. Imports run in
  // `importer`'s sandboxed processes when given, else in this process.
  ModelStore(const std::filesystem::path& modelsDir, const std::filesystem::path& uploadsDir,
             std::size_t cacheBytes, ImportOptions options,
             engine::ImporterPool* importer = nullptr);

  // Every model file under the roots (formats Assimp reads), sorted by id.
  std::vector<ModelRef> list() const;

  // Resolves an id to a file inside a root. Throws Error(kNotFound) for ids that are absolute,
  // contain "..", backslashes or NUL, leave the root through a symlink, or do not exist.
  ModelRef resolve(const std::string& id) const;

  // The imported scene (imported once per version; concurrent callers share one import).
  // Throws Error(kInvalidModel) / Error(kLimitExceeded) from the import, and Error(kTimeout)
  // to a caller that waits for another's import past `deadline` (the import goes on).
  std::shared_ptr<const Scene> scene(const ModelRef& ref, double* importMs = nullptr,
                                     std::chrono::steady_clock::time_point deadline =
                                         std::chrono::steady_clock::time_point::max());

  // Stores a model with its companions under uploads/<hash of every path and content>/, keeping
  // their relative paths (so the model finds its .bin, .mtl and textures). `main` indexes the
  // model to import; it is validated before the bundle is published whole (a rejected one
  // leaves nothing). Every path must be uploadPath's (Error(kInternal) otherwise) and is
  // written below the bundle's own folder through descriptors, never following a link; the
  // import may read that folder alone. Returns the main model's ref. Throws
  // Error(kInvalidArgument) for two files of one path or a file that is another's folder, the
  // import's errors, and Error(kNoSpace / kIo) when it cannot be written.
  // `deadline` bounds the wait for a free importer (Error(kTimeout)).
  ModelRef storeBundle(std::vector<UploadFile> files, std::size_t main,
                       std::chrono::steady_clock::time_point deadline =
                           std::chrono::steady_clock::time_point::max());

  // The scene if it is imported already and none of the files it read changed since (a stat
  // each; never imports, never waits), else null.
  std::shared_ptr<const Scene> loadedScene(const ModelRef& ref);
  // loadedScene, counted as a model cache hit when found (a miss is counted by the scene()
  // call that follows it).
  std::shared_ptr<const Scene> lookUp(const ModelRef& ref);

  // Told of every scene() lookup (hit: the scene was loaded) and every import's duration in
  // seconds (failed ones too), on the caller's thread. Set before serving.
  void setObserver(std::function<void(bool hit)> lookups, std::function<void(double)> imports) {
    lookups_ = std::move(lookups);
    imports_ = std::move(imports);
  }

  // The model's content key (Scene::contentKey: every file its import read) when an import of
  // it is remembered and none of those files changed since (a stat each, nothing read; the
  // scene itself may have left the cache), else nullopt: only an import can tell.
  std::optional<std::string> contentKey(const ModelRef& ref);

  // {id, name, format, bytes, triangles, meshes, materials, bounds, textures found/missing}
  // (imports).
  nlohmann::json describe(const ModelRef& ref, std::chrono::steady_clock::time_point deadline =
                                                   std::chrono::steady_clock::time_point::max());

  std::size_t loaded() const { return cache_.size(); }

 private:
  struct Pending;
  std::filesystem::path modelsDir_, uploadsDir_;
  ImportOptions options_;
  engine::ImporterPool* importer_ = nullptr;
  LruCache<std::string, std::shared_ptr<const Scene>> cache_;  // key: id + content key
  // What each model's last import read, kept longer than its scene (a few hundred bytes).
  struct KnownContent {
    std::vector<SourceFile> sources;
    std::string key;
    std::size_t cost() const {
      std::size_t bytes = sizeof(KnownContent) + key.size();
      for (const SourceFile& f : sources) bytes += sizeof f + f.path.size() + f.sha256.size();
      return bytes;
    }
  };
  LruCache<std::string, std::shared_ptr<const KnownContent>> contents_{std::size_t{4} << 20};
  std::mutex pendingMutex_;
  std::map<std::string, std::shared_ptr<Pending>> pending_;
  std::function<void(bool)> lookups_;
  std::function<void(double)> imports_;
};

}  // namespace atelier::server
