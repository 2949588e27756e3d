// A server in a fleet: every response names its instance, and SIGTERM drains it the way a
// rolling update needs (not ready but still serving for --drain-delay, then closed, exit 0),
// while SIGINT closes at once.
#include <gtest/gtest.h>

#include <signal.h>

#include <chrono>
#include <thread>

#include "raw_http.hpp"
#include "server_process.hpp"
#include "test_paths.hpp"

namespace atelier::test {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

std::string get(const std::string& target) {
  return "GET " + target + " HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n";
}

TEST(Fleet, EveryResponseNamesItsInstance) {
  ServerProcess s({"--models", sourceDir().string() + "/samples", "-q", "--instance", "pod-7"});
  for (const char* target : {"/api/v1/health/live", "/api/v1/health/ready",
                             "/api/v1/render?model=knot.obj&width=32&height=32", "/nowhere",
                             "/api/v1/render?model=missing.obj"}) {
    const RawResponse r = rawRequest(s.port(), get(target));
    EXPECT_NE(r.head.find("X-Atelier-Instance: pod-7\r\n"), std::string::npos) << target << "\n"
                                                                               << r.head;
  }
  // A request the transport refuses (not HTTP) carries it too.
  const RawResponse bad = rawRequest(s.port(), "NOT HTTP AT ALL\r\n\r\n");
  EXPECT_EQ(bad.status, 400);
  EXPECT_NE(bad.head.find("X-Atelier-Instance: pod-7"), std::string::npos) << bad.head;
}

TEST(Fleet, SigtermReportsNotReadyWhileServingThenExitsZero) {
  ServerProcess s({"--models", sourceDir().string() + "/samples", "-q", "--drain-delay", "2"});
  ASSERT_EQ(rawRequest(s.port(), get("/api/v1/health/ready")).status, 200);
  const auto start = Clock::now();
  kill(s.pid(), SIGTERM);
  std::this_thread::sleep_for(300ms);
  const RawResponse ready = rawRequest(s.port(), get("/api/v1/health/ready"));
  EXPECT_EQ(ready.status, 503);
  EXPECT_NE(ready.body.find("\"reason\": \"draining\""), std::string::npos) << ready.body;
  // Still serving during the drain delay: a render and liveness.
  EXPECT_EQ(rawRequest(s.port(), get("/api/v1/render?model=gear.obj&width=48&height=48")).status,
            200);
  EXPECT_EQ(rawRequest(s.port(), get("/api/v1/health/live")).status, 200);
  EXPECT_EQ(s.wait(30), 0);
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  EXPECT_GE(seconds, 2.0);  // the drain delay was kept
  EXPECT_LT(seconds, 10.0);
}

TEST(Fleet, SigintSkipsTheDrainDelay) {
  ServerProcess s({"--models", sourceDir().string() + "/samples", "-q", "--drain-delay", "30"});
  const auto start = Clock::now();
  kill(s.pid(), SIGINT);
  EXPECT_EQ(s.wait(10), 0);
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - start).count(), 5.0);
}

}  // namespace
}  // namespace atelier::test
