// Timing under load: each test here loads both cores for seconds and measures what it gets, so
// ctest runs them one at a time (RUN_SERIAL), never beside another test's load.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <future>
#include <nlohmann/json.hpp>
#include <thread>

#include "raw_http.hpp"
#include "server_process.hpp"
#include "test_paths.hpp"

namespace atelier::test {
namespace {

using namespace std::chrono_literals;

const auto& get = getRequest;

TEST(Deadlines, AHugePassStopsWithinAStripe) {
  ServerProcess s({"--models", sourceDir().string() + "/samples", "-q", "--workers", "1",
                   "--timeout-ms", "1500", "--render-memory-mb", "2048"});
  // One 4096x4096 watercolor pass takes seconds here; drawn in 1 Mpx stripes with a deadline
  // check between them, the worker is free a stripe after the 504.
  const RawResponse heavy = rawRequest(
      s.port(),
      get("/api/v1/render?model=knot.obj&style=watercolor&width=4096&height=4096&samples=1"), 60s);
  EXPECT_EQ(heavy.status, 504);
  // Asked right after the 504, with its own 1.5 s: served (a whole pass would still be running).
  const RawResponse small =
      rawRequest(s.port(), get("/api/v1/render?model=knot.obj&width=64&height=48"), 30s);
  EXPECT_EQ(small.status, 200) << small.body;
}

// A hostile model of 20,000 copies of one face, framed to fill the image: each batch of
// triangles draws thousands of layers of the whole frame. Batches are sized by the area their
// triangles cover as the camera sees them, not only by their count, so the deadline stops it
// within a batch however it is framed. Before,
// one batch held all 20,000 triangles (16 s of drawing here, the 504 long sent) and the next
// client's render waited behind it.
TEST(Deadlines, StackedTrianglesStopWithinABatch) {
  const std::filesystem::path dir = processOutputDir("stacked-models");
  std::filesystem::create_directories(dir);
  {
    std::ofstream stacked(dir / "stacked.obj");
    stacked << "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
    for (int i = 0; i < 20000; ++i) stacked << "f 1 2 3\n";
    // The same with one tiny face far behind: the bounding sphere is 500 wide, but the box
    // fit of a front view frames the stack. An estimate from the sphere alone was 10^5 low.
    std::ofstream far(dir / "stacked-far.obj");
    far << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 -1000\nv 0.001 0 -1000\nv 0 0.001 -1000\n";
    for (int i = 0; i < 20000; ++i) far << "f 1 2 3\n";
    far << "f 4 5 6\n";
  }
  std::filesystem::copy_file(samplePath("knot.obj"), dir / "knot.obj",
                             std::filesystem::copy_options::overwrite_existing);
  ServerProcess s({"--models", dir.string(), "-q", "--workers", "1", "--timeout-ms", "1500"});
  ASSERT_EQ(rawRequest(s.port(), get("/api/v1/render?model=knot.obj&width=64&height=48")).status,
            200);  // GL warmed up, knot imported
  // Framed on the sphere, zoomed in (distance), and framed on the box of a far-flung model.
  int azimuth = 10;
  for (const char* heavy : {"model=stacked.obj&width=512&height=512",
                            "model=stacked.obj&width=512&height=512&distance=0.02",
                            "model=stacked-far.obj&width=512&height=512&view=front"}) {
    EXPECT_EQ(rawRequest(s.port(), get(std::string("/api/v1/render?") + heavy), 60s).status, 504)
        << heavy;
    const RawResponse small =
        rawRequest(s.port(),
                   get("/api/v1/render?model=knot.obj&width=64&height=48&azimuth=" +
                       std::to_string(azimuth++)),
                   30s);
    EXPECT_EQ(small.status, 200) << "after " << heavy << ": " << small.body;
  }
}

// A worker that is idle gives back the targets it keeps when another worker waits for frame
// memory: a 4096x4096 render after a 2048x2048 watercolor (whose worker kept its targets) was
// a 504 at 30 s on an idle server, 3 times in 3.
TEST(FrameMemory, AnIdleWorkerGivesBackWhatItKeepsForAnotherWorker) {
  // With the warm-up, as served: each worker keeps the targets of its warm-up renders too.
  ServerProcess s({"--models", sourceDir().string() + "/samples", "-q", "--warmup"});
  while (nlohmann::json::parse(rawRequest(s.port(), get("/api/v1/health")).body)["warm_workers"] !=
         2)
    std::this_thread::sleep_for(100ms);
  for (int round = 0; round < 2; ++round) {
    const std::string turn = "&azimuth=" + std::to_string(10 * round);
    EXPECT_EQ(
        rawRequest(
            s.port(),
            get("/api/v1/render?model=knot.obj&style=watercolor&width=2048&height=2048" + turn),
            60s)
            .status,
        200);
    const auto start = std::chrono::steady_clock::now();
    const RawResponse big = rawRequest(
        s.port(), get("/api/v1/render?model=knot.obj&style=phong&width=4096&height=4096" + turn),
        60s);
    EXPECT_EQ(big.status, 200) << big.body;
    EXPECT_LT(std::chrono::steady_clock::now() - start, 20s) << "it waited for memory";
  }
}

// Under overload the server starts only jobs that can finish by their deadline: 8 clients
// together get at least 70% of the images one client gets (the second hostile round: 14 a
// minute against 30, the rest 504s of renders cut off at their deadlines, started too late).
TEST(Deadlines, EightClientsGetMostOfTheImagesOneClientGets) {
  ServerProcess s(
      {"--models", samplePath("").string(), "-q", "--workers", "1", "--timeout-ms", "2500"});
  std::atomic<int> azimuth{0};
  // Each client asks for a new view (no cache hits) as soon as it has its answer.
  const auto images = [&](int clients, std::chrono::seconds length) {
    const auto end = std::chrono::steady_clock::now() + length;
    std::vector<std::future<int>> counts;
    for (int c = 0; c < clients; ++c)
      counts.push_back(std::async(std::launch::async, [&] {
        int ok = 0;
        while (std::chrono::steady_clock::now() < end) {
          const RawResponse r =
              rawRequest(s.port(),
                         get("/api/v1/render?model=knot.obj&style=watercolor&width=768&height=768"
                             "&azimuth=" +
                             std::to_string(azimuth++ % 3600 / 10.0)),
                         30s);
          ok += r.status == 200;
          if (r.status == 503) std::this_thread::sleep_for(50ms);  // refused at once: a pause
        }
        return ok;
      }));
    int total = 0;
    for (auto& c : counts) total += c.get();
    return total;
  };
  images(1, 2s);  // the style's cost is learnt
  const int one = images(1, 12s);
  const int eight = images(8, 12s);
  std::printf("images in 12 s: 1 client %d, 8 clients %d\n", one, eight);
  EXPECT_GE(one, 6) << "the job is too slow for this test";
  // 70%: the bar; near 100% on a quiet machine (the worker is never idle).
  EXPECT_GE(eight, 0.7 * one);
}

}  // namespace
}  // namespace atelier::test
