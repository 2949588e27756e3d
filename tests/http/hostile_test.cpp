// The server against clients that misbehave: every finding of issue 10, each against a real
// `atelier serve` on a loopback port. `make soak` runs the slow/idle test at full size.
#include <gtest/gtest.h>
#include <httplib.h>
#include <sys/mount.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <fstream>
#include <future>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>
#include <thread>

#include "atelier/core/clock.hpp"
#include "raw_http.hpp"
#include "server_process.hpp"
#include "test_paths.hpp"

namespace atelier::test {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

fs::path hostileModels() {
  static fs::path dir = [] {
    fs::path d = processOutputDir("hostile-models");
    fs::remove_all(d);
    fs::create_directories(d);
    for (const char* f : {"knot.obj", "gear.obj"}) fs::copy_file(samplePath(f), d / f);
    std::ofstream(d / "corrupt.glb") << "glTF\x02 this is not a binary glTF";
    return d;
  }();
  return dir;
}

std::string readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

std::string get(const std::string& target, const std::string& extra = "") {
  return "GET " + target + " HTTP/1.1\r\nHost: 127.0.0.1\r\n" + extra + "\r\n";
}

json errorBody(const RawResponse& r) {
  return json::parse(r.body, nullptr, false);
}

int envInt(const char* name, int fallback) {
  const char* v = std::getenv(name);
  return v ? std::atoi(v) : fallback;
}

class Hostile : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    server = new ServerProcess({"--models", hostileModels().string(), "-q", "--allow-upload",
                                "--data-dir", processOutputDir("hostile-data").string()});
  }
  static void TearDownTestSuite() {
    delete server;
    server = nullptr;
  }
  static int port() { return server->port(); }
  static void expectHealthy() {
    const RawResponse h = rawRequest(port(), get("/api/v1/health"));
    EXPECT_EQ(h.status, 200) << "health after hostile input";
    const RawResponse r =
        rawRequest(port(), get("/api/v1/render?model=knot.obj&width=48&height=32"));
    EXPECT_EQ(r.status, 200) << "a small render after hostile input: " << r.body;
  }
  static void expectBadRequest(const std::string& request, const std::string& field,
                               const std::string& code = "invalid_utf8") {
    const RawResponse r = rawRequest(port(), request);
    EXPECT_EQ(r.status, 400) << request << "\n" << r.head << "\n" << r.body;
    const json e = errorBody(r);
    ASSERT_TRUE(e.contains("error")) << r.body;
    EXPECT_EQ(e["error"]["code"], code) << r.body;
    EXPECT_EQ(e["error"]["field"], field) << r.body;
  }
  static inline ServerProcess* server = nullptr;
};

TEST_F(Hostile, InvalidUtf8AnywhereIsA400NamingTheField) {
  expectBadRequest(get("/%FF"), "path");
  expectBadRequest(get("/api/v1/render?model=%FF"), "query.model");
  expectBadRequest(get("/api/v1/render?%FFx=1"), "query");
  expectBadRequest(get("/api/v1/health", "User-Agent: caf\xff\r\n"), "header.user-agent");
  expectBadRequest(get("/api/v1/render?model=%C0%AF"), "query.model");     // overlong '/'
  expectBadRequest(get("/api/v1/render?model=%ED%A0%80"), "query.model");  // a surrogate
  const std::string body = "{\"model\": \"\xff\"}";
  expectBadRequest(
      "POST /api/v1/render HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
      "Content-Length: " +
          std::to_string(body.size()) + "\r\n\r\n" + body,
      "body", "invalid_json");
  const std::string part =
      "--B\r\nContent-Disposition: form-data; name=\"file\"; filename=\"g\xff.obj\"\r\n\r\n"
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n\r\n--B--\r\n";
  expectBadRequest(
      "POST /api/v1/models HTTP/1.1\r\nHost: x\r\nContent-Type: multipart/form-data; "
      "boundary=B\r\nContent-Length: " +
          std::to_string(part.size()) + "\r\n\r\n" + part,
      "multipart.file");
  expectBadRequest(
      "POST /api/v1/models?filename=%FF.obj HTTP/1.1\r\nHost: x\r\n"
      "Content-Length: 7\r\n\r\nv 0 0 0",
      "query.filename");
  expectHealthy();
}

TEST(HostileServer, LogLinesAreValidJsonWhateverWasSent) {
  ServerProcess s({"--models", hostileModels().string()});
  rawRequest(s.port(), get("/%FF%FE?x=%FF"));
  rawRequest(s.port(), get("/api/v1/health", "User-Agent: \xff\xfe\r\n"));
  rawRequest(s.port(), get("/api/v1/render?model=%22%0A%5C"));
  EXPECT_EQ(rawRequest(s.port(), get("/api/v1/health")).status, 200);
  std::this_thread::sleep_for(200ms);
  int lines = 0;
  std::istringstream log(s.log());
  for (std::string line; std::getline(log, line);) {  // every line, lifecycle ones too
    const json entry = json::parse(line, nullptr, false);
    EXPECT_FALSE(entry.is_discarded()) << "not JSON: " << line;
    lines += !entry.is_discarded() && !entry.contains("event");  // a request's
  }
  EXPECT_EQ(lines, 4);
}

TEST(HostileServer, InvalidUtf8BeforeTheTokenCheck) {
  ServerProcess s({"--models", hostileModels().string(), "--token", "t0k"});
  const RawResponse r = rawRequest(s.port(), get("/api/v1/render?model=%FF"));
  EXPECT_TRUE(r.status == 400 || r.status == 401) << r.head;
  EXPECT_EQ(rawRequest(s.port(), get("/%FF%FE")).status, 400);
  EXPECT_EQ(rawRequest(s.port(), get("/api/v1/health", "Authorization: Bearer t0k\r\n")).status,
            200);
}

TEST_F(Hostile, HeadLimitsAnswer431) {
  std::string many;
  for (int i = 0; i < 150; ++i) many += "X-" + std::to_string(i) + ": 1\r\n";
  RawResponse r = rawRequest(port(), get("/api/v1/health", many));
  EXPECT_EQ(r.status, 431) << r.body;
  r = rawRequest(port(), get("/api/v1/health", "X-Big: " + std::string(20000, 'a') + "\r\n"));
  EXPECT_EQ(r.status, 431) << r.body;
  // A million headers (11 MB): refused after the first 16 KiB, the connection closed.
  RawConnection c(port());
  c.send("GET /api/v1/health HTTP/1.1\r\nHost: x\r\n");
  std::string chunk;
  for (int i = 0; i < 10000; ++i) chunk += "a: 1\r\n";
  for (int i = 0; i < 100 && c.send(chunk); ++i) {
  }
  const auto responses = parseResponses(c.receive(5s, hasCompleteResponse));
  ASSERT_FALSE(responses.empty());
  EXPECT_EQ(responses[0].status, 431);
  expectHealthy();
}

TEST_F(Hostile, RangesAreIgnoredOnGeneratedImages) {
  const std::string target = "/api/v1/render?model=knot.obj&width=64&height=48&seed=77";
  const RawResponse plain = rawRequest(port(), get(target));
  ASSERT_EQ(plain.status, 200);
  std::string ranges = "Range: bytes=0-";
  while (ranges.size() < 8000) ranges += ",0-";
  const RawResponse ranged = rawRequest(port(), get(target, ranges + "\r\n"));
  EXPECT_EQ(ranged.status, 200) << "a Range request must not become a multipart response";
  EXPECT_EQ(ranged.body, plain.body);
  EXPECT_EQ(headerOf(ranged, "accept-ranges"), "none");
}

TEST_F(Hostile, JsonBodyLimitHoldsBeforeTheBodyIsRead) {
  // 50 MB declared on a server that takes 64 MiB uploads: refused from the head alone.
  RawConnection c(port());
  c.send(
      "POST /api/v1/render HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
      "Content-Length: 52428800\r\n\r\n{\"model\":");
  const auto start = Clock::now();
  const auto responses = parseResponses(c.receive(5s, hasCompleteResponse));
  ASSERT_FALSE(responses.empty()) << "no answer before the body was sent";
  EXPECT_EQ(responses[0].status, 413);
  EXPECT_EQ(errorBody(responses[0])["error"]["field"], "body");
  EXPECT_LT(msSince(start), 3000.0) << "the 413 waited for the body";
  // The upload route has its own, larger limit.
  const RawResponse up = rawRequest(port(),
                                    "POST /api/v1/models?filename=x.obj HTTP/1.1\r\n"
                                    "Host: x\r\nContent-Length: 73400320\r\n\r\n");
  EXPECT_EQ(up.status, 413) << "70 MiB is past --max-upload-mb 64";
}

TEST_F(Hostile, SheetCellsCountTowardMaxPixels) {
  const std::string body = json{
      {"model", "knot.obj"},
      {"width", 2048},
      {"height", 2048},
      {"styles",
       {"phong", "cel", "pencil", "gooch", "phong", "cel", "pencil", "gooch",
        "phong"}}}.dump();
  const RawResponse r =
      rawRequest(port(), "POST /api/v1/sheet HTTP/1.1\r\nHost: x\r\nContent-Length: " +
                             std::to_string(body.size()) + "\r\n\r\n" + body);
  EXPECT_EQ(r.status, 413) << r.body;
  EXPECT_NE(r.body.find("--max-pixels"), std::string::npos) << r.body;
}

TEST_F(Hostile, QueryValuesAreParsedStrictly) {
  expectBadRequest(get("/api/v1/sheet?model=knot.obj&styles=cel&columns=abc"), "columns",
                   "invalid_argument");
  expectBadRequest(get("/api/v1/render?model=knot.obj&ortho=maybe"), "ortho", "invalid_argument");
  const std::string base = "/api/v1/render?model=gear.obj&width=64&height=48&ortho=";
  const RawResponse yes = rawRequest(port(), get(base + "yes"));
  const RawResponse one = rawRequest(port(), get(base + "1"));
  const RawResponse no = rawRequest(port(), get(base + "no"));
  ASSERT_EQ(yes.status, 200);
  EXPECT_EQ(yes.body, one.body) << "ortho=yes differs from ortho=1";
  EXPECT_NE(yes.body, no.body) << "ortho=yes rendered a perspective view";
}

TEST_F(Hostile, ErrorsAreNeverCacheableAnd304OnlyRevalidatesImages) {
  for (const std::string& target : {std::string("/api/v1/render?model=corrupt.glb"),
                                    std::string("/api/v1/render?model=nope.obj"),
                                    std::string("/api/v1/render?model=knot.obj&width=99999")}) {
    const RawResponse r = rawRequest(port(), get(target));
    EXPECT_GE(r.status, 400) << target;
    EXPECT_EQ(headerOf(r, "cache-control"), "no-store") << target;
    EXPECT_EQ(headerOf(r, "etag"), "") << target;
  }
  // A job that fails (422) has a deterministic key too: its would-be ETag never revalidates.
  ServerProcess quick({"--models", hostileModels().string(), "-q", "--timeout-ms", "1"});
  const std::string slow = "/api/v1/render?model=gear.obj&style=watercolor&width=1024&height=1024";
  const RawResponse timedOut = rawRequest(quick.port(), get(slow));
  EXPECT_EQ(timedOut.status, 504);
  EXPECT_EQ(headerOf(timedOut, "etag"), "");
  EXPECT_EQ(headerOf(timedOut, "cache-control"), "no-store");
  // The real ETag of that job (from a server that can render it) is not a 304 where the
  // image was never produced.
  const RawResponse real = rawRequest(port(), get(slow));
  ASSERT_EQ(real.status, 200);
  const RawResponse revalidate =
      rawRequest(quick.port(), get(slow, "If-None-Match: " + headerOf(real, "etag") + "\r\n"));
  EXPECT_NE(revalidate.status, 304);
}

// A strict reader of the Prometheus text format (0.0.4): every line a comment or a sample
// with a valid name, well-escaped labels and a number.
void expectValidExposition(const std::string& text, std::size_t maxSeries) {
  static const std::regex sample(
      R"(^([a-zA-Z_:][a-zA-Z0-9_:]*)(\{([a-zA-Z_][a-zA-Z0-9_]*="(\\[\\"n]|[^\\"\n])*")(,([a-zA-Z_][a-zA-Z0-9_]*="(\\[\\"n]|[^\\"\n])*"))*\})? (-?[0-9.e+-]+|\+Inf|NaN)$)");
  static const std::regex comment(R"(^# (HELP|TYPE) [a-zA-Z_:][a-zA-Z0-9_:]* .*$)");
  std::size_t series = 0, pos = 0;
  while (pos < text.size()) {
    const std::size_t eol = text.find('\n', pos);
    ASSERT_NE(eol, std::string::npos) << "the exposition does not end with a newline";
    const std::string line = text.substr(pos, eol - pos);
    pos = eol + 1;
    if (line.rfind('#', 0) == 0) {
      EXPECT_TRUE(std::regex_match(line, comment)) << line;
      continue;
    }
    EXPECT_TRUE(std::regex_match(line, sample)) << "not a valid sample: " << line;
    ++series;
    if (line.rfind("atelier_http_requests_total", 0) == 0 ||
        line.rfind("atelier_response_cache", 0) == 0) {
      const std::string value = line.substr(line.rfind(' ') + 1);
      EXPECT_EQ(value.find_first_not_of("0123456789"), std::string::npos)
          << "a counter that is not an integer: " << line;
    }
  }
  EXPECT_LE(series, maxSeries);
}

TEST_F(Hostile, MetricsStayBoundedAndValid) {
  RawConnection c(port());
  std::string burst;
  for (int i = 0; i < 2000; ++i) burst += get("/no/such/path/" + std::to_string(i));
  burst += get("/x%22,status%3D%22200%22%7D%20999%0Aatelier_queue_depth%2099999");
  burst += get("/api/v1/models/%22%0A", "Connection: close\r\n");
  c.send(burst);
  const auto responses = parseResponses(c.receive(30s));
  EXPECT_EQ(responses.size(), 2002u);
  const std::string metrics = rawRequest(port(), get("/metrics")).body;
  expectValidExposition(metrics, 400);
  EXPECT_EQ(metrics.find("atelier_queue_depth 99999"), std::string::npos) << "a forged series";
  EXPECT_EQ(metrics.find("/no/such"), std::string::npos) << "a client's path became a label";
  EXPECT_NE(metrics.find("route=\"unmatched\",status=\"404\"} "), std::string::npos);
}

TEST_F(Hostile, PipelinedRequestsAreAnsweredInOrder) {
  RawConnection c(port());
  std::string requests;
  for (int i = 0; i < 100; ++i)
    requests += get(i % 2 ? "/api/v1/health" : "/api/v1/nothing-" + std::to_string(i));
  c.send(requests);
  const auto responses = parseResponses(
      c.receive(30s, [](const std::string& d) { return parseResponses(d).size() >= 100; }));
  ASSERT_EQ(responses.size(), 100u);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(responses[i].status, i % 2 ? 200 : 404) << i;
}

TEST_F(Hostile, ImportErrorsNameTheIdNotTheServerPath) {
  const RawResponse r = rawRequest(port(), get("/api/v1/render?model=corrupt.glb"));
  EXPECT_EQ(r.status, 422);
  const std::string message = errorBody(r)["error"]["message"];
  EXPECT_EQ(message.find(hostileModels().string()), std::string::npos) << message;
  EXPECT_EQ(message.rfind("corrupt.glb: ", 0), 0u) << message;
  EXPECT_NE(message.find("could not be read as GLB"), std::string::npos) << message;
}

TEST(HostileServer, ConcurrentUploadsOfOneFileAllSucceed) {
  const fs::path data = processOutputDir("hostile-uploads");
  fs::remove_all(data);
  ServerProcess s(
      {"--models", hostileModels().string(), "-q", "--allow-upload", "--data-dir", data.string()});
  // A 2 MB OBJ, big enough for the writes and imports to overlap.
  std::string obj = readFile(samplePath("gear.obj"));
  while (obj.size() < (2u << 20)) obj += "# padding to make the upload slower to write\n";
  std::vector<std::future<std::pair<int, std::string>>> uploads;
  for (int i = 0; i < 8; ++i)
    uploads.push_back(std::async(std::launch::async, [&] {
      httplib::Client c("127.0.0.1", s.port());
      c.set_read_timeout(60, 0);
      auto r = c.Post("/api/v1/models?filename=gear.obj", obj, "model/obj");
      return r ? std::make_pair(r->status, r->body) : std::make_pair(-1, std::string());
    }));
  std::set<std::string> ids;
  for (auto& f : uploads) {
    const auto [status, body] = f.get();
    EXPECT_EQ(status, 201) << body;
    if (status == 201) ids.insert(json::parse(body)["id"].get<std::string>());
  }
  ASSERT_EQ(ids.size(), 1u) << "the same bytes got different ids";
  const std::string id = *ids.begin();
  httplib::Client c("127.0.0.1", s.port());
  c.set_read_timeout(60, 0);
  EXPECT_EQ(c.Get("/api/v1/render?width=32&height=32&model=" + id)->status, 200);
  // The same bytes under a name that fails to import: refused, and the good upload stays.
  auto bad = c.Post("/api/v1/models?filename=gear.ply", obj, "application/octet-stream");
  ASSERT_TRUE(bad);
  EXPECT_EQ(bad->status, 422) << bad->body;
  EXPECT_EQ(c.Get("/api/v1/render?width=32&height=32&seed=2&model=" + id)->status, 200)
      << "a failed upload deleted an earlier good one";
  for (const auto& entry : fs::recursive_directory_iterator(data))
    EXPECT_EQ(entry.path().filename().string().rfind(".tmp-", 0), std::string::npos)
        << "a temporary file was left: " << entry.path();
}

TEST(HostileServer, RequestBodiesInFlightStayWithinTheBodyMemory) {
  ServerProcess s({"--models", hostileModels().string(), "-q", "--allow-upload",
                   "--max-body-memory-mb", "1", "--data-dir",
                   processOutputDir("body-memory-data").string()});
  std::string obj = readFile(samplePath("gear.obj"));
  while (obj.size() < 700'000) obj += "# padding: 700 kB of body, most of the 1 MiB\n";
  const std::string head =
      "POST /api/v1/models?filename=big.obj HTTP/1.1\r\nHost: x\r\n"
      "Content-Length: " +
      std::to_string(obj.size()) + "\r\n\r\n";
  const std::string job = R"({"model":"gear.obj","width":32,"height":24})";
  const std::string render =
      "POST /api/v1/render HTTP/1.1\r\nHost: x\r\nContent-Length: " + std::to_string(job.size()) +
      "\r\n\r\n" + job;
  // Idle bodies hold nothing: uploads that declare 700 kB and chunked JSON posts (each could
  // be 256 KiB) that send their heads and then nothing...
  std::vector<RawConnection> idle;
  for (int i = 0; i < 4; ++i) {
    idle.emplace_back(s.port());
    idle.back().send(head);
    idle.emplace_back(s.port());
    idle.back().send(
        "POST /api/v1/render HTTP/1.1\r\nHost: x\r\nTransfer-Encoding: chunked\r\n\r\n");
  }
  std::this_thread::sleep_for(200ms);
  // ...so nobody is locked out: a small job and a whole upload still go through.
  EXPECT_EQ(rawRequest(s.port(), render).status, 200);
  const RawResponse first = rawRequest(s.port(), head + obj, 60s);
  EXPECT_TRUE(first.status == 200 || first.status == 201) << first.status << " " << first.body;
  // A slow client holds what it has sent...
  auto slow = std::make_unique<RawConnection>(s.port());
  slow->send(head + obj.substr(0, obj.size() - 1));
  std::this_thread::sleep_for(300ms);
  // ...so a second body that size does not fit: 503 once its bytes pass the bound.
  RawConnection second(s.port());
  second.send(head + obj);
  const auto answers = parseResponses(second.receive(5s, hasCompleteResponse));
  ASSERT_FALSE(answers.empty()) << "the second body was waited for";
  EXPECT_EQ(answers[0].status, 503);
  EXPECT_EQ(headerOf(answers[0], "retry-after"), "1");
  // Small bodies still fit beside it.
  EXPECT_EQ(rawRequest(s.port(), render).status, 200);
  // A body declared larger than all the body memory is refused before any of it is read.
  const RawResponse huge = rawRequest(
      s.port(), "POST /api/v1/models?filename=big.obj HTTP/1.1\r\nHost: x\r\nContent-Length: " +
                    std::to_string(2u << 20) + "\r\n\r\n");
  EXPECT_EQ(huge.status, 503);
  // The slow client gives up: its share is free again and the same upload goes through.
  slow.reset();
  std::this_thread::sleep_for(200ms);
  const RawResponse up = rawRequest(s.port(), head + obj, 60s);
  EXPECT_TRUE(up.status == 200 || up.status == 201) << up.status << " " << up.body;
}

TEST(HostileServer, AFullDiskIs507AndLeavesNoFile) {
  if (geteuid() != 0) GTEST_SKIP() << "needs root to mount a small tmpfs";
  const fs::path data = processOutputDir("hostile-full-disk");
  fs::create_directories(data);
  if (mount("tmpfs", data.c_str(), "tmpfs", 0, "size=1m") != 0)
    GTEST_SKIP() << "cannot mount a tmpfs here";
  {
    ServerProcess s({"--models", hostileModels().string(), "-q", "--allow-upload", "--data-dir",
                     data.string()});
    std::string obj = readFile(samplePath("gear.obj"));
    while (obj.size() < (3u << 20)) obj += "# padding past the size of the disk\n";
    httplib::Client c("127.0.0.1", s.port());
    c.set_read_timeout(60, 0);
    auto r = c.Post("/api/v1/models?filename=big.obj", obj, "model/obj");
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 507) << r->body;
    EXPECT_EQ(json::parse(r->body)["error"]["code"], "no_space");
    std::size_t files = 0;
    for (const auto& entry : fs::recursive_directory_iterator(data))
      files += entry.is_regular_file();
    EXPECT_EQ(files, 0u) << "a partial upload was left on the full disk";
    EXPECT_EQ(c.Get("/api/v1/health")->status, 200);
  }
  umount(data.c_str());
}

// Slow clients (a byte at a time), idle keep-alive connections, readers that never read a
// large cached image and bodies that never arrive, many more than threads: health, a small
// render and a small POST still answer, and memory stays put. `make soak` runs 500 + 1000 +
// 200 + 1000 and prints the figures.
TEST(HostileServer, SlowAndIdleClientsCannotStarveIt) {
  const int slowCount = envInt("ATELIER_SOAK_SLOW", 100);
  const int idleCount = envInt("ATELIER_SOAK_IDLE", 300);
  const int readerCount = envInt("ATELIER_SOAK_READERS", 50);
  const int bodyCount = envInt("ATELIER_SOAK_BODIES", 100);
  const int seconds = envInt("ATELIER_SOAK_SECONDS", 4);
  ServerProcess s({"--models", hostileModels().string(), "-q", "--threads", "4", "--keep-alive",
                   "60", "--head-timeout-ms", std::to_string(1000 * seconds / 2),
                   "--body-timeout-ms", std::to_string(1000 * seconds * 2), "--write-stall-ms",
                   std::to_string(1000 * seconds * 2)});
  // A large image in the cache (paper grain: about 1.5 MB of PNG) for readers that never read.
  const std::string large =
      get("/api/v1/render?model=knot.obj&style=watercolor&width=1024&height=1024&format=png");
  ASSERT_EQ(rawRequest(s.port(), large, 60s).status, 200);
  const double rssBefore = residentMb(s.pid());
  std::vector<RawConnection> readers, bodies;
  for (int i = 0; i < readerCount; ++i) {
    readers.emplace_back(s.port(), nullptr, 4096);
    readers.back().send(large);
  }
  // Bodies declared and never sent: they hold no body memory, so they lock nobody out.
  for (int i = 0; i < bodyCount; ++i) {
    bodies.emplace_back(s.port());
    bodies.back().send("POST /api/v1/render HTTP/1.1\r\nHost: x\r\nContent-Length: 200000\r\n\r\n");
  }
  std::vector<RawConnection> idle;
  for (int i = 0; i < idleCount; ++i) {
    idle.emplace_back(s.port());
    idle.back().send(get("/api/v1/health"));
  }
  for (RawConnection& c : idle) c.receive(10s, hasCompleteResponse);  // now idle keep-alive
  // Each slow client sends a byte every 200 ms and, when the server cuts it at the head
  // deadline, comes straight back (as an attacker would).
  std::vector<std::unique_ptr<RawConnection>> slow;
  const auto slowClient = [&] {
    auto c = std::make_unique<RawConnection>(s.port());
    c->send("GET /api/v1/health HTTP/1.1\r\n");
    return c;
  };
  for (int i = 0; i < slowCount; ++i) slow.push_back(slowClient());
  std::atomic<bool> done{false};
  std::atomic<int> cut{0};
  std::thread dribble([&] {
    while (!done) {
      for (auto& c : slow)
        if (!c->send("X") || c->closedByPeer(0ms)) {
          ++cut;
          c = slowClient();
        }
      std::this_thread::sleep_for(200ms);
    }
  });
  std::vector<double> latencies;
  const auto end = Clock::now() + std::chrono::seconds(seconds);
  int seed = 0;
  const std::string job = R"({"model":"knot.obj","width":32,"height":24})";
  const std::string post =
      "POST /api/v1/render HTTP/1.1\r\nHost: x\r\nContent-Length: " + std::to_string(job.size()) +
      "\r\n\r\n" + job;
  while (Clock::now() < end) {
    for (const std::string& request :
         {get("/api/v1/health"),
          get("/api/v1/render?model=knot.obj&width=64&height=48&seed=" + std::to_string(++seed)),
          post}) {
      const auto t = Clock::now();
      const RawResponse r = rawRequest(s.port(), request, 10s);
      latencies.push_back(msSince(t));
      EXPECT_EQ(r.status, 200) << request.substr(0, request.find('\r'));
    }
  }
  done = true;
  dribble.join();
  const double rssAfter = residentMb(s.pid());
  // The readers share the one cached image; the bodies hold nothing: a copy per reader would
  // be readers x 1.5 MB.
  EXPECT_LT(rssAfter - rssBefore, 100.0) << "RSS " << rssBefore << " -> " << rssAfter << " MiB";
  // Every slow client was cut at the head deadline (408, then closed), not served forever.
  EXPECT_GE(cut.load(), slowCount);
  std::sort(latencies.begin(), latencies.end());
  const double p50 = latencies[latencies.size() / 2];
  const double p99 = latencies[std::min(latencies.size() - 1, latencies.size() * 99 / 100)];
  std::printf(
      "slow=%d idle=%d readers=%d bodies=%d seconds=%d requests=%zu slow_cut=%d p50_ms=%.1f "
      "p99_ms=%.1f max_ms=%.1f rss_mb=%.0f->%.0f\n",
      slowCount, idleCount, readerCount, bodyCount, seconds, latencies.size(), cut.load(), p50, p99,
      latencies.back(), rssBefore, rssAfter);
  // Starvation means seconds to forever (12.8 s for 48 idle connections before); 1 s is the
  // figure the issue asks for, with room for a loaded 2-core CI machine.
  EXPECT_LT(p99, 1000.0);
}

TEST(HostileServer, ConnectionCapClosesIdleFirstThenAnswers503) {
  ServerProcess s({"--models", hostileModels().string(), "-q", "--max-connections", "20",
                   "--keep-alive", "60"});
  std::vector<RawConnection> idle;
  for (int i = 0; i < 20; ++i) {
    idle.emplace_back(s.port());
    idle.back().send(get("/api/v1/health"));
    idle.back().receive(5s, hasCompleteResponse);
    // The server marks a connection idle when its write completes, which the client cannot
    // see: a pause keeps "oldest idle" the first one even when I/O threads are busy (a loaded
    // CI machine once completed connection 1's write before connection 0's).
    std::this_thread::sleep_for(20ms);
  }
  // At the cap with idle connections: the newcomer is served, the oldest idle one closed.
  EXPECT_EQ(rawRequest(s.port(), get("/api/v1/health")).status, 200);
  std::vector<int> closed;
  for (int i = 0; i < 20; ++i)
    if (idle[i].closedByPeer(i == 0 ? 2000ms : 50ms)) closed.push_back(i);
  EXPECT_EQ(closed, std::vector<int>{0}) << "not just the oldest idle connection was closed";
  idle.clear();
  std::this_thread::sleep_for(200ms);
  // At the cap with busy (mid-request) connections: a fast 503, nothing else closed.
  std::vector<RawConnection> busy;
  for (int i = 0; i < 20; ++i) {
    busy.emplace_back(s.port());
    busy.back().send("GET /api/v1/health HTTP/1.1\r\n");
  }
  std::this_thread::sleep_for(200ms);
  const auto t = Clock::now();
  const RawResponse r = rawRequest(s.port(), get("/api/v1/health"));
  EXPECT_EQ(r.status, 503);
  EXPECT_EQ(errorBody(r)["error"]["code"], "overloaded");
  EXPECT_LT(msSince(t), 1000.0);
  busy.clear();
  std::this_thread::sleep_for(200ms);
  EXPECT_EQ(rawRequest(s.port(), get("/api/v1/health")).status, 200);
}

TEST(HostileServer, ShutdownIsBoundedWhateverClientsDo) {
  ServerProcess s({"--models", hostileModels().string(), "-q", "--grace", "2"});
  RawConnection slowClient(s.port());
  slowClient.send("GET /api/v1/health HTTP/1.1\r\nHost: x\r\n");  // never finishes its head
  RawConnection idleClient(s.port());
  idleClient.send(get("/api/v1/health"));
  idleClient.receive(5s, hasCompleteResponse);
  const auto t = Clock::now();
  EXPECT_EQ(s.terminate(10), 0) << s.log();
  EXPECT_LT(msSince(t), 4000.0) << "SIGTERM waited for a slow client past --grace 2";
}

TEST(HostileServer, ASecondSignalExitsAtOnce) {
  ServerProcess s({"--models", hostileModels().string(), "-q", "--grace", "60"});
  RawConnection slowClient(s.port());
  slowClient.send("GET /api/v1/health HTTP/1.1\r\nHost: x\r\n");
  kill(s.pid(), SIGTERM);
  std::this_thread::sleep_for(300ms);
  const auto t = Clock::now();
  const int status = s.terminate(5);  // the second SIGTERM
  EXPECT_NE(status, -1) << "still running 5 s after a second SIGTERM";
  EXPECT_LT(msSince(t), 3000.0);
}

}  // namespace
}  // namespace atelier::test
