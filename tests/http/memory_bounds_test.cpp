// Memory that one request used to be able to take (the second hostile round): clients that ask
// for a large image and never read it (200 took 1.9 GB: the server now holds one copy of a
// cached image however many wait for it, stays live, and cuts readers that take nothing for
// --write-stall-ms), and a 200 KiB upload whose texture decodes to 256 MiB, referenced twice
// (1.4 GB: now decoded once and halved to --max-texture-side).
#include <gtest/gtest.h>

#include <httplib.h>

#include <atomic>
#include <cstdio>
#include <fstream>
#include <future>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "atelier/media/png.hpp"
#include "raw_http.hpp"
#include "server_process.hpp"
#include "test_paths.hpp"

namespace atelier::test {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

const auto& get = getRequest;

TEST(SlowReaders, ShareOneCachedImageStayLiveAndAreCutWhenTheyTakeNothing) {
  ServerProcess s({"--models", samplePath("").string(), "-q", "--write-stall-ms", "1500"});
  // 2048x2048 watercolor: paper grain everywhere, a PNG of about 5 MB, more than the kernel's
  // largest send buffer (4 MiB here) takes, so every reader's write stays pending in the server.
  const std::string target =
      "/api/v1/render?model=knot.obj&style=watercolor&width=2048&height=2048&format=png";
  const RawResponse first = rawRequest(s.port(), get(target), 120s);
  ASSERT_EQ(first.status, 200) << first.body;
  const double imageMb = static_cast<double>(first.body.size()) / (1 << 20);
  ASSERT_GT(imageMb, 4.2) << "the image fits in a socket's buffers";
  const double before = residentMb(s.pid());
  constexpr int kReaders = 100;
  std::vector<RawConnection> readers;
  for (int i = 0; i < kReaders; ++i) {
    readers.emplace_back(s.port(), nullptr, 4096);  // a small window: the write stays pending
    readers.back().send(get(target));
  }
  std::this_thread::sleep_for(700ms);
  // While they wait the server answers at once.
  const auto asked = Clock::now();
  EXPECT_EQ(rawRequest(s.port(), get("/api/v1/health/live"), 5s).status, 200);
  EXPECT_LT(Clock::now() - asked, 1s) << "liveness stalled behind the slow readers";
  const double during = residentMb(s.pid());
  // One shared copy and the allocator's noise: a copy per reader would be 100 x the image.
  EXPECT_LT(during - before, 10 * imageMb)
      << "RSS " << before << " -> " << during << " MiB with " << kReaders << " readers of a "
      << imageMb << " MiB image";
  // A reader that takes nothing for the stall time is cut (a reset or EOF after what the
  // socket buffers held).
  std::this_thread::sleep_for(2500ms);
  int cut = 0;
  for (RawConnection& r : readers) cut += r.closedByPeer(2s);
  EXPECT_EQ(cut, kReaders);
  EXPECT_EQ(rawRequest(s.port(), get(target), 30s).status, 200);
}

// Readers that never read, each of a different cached image: the bound counts each buffer
// being written once, so past --max-response-memory-mb the next large response is a 503 with
// Retry-After, and once the readers go the same image is served.
TEST(SlowReaders, DistinctImagesBeingWrittenStayWithinTheResponseMemory) {
  ServerProcess s({"--models", samplePath("").string(), "-q", "--max-response-memory-mb", "6"});
  // 2048x2048 watercolors: about 5 MB of PNG each, more than a socket's buffers take (so the
  // write stays pending), and two of them more than 6 MiB.
  const auto view = [](int i) {
    return get(
        "/api/v1/render?model=knot.obj&style=watercolor&width=2048&height=2048"
        "&format=png&azimuth=" +
        std::to_string(10 * i));
  };
  for (int i = 0; i < 2; ++i) {
    const RawResponse r = rawRequest(s.port(), view(i), 60s);
    ASSERT_EQ(r.status, 200);
    ASSERT_GT(r.body.size(), 4'500'000u) << "the image fits in a socket's buffers";
  }
  RawConnection first(s.port(), nullptr, 4096);  // a small window: the write stays pending
  first.send(view(0));
  std::this_thread::sleep_for(300ms);
  RawConnection second(s.port(), nullptr, 4096);
  second.send(view(1));
  const std::string head = second.receive(
      5s, [](const std::string& b) { return b.find("\r\n\r\n") != std::string::npos; });
  EXPECT_EQ(head.rfind("HTTP/1.1 503", 0), 0u) << head.substr(0, 200);
  EXPECT_NE(head.find("Retry-After: 1"), std::string::npos);
  // The same image as the first reader's is the same buffer: it is counted once, and sent.
  RawConnection twin(s.port(), nullptr, 4096);
  twin.send(view(0));
  EXPECT_EQ(
      twin.receive(5s, [](const std::string& b) { return b.find("\r\n\r\n") != std::string::npos; })
          .rfind("HTTP/1.1 200", 0),
      0u);
}

// An 8192x8192 PNG of one colour: about 250 KiB on the wire, 256 MiB decoded.
std::string textureBomb(std::uint8_t shade) {
  Image image(8192, 8192);
  for (std::size_t i = 0; i < image.rgba.size(); i += 4) {
    image.rgba[i] = shade;
    image.rgba[i + 1] = 90;
    image.rgba[i + 2] = 40;
    image.rgba[i + 3] = 255;
  }
  const std::vector<std::uint8_t> png = encodePng(image, {.compressionLevel = 9});
  return {png.begin(), png.end()};
}

// An OBJ whose two materials name one texture two ways, and the files of its upload.
httplib::MultipartFormDataItems bombUpload(const std::string& png) {
  const std::string obj =
      "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nvt 1 1\n"
      "usemtl a\nf 1/1 2/2 3/3\nusemtl b\nf 2/2 4/4 3/3\n";
  const std::string mtl = "newmtl a\nKd 1 1 1\nmap_Kd t.png\nnewmtl b\nKd 1 1 1\nmap_Kd ./t.png\n";
  return {{"file", obj, "m.obj", ""}, {"file", mtl, "m.mtl", ""}, {"file", png, "t.png", ""}};
}

TEST(TextureBombs, ADecodedTextureIsHeldOnceAndHalvedToTheLargestUsefulSide) {
  const std::string bombs[2] = {textureBomb(200), textureBomb(100)};
  ASSERT_LT(bombs[0].size(), 1u << 20);
  ServerProcess s({"--models", samplePath("").string(), "-q", "--allow-upload", "--data-dir",
                   processOutputDir("texture-bomb").string()});
  const double before = residentMb(s.pid());
  std::atomic<bool> done{false};
  auto peak = std::async(std::launch::async, [&] {
    double most = 0;
    while (!done) {
      most = std::max(most, residentMb(s.pid()));
      std::this_thread::sleep_for(10ms);
    }
    return most;
  });
  // Two at once, as the hostile round sent them.
  std::future<httplib::Result> ups[2];
  for (int i = 0; i < 2; ++i)
    ups[i] = std::async(std::launch::async, [&, i] {
      httplib::Client c("127.0.0.1", s.port());
      c.set_read_timeout(120, 0);
      return c.Post("/api/v1/models", bombUpload(bombs[i]));
    });
  for (auto& up : ups) {
    const httplib::Result r = up.get();
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 201) << r->body;
    const nlohmann::json model = nlohmann::json::parse(r->body);
    EXPECT_EQ(model["textures"]["found"], 2) << r->body;
    EXPECT_NE(model["warnings"].dump().find("used at 4096x4096"), std::string::npos) << r->body;
  }
  done = true;
  const double most = peak.get(), after = residentMb(s.pid());
  std::printf("two texture bombs at once: RSS %.0f MiB before, %.0f peak, %.0f after\n", before,
              most, after);
  // Each model keeps one 4096x4096 texture (64 MiB); the blob it came in goes once decoded.
  // Before: both spellings decoded at 8192x8192, 1.4 GB for one upload and 3.4 GB for two.
  EXPECT_LT(after - before, 2 * 64 + 100) << "RSS " << before << " -> " << after << " MiB";
  EXPECT_LT(most - before, 2 * 3 * 64 + 100) << "peak RSS " << most << " MiB";
  EXPECT_EQ(rawRequest(s.port(), get("/api/v1/health/live")).status, 200);
}

}  // namespace
}  // namespace atelier::test
