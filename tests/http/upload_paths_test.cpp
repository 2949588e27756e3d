// Hostile names in uploads: every route and form (raw body, multipart, zip; with and without
// main) with absolute, "../", encoded, backslashed and symlinked names must create nothing
// outside the data dir, publish no id that climbs, and let no model read a file outside its own
// bundle (the second hostile round's critical finding).
#include <gtest/gtest.h>
#include <httplib.h>

#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "server_process.hpp"
#include "test_paths.hpp"
#include "zip_archive.hpp"

namespace atelier::test {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

void write(const fs::path& p, const std::string& bytes) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << bytes;
}

// Three vertices (0,0,0), (x,0,0), (0,y,0) as a glTF buffer. The secret's (1234, 5678) would
// show in a model's bounds if a model could read it.
std::string triangleFloats(float x, float y) {
  const float v[9] = {0, 0, 0, x, 0, 0, 0, y, 0};
  return {reinterpret_cast<const char*>(v), sizeof v};
}

// A one-triangle glTF whose buffer is the file at `uri` (relative to the glTF).
std::string gltfReading(const std::string& uri) {
  return json{{"asset", {{"version", "2.0"}}},
              {"buffers", {{{"uri", uri}, {"byteLength", 36}}}},
              {"bufferViews", {{{"buffer", 0}, {"byteLength", 36}}}},
              {"accessors",
               {{{"bufferView", 0},
                 {"componentType", 5126},
                 {"count", 3},
                 {"type", "VEC3"},
                 {"min", {0, 0, 0}},
                 {"max", {1, 1, 0}}}}},
              {"meshes", {{{"primitives", {{{"attributes", {{"POSITION", 0}}}}}}}}},
              {"nodes", {{{"mesh", 0}}}},
              {"scenes", {{{"nodes", {0}}}}},
              {"scene", 0}}
      .dump();
}

// Every file and folder under `root` except `skip`, with each file's bytes.
std::map<std::string, std::string> snapshot(const fs::path& root, const fs::path& skip) {
  std::map<std::string, std::string> out;
  for (auto it = fs::recursive_directory_iterator(root); it != fs::recursive_directory_iterator();
       ++it) {
    if (it->path() == skip) {
      it.disable_recursion_pending();
      continue;
    }
    const std::string rel = it->path().lexically_relative(root).string();
    out[rel] = it->is_regular_file() ? read(it->path()) : std::string("<dir>");
  }
  return out;
}

class UploadPaths : public ::testing::TestWithParam<bool> {
 protected:
  void SetUp() override {
    base_ = processOutputDir(GetParam() ? "upload-paths-inproc" : "upload-paths");
    fs::remove_all(base_);
    write(base_ / "models/box.obj", read(samplePath("knot.obj")));
    write(base_ / "outside/secret.bin", triangleFloats(1234, 5678));
    std::vector<std::string> args = {"--models",   (base_ / "models").string(),
                                     "-q",         "--allow-upload",
                                     "--data-dir", (base_ / "data").string()};
    if (GetParam()) args.emplace_back("--in-process-imports");  // no Landlock: the IO system alone
    server_ = std::make_unique<ServerProcess>(args);
    before_ = snapshot(base_, base_ / "data");
  }
  httplib::Client client() {
    httplib::Client c("127.0.0.1", server_->port());
    c.set_read_timeout(60, 0);
    return c;
  }
  // The answer's status; a 201's id and name must stay inside uploads/<hash>/.
  int check(const httplib::Result& r, const std::string& what) {
    if (!r) {
      ADD_FAILURE() << what << ": no answer";
      return 0;
    }
    if (r->status == 201) {
      const json m = json::parse(r->body);
      const std::string id = m["id"];
      EXPECT_EQ(id.rfind("uploads/", 0), 0u) << what << ": " << id;
      EXPECT_EQ(id.find(".."), std::string::npos) << what << ": " << id;
      EXPECT_EQ(id.find("//"), std::string::npos) << what << ": " << id;
      EXPECT_LT(m["bounds"]["max"][0].get<double>(), 1000) << what << " read the secret";
    }
    return r->status;
  }
  fs::path base_;
  std::unique_ptr<ServerProcess> server_;
  std::map<std::string, std::string> before_;
};

TEST_P(UploadPaths, HostileNamesInEveryFormCreateNothingOutsideTheDataDir) {
  auto c = client();
  const std::string obj = read(samplePath("knot.obj"));
  const std::string abs = (base_ / "outside/abs.obj").string();
  // Raw bodies, ?filename= decoded by the router (so %2F arrives as '/').
  for (const std::string& query : std::vector<std::string>{
           "filename=" + abs, "filename=" + abs + "&main=abs.obj", "filename=../../models/x.obj",
           "filename=../../models/x.obj&main=x.obj", "filename=..%2F..%2Fmodels%2Fy.obj&main=y.obj",
           "filename=a/../../../outside/z.obj", "filename=..%5C..%5Cw.obj", "filename=c:x.obj"}) {
    EXPECT_EQ(check(c.Post("/api/v1/models?" + query, obj, "model/obj"), query), 400) << query;
  }
  // Multipart names, with and without a main field.
  for (const std::string& name : std::vector<std::string>{
           "../../../outside/y.obj", abs, "..\\..\\w.obj", "ok/../../../outside/v.obj"})
    for (bool withMain : {false, true}) {
      httplib::MultipartFormDataItems items = {{"file", obj, name, "model/obj"}};
      if (withMain) items.push_back({"main", fs::path(name).filename().string(), "", ""});
      EXPECT_EQ(check(c.Post("/api/v1/models", items), name), 400) << name;
    }
  // Zips: climbing and absolute entries are refused; a symlink entry is dropped, so a file
  // "through" it lands in a real folder of the bundle.
  EXPECT_EQ(check(c.Post("/api/v1/models", {{"file", makeZip({{"../../models/q.obj", obj}}),
                                             "a.zip", "application/zip"}}),
                  "zip ../"),
            400);
  EXPECT_EQ(
      check(c.Post("/api/v1/models", {{"file", makeZip({{abs, obj}}), "b.zip", "application/zip"}}),
            "zip absolute"),
      400);
  const std::string linked =
      makeZip({{"link/q.obj", obj}}, {{"link", (base_ / "outside").string()}});
  EXPECT_EQ(check(c.Post("/api/v1/models", {{"file", linked, "c.zip", "application/zip"}}),
                  "zip symlink"),
            201);
  // A file and a folder of one name: a 400 naming it, not the file system's "Not a directory".
  const auto clash =
      c.Post("/api/v1/models",
             {{"file", makeZip({{"a", "x"}, {"a/m.obj", obj}}), "d.zip", "application/zip"}});
  EXPECT_EQ(check(clash, "file and folder"), 400);
  if (clash) {
    EXPECT_NE(clash->body.find("'a' and a folder of the same name"), std::string::npos)
        << clash->body;
  }
  // A name that only looks encoded is a name: stored as such, inside the bundle.
  const auto encoded = c.Post("/api/v1/models", {{"file", obj, "%2e%2e%2fe.obj", "model/obj"}});
  EXPECT_EQ(check(encoded, "literal %2e"), 201);

  EXPECT_EQ(snapshot(base_, base_ / "data"), before_) << "a file outside the data dir changed";
  EXPECT_FALSE(fs::exists(abs));
  // Only first-party models and uploads/<hash>/ ids are listed.
  for (const json& m : json::parse(c.Get("/api/v1/models")->body)["models"]) {
    const std::string id = m["id"];
    EXPECT_TRUE(id == "box.obj" || id.rfind("uploads/", 0) == 0) << id;
  }
  // Refused uploads leave nothing: no temporaries and no empty folders.
  for (const auto& e : fs::recursive_directory_iterator(base_ / "data")) {
    EXPECT_NE(e.path().filename().string().rfind(".tmp-", 0), 0u) << e.path();
    if (e.is_directory()) {
      EXPECT_FALSE(fs::is_empty(e.path())) << e.path();
    }
  }
  EXPECT_EQ(c.Get("/api/v1/health")->status, 200);
}

TEST_P(UploadPaths, AModelReadsNothingOutsideItsOwnBundle) {
  auto c = client();
  // The chain the second hostile round found: a glTF written beside a secret by a climbing
  // name, whose buffer is the secret.
  const auto beside = c.Post("/api/v1/models?filename=../../../outside/m.gltf&main=m.gltf",
                             gltfReading("secret.bin"), "model/gltf+json");
  EXPECT_EQ(check(beside, "beside"), 400);
  // A bundle whose glTF names the secret by "../" from inside the upload folder.
  for (const std::string& uri :
       std::vector<std::string>{"../../../outside/secret.bin", "../../../../outside/secret.bin",
                                (base_ / "outside/secret.bin").string()}) {
    const auto r = c.Post("/api/v1/models", {{"file", gltfReading(uri), "m.gltf", "model/gltf"}});
    EXPECT_EQ(check(r, uri), 422) << uri << ": " << (r ? r->body : "");
  }
  // The same glTF with its buffer inside the bundle is a model (the test can pass).
  const auto own = c.Post("/api/v1/models", {{"file", gltfReading("b/own.bin"), "m.gltf", ""},
                                             {"file", triangleFloats(1, 2), "b/own.bin", ""}});
  EXPECT_EQ(check(own, "own"), 201) << (own ? own->body : "");
  EXPECT_EQ(snapshot(base_, base_ / "data"), before_);
}

INSTANTIATE_TEST_SUITE_P(Isolation, UploadPaths, ::testing::Values(false, true),
                         [](const auto& info) { return info.param ? "InProcess" : "Sandboxed"; });

}  // namespace
}  // namespace atelier::test
