// Model import as the import worker's child does it (import_worker.cpp): loadScene with the
// worker's ImportOptions, serializeScene, then the server's deserializeScene. The first byte
// picks the file's extension (Assimp picks its importer by it), the rest is the file.
#include <signal.h>
#include <stdlib.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <string_view>

#include "atelier/api/server_options.hpp"
#include "atelier/core/error.hpp"
#include "atelier/core/scene.hpp"
#include "atelier/core/scene_blob.hpp"
#include "atelier/import/scene_import.hpp"
#include "isolate.hpp"

namespace {

namespace fs = std::filesystem;

// Every extension Assimp 5.2 reads. Append only: the seeds' first bytes index this list.
constexpr std::array<std::string_view, 70> kExtensions = {
    "obj",       "gltf",    "glb",  "fbx",  "ply",      "stl",    "3ds",  "dae", "off",   "md2",
    "md3",       "md5mesh", "mdl",  "hmp",  "ms3d",     "lwo",    "lws",  "ac",  "x",     "smd",
    "q3o",       "ase",     "csm",  "b3d",  "irrmesh",  "xgl",    "ogex", "3mf", "blend", "nff",
    "raw",       "cob",     "dxf",  "ter",  "mesh.xml", "3d",     "ac3d", "acc", "amf",   "ask",
    "assbin",    "bsp",     "bvh",  "enff", "ifc",      "ifczip", "iqm",  "irr", "lxo",   "md5anim",
    "md5camera", "mdc",     "mesh", "mot",  "ndo",      "pk3",    "pmx",  "prj", "q3s",   "scn",
    "sib",       "step",    "stp",  "uc",   "vta",      "x3d",    "x3db", "xml", "zae",   "zgl"};

// What the server passes (ServerOptions::maxTriangles, ModelStore -> ImporterPool -> worker).
const std::size_t kMaxTriangles = atelier::server::ServerOptions{}.maxTriangles;

// Removes the directories of fuzzing processes that died mid-input (a crash, a timeout,
// libFuzzer ending a -fork job), which no destructor removed.
void removeStale(const fs::path& base) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(base, ec)) {
    int pid = 0;
    if (std::sscanf(e.path().filename().c_str(), "atelier-fuzz-%d-", &pid) == 1 && pid > 0 &&
        kill(pid, 0) != 0 && errno == ESRCH)
      fs::remove_all(e.path(), ec);
  }
}

// The input as a model file in a fresh directory of its own (the sandbox's read root),
// removed with everything in it.
class TempModel {
 public:
  TempModel(std::string_view extension, const std::uint8_t* data, std::size_t size) {
    static const fs::path base = [] {
      std::error_code ec;
      const fs::path b = fs::is_directory("/dev/shm", ec) ? "/dev/shm" : "/tmp";
      removeStale(b);
      return b;
    }();
    std::string dir = (base / ("atelier-fuzz-" + std::to_string(getpid()) + "-XXXXXX")).string();
    if (!mkdtemp(dir.data())) {
      std::perror("fuzz_scene_import: mkdtemp");
      std::abort();
    }
    dir_ = dir;
    file_ = dir_ / ("model." + std::string(extension));
    std::ofstream out(file_, std::ios::binary);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    if (!out.flush()) {
      std::perror("fuzz_scene_import: writing the model");
      std::abort();
    }
  }
  ~TempModel() {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  TempModel(const TempModel&) = delete;
  TempModel& operator=(const TempModel&) = delete;
  const fs::path& dir() const { return dir_; }
  const fs::path& file() const { return file_; }

 private:
  fs::path dir_, file_;
};

[[noreturn]] void fail(const char* why, const std::string& detail = {}) {
  std::fprintf(stderr, "fuzz_scene_import: %s%s%s\n", why, detail.empty() ? "" : ": ",
               detail.c_str());
  __builtin_trap();
}

void importLikeTheWorker(const fs::path& file) {
  std::string blob;
  try {
    atelier::ImportOptions options;  // importInChild sets these two, no more
    options.maxTriangles = kMaxTriangles;
    options.displayName = "fuzz/" + file.filename().string();
    blob = atelier::serializeScene(*atelier::loadScene(file, options));
  } catch (const atelier::Error&) {
    return;  // invalid or too large: the worker answers 'E', the server 422
  }
  // Other exceptions escape on purpose: the worker would turn them into a 422 too, but
  // loadScene promises only atelier::Error, so one is a finding in our code.

  // The server's side (ImporterPool::import). scene_blob.hpp: never fails for loadScene's scene.
  atelier::SceneBlobLimits limits;
  limits.maxTriangles = kMaxTriangles;
  std::shared_ptr<const atelier::Scene> scene;
  try {
    scene = atelier::deserializeScene(blob, limits);
  } catch (const atelier::Error& e) {
    fail("the server refuses the blob of a scene loadScene returned", e.what());
  }
  for (const atelier::Mesh& m : scene->meshes)
    for (std::uint32_t i : m.indices)
      if (i >= m.vertices.size()) fail("the reader let a bad index through");
  if (atelier::serializeScene(*scene) != blob) fail("the blob does not survive a round trip");
}

}  // namespace

// The worker's child has RLIMIT_AS (4 GiB): a huge allocation fails there (bad_alloc, NULL),
// as corrupt element counts make it (AllocationBudget only refuses it after malloc). Under ASan
// it does so too, instead of a report or libFuzzer's malloc limit calling it a crash.
extern "C" const char* __asan_default_options() {
  return "allocator_may_return_null=1:max_allocation_size_mb=4096";
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const TempModel model(kExtensions[data[0] % kExtensions.size()], data + 1, size - 1);
  const auto body = [&] { importLikeTheWorker(model.file()); };
  if (atelier::fuzz::runIsolated)
    atelier::fuzz::runIsolated(model.dir(), body);  // the forking replay: a sandboxed child
  else
    body();
  return 0;
}
