// environment= in render, sheet and turntable requests: files in the models folder only, read
// and decoded off the I/O thread once per version, bounded, and part of the response's key.
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "atelier/api/api_server.hpp"
#include "exchange.hpp"
#include "hdr_writer.hpp"
#include "instant_renders.hpp"
#include "test_paths.hpp"

namespace atelier::test {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

void writeFile(const fs::path& p, const std::vector<std::uint8_t>& bytes) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()),
             static_cast<std::streamsize>(bytes.size()));
}

struct Answer {
  int status = 0;
  std::string etag;
  std::string body;  // a JSON error's document
  // The error object of a JSON error (null otherwise).
  json error() const {
    const json doc = json::parse(body, nullptr, false);
    return doc.is_object() && doc.contains("error") ? doc["error"] : json();
  }
};

class EnvironmentRequests : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(processOutputDir("environment-requests"));
    fs::remove_all(*dir_);
    const fs::path models = *dir_ / "models";
    fs::create_directories(models / "sky");
    fs::copy_file(samplePath("knot.obj"), models / "knot.obj");
    writeFile(models / "sky/warm.hdr", uniformHdrFile(64, 32, 200, 120, 60));
    writeFile(models / "sky/square.hdr", uniformHdrFile(32, 32, 200, 120, 60));
    writeFile(models / "sky/.hidden.hdr", uniformHdrFile(64, 32, 1, 2, 3));
    writeFile(models / "notes.txt", {'h', 'i'});
    writeFile(models / "sky/garbage.hdr", {'#', '?', 'R', 'A', 'D', 'I', 'A', 'N', 'C', 'E'});
    // Outside the models folder, and a link to it from inside.
    writeFile(*dir_ / "outside.hdr", uniformHdrFile(64, 32, 9, 9, 9));
    fs::create_symlink(*dir_ / "outside.hdr", models / "sky/link-out.hdr");
    // One byte over the 64 MiB bound, sparse (no disk), with a valid header.
    {
      const auto header = uniformHdrFile(64, 32, 1, 1, 1);
      writeFile(models / "sky/huge.hdr", header);
      fs::resize_file(models / "sky/huge.hdr", (std::uintmax_t{64} << 20) + 1);
    }
    server::ServerOptions o;
    o.models = models;
    o.quiet = true;
    o.isolateImports = false;  // /proc/self/exe is this test, not atelier-bin
    auto renders = std::make_unique<InstantRenders>();
    renders_ = renders.get();
    api_ = new server::ApiServer(o, std::move(renders));
  }

  static Answer get(const std::string& path, const std::string& query) {
    return answerOf(http::exchange("GET " + path + "?" + query + " HTTP/1.1\r\nHost: x\r\n\r\n",
                                   *api_, http::ServerLimits()));
  }
  static Answer post(const std::string& body) {
    return answerOf(
        http::exchange("POST /api/v1/render HTTP/1.1\r\nHost: x\r\nContent-Type: "
                       "application/json\r\nContent-Length: " +
                           std::to_string(body.size()) + "\r\n\r\n" + body,
                       *api_, http::ServerLimits()));
  }
  static Answer answerOf(const std::string& raw) {
    Answer a;
    a.status = std::stoi(raw.substr(9, 3));
    if (const auto at = raw.find("\r\nETag: "); at != std::string::npos)
      a.etag = raw.substr(at + 8, raw.find("\r\n", at + 8) - at - 8);
    if (raw.find("Content-Type: application/json") != std::string::npos)
      a.body = raw.substr(raw.find("\r\n\r\n") + 4);
    return a;
  }
  static bool live() { return get("/api/v1/health/live", "").status == 200; }

  static fs::path* dir_;
  static server::ApiServer* api_;
  static InstantRenders* renders_;
};
fs::path* EnvironmentRequests::dir_ = nullptr;
server::ApiServer* EnvironmentRequests::api_ = nullptr;
InstantRenders* EnvironmentRequests::renders_ = nullptr;

const std::string kRender = "model=knot.obj&style=pbr&width=8&height=8&seed=4";

TEST_F(EnvironmentRequests, AFileInTheModelsFolderLightsTheJobAndKeysItsResponse) {
  const Answer builtin = get("/api/v1/render", kRender);
  ASSERT_EQ(builtin.status, 200);
  EXPECT_EQ(renders_->lastEnvironmentKey, 0u);
  const Answer warm = get("/api/v1/render", kRender + "&environment=sky/warm.hdr");
  ASSERT_EQ(warm.status, 200) << warm.error();
  const std::uint64_t key = renders_->lastEnvironmentKey;
  EXPECT_NE(key, 0u) << "the render got the decoded image";
  EXPECT_NE(warm.etag, builtin.etag);
  // The same job again is the cached response; POST names it the same way.
  const int before = renders_->submitted;
  EXPECT_EQ(get("/api/v1/render", kRender + "&environment=sky/warm.hdr").etag, warm.etag);
  EXPECT_EQ(renders_->submitted, before);
  const Answer posted = post(R"({"model": "knot.obj", "style": "pbr", "width": 9, "height": 8,
                                 "seed": 4, "environment": "sky/warm.hdr"})");
  EXPECT_EQ(posted.status, 200) << posted.error();
  EXPECT_EQ(renders_->lastEnvironmentKey, key);
  // Sheets and turntables take it too.
  EXPECT_EQ(get("/api/v1/sheet", kRender + "&styles=pbr,cel&environment=sky/warm.hdr").status, 200);
  EXPECT_EQ(get("/api/v1/turntable", kRender + "&frames=3&environment=sky/warm.hdr").status, 200);
  EXPECT_EQ(renders_->lastEnvironmentKey, key);
}

TEST_F(EnvironmentRequests, ANewVersionOfTheFileIsANewResponse) {
  const fs::path file = *dir_ / "models/sky/changing.hdr";
  writeFile(file, uniformHdrFile(64, 32, 10, 20, 30));
  const Answer first = get("/api/v1/render", kRender + "&environment=sky/changing.hdr");
  ASSERT_EQ(first.status, 200) << first.error();
  const std::uint64_t firstKey = renders_->lastEnvironmentKey;
  writeFile(file, uniformHdrFile(64, 32, 90, 20, 30));
  fs::last_write_time(file, fs::last_write_time(file) + std::chrono::seconds(5));
  const Answer second = get("/api/v1/render", kRender + "&environment=sky/changing.hdr");
  ASSERT_EQ(second.status, 200) << second.error();
  EXPECT_NE(second.etag, first.etag);
  EXPECT_NE(renders_->lastEnvironmentKey, firstKey) << "decoded again, not the cached image";
}

// Names from clients are hostile: nothing outside the models folder is read, nothing hidden,
// nothing but images; a bad file is a 4xx naming the field, and the server stays healthy.
TEST_F(EnvironmentRequests, HostileNamesAndFilesAreRefusedNamingTheField) {
  struct Case {
    std::string name;
    int status;
  };
  const std::vector<Case> cases = {
      {"..%2Foutside.hdr", 404},
      {"sky/..%2F..%2Foutside.hdr", 404},
      {"%2Fetc%2Fpasswd", 404},
      {"sky%5Cwarm.hdr", 404},
      {"sky/link-out.hdr", 404},
      {"sky/.hidden.hdr", 404},
      {"sky/missing.hdr", 404},
      {"sky", 404},
      {"", 400},
      {std::string(1100, 'a') + ".hdr", 400},
      {"notes.txt", 400},
      {"knot.obj", 400},
      {"sky/square.hdr", 400},
      {"sky/garbage.hdr", 400},
      {"sky/huge.hdr", 413},
  };
  for (const Case& c : cases) {
    const Answer a = get("/api/v1/render", kRender + "&environment=" + c.name);
    EXPECT_EQ(a.status, c.status) << c.name.substr(0, 40) << ": " << a.error();
    EXPECT_EQ(a.error()["field"], "environment") << c.name.substr(0, 40) << ": " << a.error();
    const std::string message = a.error()["message"].is_string() ? a.error()["message"] : "";
    EXPECT_EQ(message.find(dir_->string()), std::string::npos) << "no server path: " << message;
    EXPECT_TRUE(live());
  }
  EXPECT_EQ(post(R"({"model": "knot.obj", "environment": 3})").error()["field"], "environment");
  EXPECT_EQ(get("/api/v1/turntable", kRender + "&frames=3&environment=sky/huge.hdr").status, 413);
}

}  // namespace
}  // namespace atelier::test
