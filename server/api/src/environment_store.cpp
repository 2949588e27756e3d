#include "environment_store.hpp"

#include "atelier/core/error.hpp"
#include "atelier/core/file_extension.hpp"
#include "atelier/media/environment_decode.hpp"
#include "folder_paths.hpp"

namespace atelier::server {

namespace fs = std::filesystem;

EnvironmentStore::EnvironmentStore(const fs::path& modelsDir, std::size_t maxFileBytes,
                                   std::size_t cacheBytes)
    : modelsDir_(fs::weakly_canonical(modelsDir)),
      maxFileBytes_(maxFileBytes),
      cache_(cacheBytes) {}

EnvironmentRef EnvironmentStore::resolve(const std::string& id) const {
  const auto file = fileInside(modelsDir_, id);
  if (!file)
    throw Error(ErrorCode::kNotFound,
                "unknown environment '" + id + "': name an image file in the models folder",
                "environment");
  const std::string ext = lowerExtension(*file);
  if (ext != "hdr" && ext != "png" && ext != "jpg" && ext != "jpeg")
    throw Error(ErrorCode::kInvalidArgument,
                "environment '" + id + "' must be a .hdr, .png or .jpg image", "environment");
  return {id, *file, fileVersion(*file)};
}

std::optional<JobEnvironment> EnvironmentStore::loaded(const EnvironmentRef& ref) {
  return cache_.get(ref.id + "@" + ref.version);
}

JobEnvironment EnvironmentStore::load(const EnvironmentRef& ref) {
  const std::string key = ref.id + "@" + ref.version;
  if (auto hit = cache_.get(key)) return *hit;
  JobEnvironment env;
  try {
    env = readJobEnvironment(ref.file, ref.id, "environment '" + ref.id + "'", maxFileBytes_);
  } catch (const Error& e) {
    throw Error(e.code(), e.what(), "environment");
  }
  cache_.put(key, env, env.image->rgb.size() * sizeof(float));
  return env;
}

}  // namespace atelier::server
