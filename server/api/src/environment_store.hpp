#pragma once
// Environment images for the pbr style, named by clients (`environment=`): files in the models
// folder, read and decoded once per version and kept in a byte-bounded LRU.
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>

#include "atelier/core/render_job.hpp"
#include "lru_cache.hpp"

namespace atelier::server {

// An environment file a client named, found but not read.
struct EnvironmentRef {
  std::string id;              // as the client spelt it, relative to the models folder
  std::filesystem::path file;  // canonical, inside the models folder
  std::string version;         // changes when the file changes (size + mtime)
};

class EnvironmentStore {
 public:
  // `modelsDir` must exist (ModelStore checks it first). A file may have at most `maxFileBytes`;
  // decoded images (at most 1024 x 512 linear RGB floats, 6 MiB each) are kept up to
  // `cacheBytes`.
  EnvironmentStore(const std::filesystem::path& modelsDir, std::size_t maxFileBytes,
                   std::size_t cacheBytes);

  // The file `id` names: a .hdr, .png, .jpg or .jpeg below the models folder, spelt as model
  // ids are ("sky/loft.hdr"), never an upload. Reads nothing but the folder (cheap enough for
  // an I/O thread). Throws, naming the field "environment": Error(kNotFound) for an id that
  // is unsafe (see isSafeId), leaves the folder or names no file, Error(kInvalidArgument) for
  // another extension.
  EnvironmentRef resolve(const std::string& id) const;

  // The decoded environment if this version is cached (never reads), else nullopt.
  std::optional<JobEnvironment> loaded(const EnvironmentRef& ref);

  // The decoded environment: read (at most maxFileBytes) and decoded once per version; may
  // block for a second on a large .hdr. Concurrent first requests may each decode it; all get
  // equal images. Throws, naming the field "environment": Error(kLimitExceeded) for a file over
  // maxFileBytes, Error(kInvalidArgument) for bytes that are not a 2:1 image or one over
  // 4096 x 2048 pixels, or a file that cannot be read.
  JobEnvironment load(const EnvironmentRef& ref);

  std::size_t cachedBytes() const { return cache_.bytes(); }

 private:
  std::filesystem::path modelsDir_;
  std::size_t maxFileBytes_;
  LruCache<std::string, JobEnvironment> cache_;  // key: id + "@" + file version
};

}  // namespace atelier::server
