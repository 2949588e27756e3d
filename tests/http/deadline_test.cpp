// Work for requests nobody waits for any more is not done: renders whose client closed the
// connection are dropped from the queue, and a render past its deadline stops between passes.
#include <gtest/gtest.h>

#include <future>
#include <regex>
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

// atelier_renders_dropped_total{reason="REASON"} from /metrics.
long dropped(int port, const std::string& reason) {
  const std::string metrics = rawRequest(port, get("/metrics")).body;
  std::smatch m;
  const std::regex line("atelier_renders_dropped_total\\{reason=\"" + reason + "\"\\} ([0-9]+)");
  return std::regex_search(metrics, m, line) ? std::stol(m[1]) : -1;
}

TEST(Deadlines, RendersOfClientsThatLeftAreDroppedFromTheQueue) {
  ServerProcess s({"--models", sourceDir().string() + "/samples", "-q", "--workers", "1"});
  std::vector<RawConnection> clients;
  for (int i = 0; i < 6; ++i) {
    clients.emplace_back(s.port());
    clients.back().send(
        get("/api/v1/render?model=knot.obj&style=watercolor&width=1024&height="
            "1024&seed=" +
            std::to_string(100 + i)));
  }
  std::this_thread::sleep_for(200ms);  // all queued behind the first
  clients.clear();                     // every client gives up
  const RawResponse small =
      rawRequest(s.port(), get("/api/v1/render?model=knot.obj&width=64&height=48"), 60s);
  EXPECT_EQ(small.status, 200);
  // At most the one already on the worker was rendered; the rest never reached it.
  EXPECT_GE(dropped(s.port(), "client_gone"), 4);
}

TEST(Deadlines, ARenderPastItsDeadlineStopsBetweenPasses) {
  ServerProcess s({"--models", sourceDir().string() + "/samples", "-q", "--workers", "1",
                   "--timeout-ms", "400"});
  // About 2 s of watercolor passes on this machine (docs/PERFORMANCE.md): far past 400 ms.
  const RawResponse heavy = rawRequest(
      s.port(), get("/api/v1/render?model=knot.obj&style=watercolor&width=2048&height=2048"));
  EXPECT_EQ(heavy.status, 504);
  // The worker gives up at the first pass boundary past the deadline (a pass in flight runs
  // out: at 2048x2048 one watercolor pass can take most of a second here).
  long stopped = 0;
  for (int i = 0; i < 100 && (stopped = dropped(s.port(), "deadline")) < 1; ++i)
    std::this_thread::sleep_for(50ms);
  EXPECT_GE(stopped, 1) << "the 504'd render ran to its end";
  // Once the pass that was in flight has run out, small renders are served again (each one
  // asked before that waits behind it and is itself stopped at 400 ms).
  int status = 0;
  for (int i = 0; i < 20 && status != 200; ++i) {
    status = rawRequest(s.port(), get("/api/v1/render?model=knot.obj&width=64&height=48&seed=" +
                                      std::to_string(i)))
                 .status;
    if (status != 200) std::this_thread::sleep_for(250ms);
  }
  EXPECT_EQ(status, 200);
}

// An interactive client names its stream (X-Atelier-Stream): each request supersedes the one
// before, and those still queued are dropped before a GL worker sees them (answered 409). A
// drag of 6 views behind a busy worker renders only the last; another client's stream of the
// same name is its own.
TEST(Deadlines, ARequestSupersededOnItsStreamIsDroppedFromTheQueue) {
  ServerProcess s({"--models", sourceDir().string() + "/samples", "-q", "--workers", "1"});
  const auto ask = [&](const std::string& target, const std::string& stream, const char* from) {
    return std::async(std::launch::async, [&s, target, stream, from] {
      RawConnection c(s.port(), from);
      c.send("GET " + target + " HTTP/1.1\r\nHost: 127.0.0.1\r\n" +
             (stream.empty() ? "" : "X-Atelier-Stream: " + stream + "\r\n") +
             "Connection: close\r\n\r\n");
      const std::string out = c.receive(120s);
      return out.size() > 12 ? std::atoi(out.c_str() + 9) : 0;
    });
  };
  // The worker is busy for a second or two with an unrelated heavy render.
  auto busy =
      ask("/api/v1/render?model=knot.obj&style=watercolor&width=1536&height=1536", "", nullptr);
  std::this_thread::sleep_for(200ms);
  std::vector<std::future<int>> drag;
  for (int i = 0; i < 6; ++i) {
    drag.push_back(
        ask("/api/v1/render?model=knot.obj&width=96&height=72&azimuth=" + std::to_string(10 * i),
            "drag-1", nullptr));
    std::this_thread::sleep_for(30ms);  // queued in this order
  }
  auto other =
      ask("/api/v1/render?model=knot.obj&width=96&height=72&azimuth=5", "drag-1", "127.0.0.2");
  EXPECT_EQ(busy.get(), 200);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(drag[i].get(), 409) << "view " << i;
  EXPECT_EQ(drag[5].get(), 200);
  EXPECT_EQ(other.get(), 200);
  EXPECT_EQ(dropped(s.port(), "superseded"), 5);
  // A malformed stream name is a 400 naming the header.
  const RawResponse bad = rawRequest(
      s.port(),
      "GET /api/v1/render?model=knot.obj HTTP/1.1\r\nHost: x\r\nX-Atelier-Stream: a b\r\n\r\n");
  EXPECT_EQ(bad.status, 400);
  EXPECT_NE(bad.body.find("header.x-atelier-stream"), std::string::npos) << bad.body;
}

// Fair queueing: a small render queued behind heavy ones is taken as soon as the worker is
// free (the cheap lane), not after all of them.
TEST(Deadlines, ASmallRenderDoesNotWaitBehindHeavyOnes) {
  ServerProcess s({"--models", sourceDir().string() + "/samples", "-q", "--workers", "1"});
  const auto ask = [&](const std::string& target) {
    return std::async(std::launch::async, [&s, target] {
      const RawResponse r = rawRequest(s.port(), get(target), 120s);
      return std::make_pair(r.status, std::chrono::steady_clock::now());
    });
  };
  std::vector<std::future<std::pair<int, std::chrono::steady_clock::time_point>>> heavy;
  for (int i = 0; i < 3; ++i) {
    heavy.push_back(
        ask("/api/v1/render?model=knot.obj&style=watercolor&width=1536&height=1536&seed=" +
            std::to_string(10 + i)));
    std::this_thread::sleep_for(50ms);  // queued in this order
  }
  auto small = ask("/api/v1/render?model=knot.obj&width=64&height=48&seed=77");
  const auto [smallStatus, smallDone] = small.get();
  EXPECT_EQ(smallStatus, 200);
  std::vector<std::chrono::steady_clock::time_point> heavyDone;
  for (auto& h : heavy) {
    const auto [status, done] = h.get();
    EXPECT_EQ(status, 200);
    heavyDone.push_back(done);
  }
  // The worker was busy with the first heavy job; the small one came next, before the others.
  EXPECT_LT(smallDone, heavyDone[1]) << "the small render waited behind the queued heavy ones";
}

// A turntable whose client left is answered as a still is: 499 once a frame finds nobody
// waiting (it was a 504 at the deadline, 30 s later, and the frames went on being drawn).
TEST(Deadlines, ATurntableWhoseClientLeftIsA499NotA504) {
  ServerProcess s({"--models", sourceDir().string() + "/samples", "-q", "--workers", "1"});
  {
    RawConnection c(s.port());
    c.send(
        get("/api/v1/turntable?model=knot.obj&style=watercolor&width=512&height=512"
            "&frames=24"));
    std::this_thread::sleep_for(300ms);
  }  // the client leaves
  std::string metrics;
  for (int i = 0; i < 50; ++i) {
    metrics = rawRequest(s.port(), get("/metrics")).body;
    if (metrics.find("route=\"/api/v1/turntable\",status=\"499\"") != std::string::npos) break;
    std::this_thread::sleep_for(200ms);
  }
  EXPECT_NE(metrics.find("route=\"/api/v1/turntable\",status=\"499\""), std::string::npos)
      << metrics.substr(0, 2000);
}

}  // namespace
}  // namespace atelier::test
