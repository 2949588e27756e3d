// The server keys a model by the content of every file it reads: a texture replaced beside a
// glTF gives a new image and ETag at once; a touch, a copy elsewhere or a fresh clone (new
// dates, same bytes) keep the ETag.
#include <gtest/gtest.h>
#include <httplib.h>

#include <chrono>

#include "atelier/media/png.hpp"
#include "image_compare.hpp"
#include "server_process.hpp"
#include "test_paths.hpp"

namespace atelier::test {
namespace {

namespace fs = std::filesystem;

fs::path crateFolder(const std::string& name) {
  fs::path dir = processOutputDir("content-key-http") / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (const char* f : {"crate.gltf", "crate.bin", "crate.png"})
    fs::copy_file(samplePath(f), dir / f);
  return dir;
}

struct Answer {
  int status = 0;
  std::string etag, cache, body;
};

Answer get(const ServerProcess& server, const std::string& url,
           const std::string& ifNoneMatch = "") {
  httplib::Client c("127.0.0.1", server.port());
  c.set_read_timeout(120, 0);
  httplib::Headers headers;
  if (!ifNoneMatch.empty()) headers.emplace("If-None-Match", ifNoneMatch);
  auto r = c.Get(url, headers);
  if (!r) return {};
  return {r->status, r->get_header_value("ETag"), r->get_header_value("X-Atelier-Cache"), r->body};
}

const std::string kRender = "/api/v1/render?model=crate.gltf&width=96&height=72&style=phong";
const std::string kTurn = "/api/v1/turntable?model=crate.gltf&width=48&height=36&frames=2&fps=2";

TEST(HttpContentKey, AReplacedTextureChangesTheImageAndTheEtag) {
  const fs::path dir = crateFolder("replaced");
  ServerProcess server({"--models", dir.string(), "-q"});
  const Answer first = get(server, kRender);
  ASSERT_EQ(first.status, 200);
  const Answer turn = get(server, kTurn);
  ASSERT_EQ(turn.status, 200);

  // A flat red texture in place of the crate's planks: the .gltf itself is untouched.
  const Image red = solidImage(64, 64, {230, 20, 20, 255});
  writeFileAtomic(dir / "crate.png", encodePng(red));

  const Answer revalidate = get(server, kRender, first.etag);
  EXPECT_EQ(revalidate.status, 200) << "the old ETag must not revalidate a changed model";
  EXPECT_NE(revalidate.etag, first.etag);
  EXPECT_NE(revalidate.body, first.body);
  EXPECT_EQ(revalidate.cache, "miss");
  const Answer turnAfter = get(server, kTurn, turn.etag);
  EXPECT_EQ(turnAfter.status, 200);
  EXPECT_NE(turnAfter.etag, turn.etag);
}

TEST(HttpContentKey, NewDatesOrAnotherFolderKeepTheEtag) {
  const fs::path dir = crateFolder("dated");
  std::string etag, turnEtag;
  {
    ServerProcess server({"--models", dir.string(), "-q"});
    const Answer first = get(server, kRender);
    ASSERT_EQ(first.status, 200);
    etag = first.etag;
    turnEtag = get(server, kTurn).etag;
    // Every file touched, none changed: re-read, same key, the cached image answers.
    for (const char* f : {"crate.gltf", "crate.bin", "crate.png"})
      fs::last_write_time(dir / f, fs::file_time_type::clock::now() + std::chrono::seconds(5));
    const Answer touched = get(server, kRender, etag);
    EXPECT_EQ(touched.status, 304);
    EXPECT_EQ(touched.etag, etag);
  }
  // A fresh clone elsewhere (new dates, another path) served by another server: same ETags.
  ServerProcess other({"--models", crateFolder("clone/elsewhere").string(), "-q"});
  EXPECT_EQ(get(other, kRender).etag, etag);
  EXPECT_EQ(get(other, kTurn).etag, turnEtag);
}

}  // namespace
}  // namespace atelier::test
