// Frame memory stays within --render-memory-mb (MSAA reduced to fit, refused when even one
// sample does not), and one client's burst of jobs does not push back another client's (the
// timing tests under load are in overload_test.cpp).
#include <gtest/gtest.h>

#include <future>
#include <nlohmann/json.hpp>
#include <thread>

#include "raw_http.hpp"
#include "server_process.hpp"
#include "test_paths.hpp"

namespace atelier::test {
namespace {

using namespace std::chrono_literals;

std::string get(const std::string& target) {
  return "GET " + target + " HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n";
}

nlohmann::json health(int port) {
  return nlohmann::json::parse(rawRequest(port, get("/api/v1/health")).body);
}

TEST(FrameMemory, FewerSamplesWhenTheBudgetIsShortAndARefusalWhenNoneFit) {
  ServerProcess s(
      {"--models", sourceDir().string() + "/samples", "-q", "--render-memory-mb", "64"});
  // 1024x1024 cel: ~69 bytes a pixel at 4 samples (G-buffer targets + passes) and 8 MB of
  // images is over 64 MiB; at 2 samples (~45 bytes a pixel) it fits.
  const RawResponse reduced = rawRequest(
      s.port(), get("/api/v1/render?model=knot.obj&style=cel&width=1024&height=1024&samples=4"),
      60s);
  ASSERT_EQ(reduced.status, 200) << reduced.body;
  EXPECT_EQ(headerOf(reduced, "x-atelier-samples"), "2");
  // 2048x2048 cel needs ~140 MiB even with one sample: refused, naming the flag.
  const RawResponse refused = rawRequest(
      s.port(), get("/api/v1/render?model=knot.obj&style=cel&width=2048&height=2048&samples=1"),
      60s);
  EXPECT_EQ(refused.status, 413) << refused.body;
  EXPECT_NE(refused.body.find("--render-memory-mb"), std::string::npos) << refused.body;
  // Small renders keep their samples.
  const RawResponse small =
      rawRequest(s.port(), get("/api/v1/render?model=knot.obj&width=320&height=240&samples=4"));
  EXPECT_EQ(headerOf(small, "x-atelier-samples"), "4");
}

TEST(FrameMemory, WorkersTogetherNeverHoldMoreThanTheBudget) {
  ServerProcess s({"--models", sourceDir().string() + "/samples", "-q", "--workers", "2",
                   "--render-memory-mb", "96"});
  // Four ~55 MiB frames at once from two workers: they take turns rather than hold 110 MiB.
  std::vector<std::future<int>> renders;
  for (int i = 0; i < 4; ++i)
    renders.push_back(std::async(std::launch::async, [&s, i] {
      return rawRequest(s.port(),
                        get("/api/v1/render?model=knot.obj&style=cel&width=1024&height=1024&"
                            "samples=2&seed=" +
                            std::to_string(i)),
                        120s)
          .status;
    }));
  for (auto& r : renders) EXPECT_EQ(r.get(), 200);
  const nlohmann::json memory = health(s.port())["render_memory"];
  EXPECT_EQ(memory["budget_mb"].get<double>(), 96);
  EXPECT_GT(memory["peak_mb"].get<double>(), 40);  // the frames were counted
  EXPECT_LE(memory["peak_mb"].get<double>(), 96);
  // What stays taken between jobs is what the workers keep for reuse: at most half.
  EXPECT_LE(memory["used_mb"].get<double>(), 48);
}

TEST(FairQueue, OneClientsBurstDoesNotPushBackAnothersJob) {
  ServerProcess s({"--models", sourceDir().string() + "/samples", "-q", "--workers", "1"});
  const auto job = [](int seed) {
    return get("/api/v1/render?model=knot.obj&style=watercolor&width=800&height=600&seed=" +
               std::to_string(seed));
  };
  // Client A (127.0.0.1) queues eight jobs, then client B (127.0.0.2) one.
  std::vector<RawConnection> a;
  for (int i = 0; i < 8; ++i) {
    a.emplace_back(s.port());
    a.back().send(job(i));
  }
  std::this_thread::sleep_for(100ms);
  RawConnection b(s.port(), "127.0.0.2");
  b.send(job(100));
  const auto done = [](const std::string& bytes) { return hasCompleteResponse(bytes); };
  const std::vector<RawResponse> bAnswer = parseResponses(b.receive(120s, done));
  ASSERT_EQ(bAnswer.size(), 1u);
  EXPECT_EQ(bAnswer[0].status, 200);
  // B was served after at most the job in progress and the one A had taken next: most of
  // A's are still waiting (first in, first out would have served all eight first).
  int aDone = 0;
  for (RawConnection& c : a)
    if (hasCompleteResponse(c.receive(0ms, done))) ++aDone;
  EXPECT_LE(aDone, 3) << "client B's job waited behind client A's burst";
  for (RawConnection& c : a) c.receive(120s, done);
}

}  // namespace
}  // namespace atelier::test
