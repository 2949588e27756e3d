// Uploads of a model with its companions: several files or one .zip, readable names, errors
// for people, nothing left behind by a refused upload.
#include <gtest/gtest.h>
#include <httplib.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "server_process.hpp"
#include "test_paths.hpp"
#include "zip_archive.hpp"

namespace atelier::test {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// Debian's assimp-testmodels (a test dependency): a glTF with its .bin and texture, an OBJ
// with its .mtl and five textures.
const fs::path kBox = "/usr/share/assimp/models/glTF2/BoxTextured-glTF";
const fs::path kObj = "/usr/share/assimp/models/OBJ";

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

httplib::MultipartFormDataItems filesOf(const fs::path& dir,
                                        const std::vector<std::string>& names) {
  httplib::MultipartFormDataItems items;
  for (const std::string& n : names)
    items.push_back({"file", read(dir / n), n, "application/octet-stream"});
  return items;
}

class Uploads : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    data_ = new fs::path(processOutputDir("upload-data"));
    fs::remove_all(*data_);
    server_ = new ServerProcess({"--models", samplePath("").string(), "-q", "--allow-upload",
                                 "--data-dir", data_->string()});
  }
  static void TearDownTestSuite() {
    delete server_;
    delete data_;
  }
  httplib::Client client() {
    httplib::Client c("127.0.0.1", server_->port());
    c.set_read_timeout(60, 0);
    return c;
  }
  // Hidden entries under the data folder: none may be left by a refused upload (.tmp-) or by
  // the start-up check that the filesystem can publish uploads (.probe-).
  static std::size_t temporaries() {
    std::size_t n = 0;
    for (const auto& e : fs::recursive_directory_iterator(*data_))
      n += e.path().filename().string().rfind('.', 0) == 0;
    return n;
  }
  static fs::path* data_;
  static ServerProcess* server_;
};
fs::path* Uploads::data_ = nullptr;
ServerProcess* Uploads::server_ = nullptr;

TEST_F(Uploads, AGltfWithItsBinAndTextureAsFilesOrAsAZipIsOneModel) {
  auto c = client();
  auto files =
      c.Post("/api/v1/models",
             filesOf(kBox, {"BoxTextured.gltf", "BoxTextured0.bin", "CesiumLogoFlat.png"}));
  ASSERT_TRUE(files);
  ASSERT_EQ(files->status, 201) << files->body;
  const json model = json::parse(files->body);
  EXPECT_EQ(model["name"], "BoxTextured.gltf");
  EXPECT_EQ(model["textures"]["found"], 1);
  EXPECT_EQ(model["textures"]["missing"], 0);
  const std::string zip = makeZip({{"box/BoxTextured.gltf", read(kBox / "BoxTextured.gltf")},
                                   {"box/BoxTextured0.bin", read(kBox / "BoxTextured0.bin")},
                                   {"box/CesiumLogoFlat.png", read(kBox / "CesiumLogoFlat.png")},
                                   {"__MACOSX/box/._BoxTextured.gltf", "resource fork"}});
  auto zipped = c.Post("/api/v1/models", {{"file", zip, "BoxTextured.zip", "application/zip"}});
  ASSERT_TRUE(zipped);
  ASSERT_EQ(zipped->status, 201) << zipped->body;
  const json fromZip = json::parse(zipped->body);
  EXPECT_EQ(fromZip["name"], "box/BoxTextured.gltf");
  EXPECT_EQ(fromZip["textures"]["found"], 1);
  // The list names uploads by their file, not by their hash.
  const json list = json::parse(c.Get("/api/v1/models")->body)["models"];
  bool listed = false;
  for (const json& m : list)
    if (m["id"] == fromZip["id"]) {
      listed = true;
      EXPECT_EQ(m["name"], "box/BoxTextured.gltf");
      EXPECT_TRUE(m["uploaded"].get<bool>());
    }
  EXPECT_TRUE(listed) << list.dump();
  auto r = c.Get("/api/v1/render?width=48&height=48&model=" + fromZip["id"].get<std::string>());
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200) << r->body;
  EXPECT_EQ(temporaries(), 0u);
}

TEST_F(Uploads, AnObjWithItsMtlAndTexturesFindsThemAndAMissingMtlIsAWarning) {
  auto c = client();
  auto all = c.Post("/api/v1/models",
                    filesOf(kObj, {"spider.obj", "spider.mtl", "SpiderTex.jpg", "wal67ar_small.jpg",
                                   "wal69ar_small.jpg", "drkwood2.jpg", "engineflare1.jpg"}));
  ASSERT_TRUE(all);
  ASSERT_EQ(all->status, 201) << all->body;
  EXPECT_EQ(json::parse(all->body)["textures"]["found"], 5) << all->body;
  EXPECT_EQ(json::parse(all->body)["warnings"].size(), 0u) << all->body;
  auto alone = c.Post("/api/v1/models", filesOf(kObj, {"spider.obj"}));
  ASSERT_TRUE(alone);
  ASSERT_EQ(alone->status, 201) << alone->body;
  const std::string warnings = json::parse(alone->body)["warnings"].dump();
  EXPECT_NE(warnings.find("'spider.mtl'"), std::string::npos) << warnings;
}

TEST_F(Uploads, ErrorsSayWhatIsWrongWithoutPathsOrImporterInternals) {
  auto c = client();
  auto lonely = c.Post("/api/v1/models", filesOf(kBox, {"BoxTextured.gltf"}));
  ASSERT_TRUE(lonely);
  EXPECT_EQ(lonely->status, 422) << lonely->body;
  const std::string message = json::parse(lonely->body)["error"]["message"];
  EXPECT_EQ(message.rfind("BoxTextured.gltf: ", 0), 0u) << "named by its file: " << message;
  EXPECT_NE(message.find("'BoxTextured0.bin'"), std::string::npos) << message;
  for (const char* internal : {"uploads/", data_->c_str(), "referenced file", "importer"})
    EXPECT_EQ(message.find(internal), std::string::npos) << internal << " in " << message;
  EXPECT_FALSE(json::parse(lonely->body)["error"]["detail"].get<std::string>().empty())
      << "the importer's own words stay available to developers";

  auto empty = c.Post("/api/v1/models?filename=empty.obj", std::string("# nothing\n"), "model/obj");
  ASSERT_TRUE(empty);
  EXPECT_EQ(empty->status, 422);
  EXPECT_NE(
      json::parse(empty->body)["error"]["message"].get<std::string>().find("empty or cut short"),
      std::string::npos)
      << empty->body;

  auto two = c.Post("/api/v1/models", filesOf(kObj, {"spider.obj", "box.obj"}));
  ASSERT_TRUE(two);
  EXPECT_EQ(two->status, 400);
  EXPECT_NE(json::parse(two->body)["error"]["message"].get<std::string>().find("main=NAME"),
            std::string::npos);
  auto items = filesOf(kObj, {"spider.obj", "box.obj"});
  items.push_back({"main", "box.obj", "", ""});
  auto chosen = c.Post("/api/v1/models", items);
  ASSERT_TRUE(chosen);
  EXPECT_EQ(chosen->status, 201) << chosen->body;
  EXPECT_EQ(json::parse(chosen->body)["name"], "box.obj");

  auto slip =
      c.Post("/api/v1/models", {{"file", makeZip({{"../../outside.obj", read(kObj / "box.obj")}}),
                                 "evil.zip", "application/zip"}});
  ASSERT_TRUE(slip);
  EXPECT_EQ(slip->status, 400) << slip->body;
  EXPECT_FALSE(fs::exists(data_->parent_path() / "outside.obj"));
  auto damaged = c.Post("/api/v1/models",
                        {{"file", std::string("PK\x03\x04junk", 8), "a.zip", "application/zip"}});
  ASSERT_TRUE(damaged);
  EXPECT_EQ(damaged->status, 400);
  EXPECT_EQ(temporaries(), 0u) << "a refused upload left files behind";
  EXPECT_EQ(c.Get("/api/v1/health")->status, 200);
}

TEST(UploadLimits, AZipThatUnpacksPastTheUploadLimitIsRefusedWhileInflating) {
  const fs::path data = processOutputDir("upload-bomb");
  fs::remove_all(data);
  ServerProcess s({"--models", samplePath("").string(), "-q", "--allow-upload", "--data-dir",
                   data.string(), "--max-upload-mb", "2"});
  httplib::Client c("127.0.0.1", s.port());
  c.set_read_timeout(60, 0);
  // 40 MiB of zeros: a few KiB on the wire, far past the 2 MiB limit unpacked.
  const std::string bomb = makeZip({{"model.obj", "v 0 0 0\n" + std::string(40u << 20, ' ')}});
  ASSERT_LT(bomb.size(), 1u << 20);
  auto r = c.Post("/api/v1/models", {{"file", bomb, "bomb.zip", "application/zip"}});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 413) << r->body;
  EXPECT_EQ(json::parse(r->body)["error"]["field"], "file");
  std::size_t files = 0;
  for (const auto& e : fs::recursive_directory_iterator(data)) files += e.is_regular_file();
  EXPECT_EQ(files, 0u);
  EXPECT_EQ(c.Get("/api/v1/health")->status, 200);
}

}  // namespace
}  // namespace atelier::test
