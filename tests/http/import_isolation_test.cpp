// Imports in sandboxed worker processes: a file that makes the importer crash, be killed or
// run past --import-timeout is a 422 with a plain message, and the server stays healthy.
#include <gtest/gtest.h>
#include <signal.h>

#include <filesystem>
#include <fstream>
#include <future>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "raw_http.hpp"
#include "server_process.hpp"
#include "slow_import.hpp"
#include "test_paths.hpp"

namespace atelier::test {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using nlohmann::json;

std::string get(const std::string& target) {
  return "GET " + target + " HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n";
}

// knot.obj, and slow.obj, which takes seconds to import (writeSlowImportObj): long enough to
// time out or to be killed mid-import.
fs::path isolationModels() {
  static fs::path dir = [] {
    fs::path d = processOutputDir("isolation-models");
    fs::remove_all(d);
    fs::create_directories(d);
    fs::copy_file(samplePath("knot.obj"), d / "knot.obj");
    writeSlowImportObj(d / "slow.obj");
    return d;
  }();
  return dir;
}

std::string messageOf(const RawResponse& r) {
  const json j = json::parse(r.body, nullptr, false);
  return j.is_object() && j.contains("error") ? j["error"]["message"].get<std::string>() : r.body;
}

void expectHealthy(int port) {
  EXPECT_EQ(rawRequest(port, get("/api/v1/health")).status, 200);
  EXPECT_EQ(rawRequest(port, get("/api/v1/render?model=knot.obj&width=48&height=32")).status, 200);
}

// The children of `pid` (the import worker's forked importer), from /proc.
std::vector<pid_t> childrenOf(pid_t pid) {
  std::vector<pid_t> out;
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream stat(e.path() / "stat");
    std::string line;
    std::getline(stat, line);
    const auto close = line.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream rest(line.substr(close + 2));
    char state;
    pid_t ppid = 0;
    rest >> state >> ppid;
    if (ppid == pid) out.push_back(std::stoi(name));
  }
  return out;
}

// The importer process working for `server`: a grandchild (server -> worker -> importer).
pid_t importerOf(pid_t server) {
  for (int i = 0; i < 100; ++i) {
    for (pid_t worker : childrenOf(server))
      for (pid_t importer : childrenOf(worker)) return importer;
    std::this_thread::sleep_for(20ms);
  }
  return -1;
}

TEST(ImportIsolation, AnImportPastTheTimeoutIsKilled) {
  ServerProcess s({"--models", isolationModels().string(), "-q", "--import-timeout", "1000"});
  const auto start = std::chrono::steady_clock::now();
  const RawResponse r = rawRequest(s.port(), get("/api/v1/render?model=slow.obj"), 30s);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(r.status, 422);
  EXPECT_EQ(messageOf(r), "slow.obj: import took longer than 1 s (--import-timeout)");
  EXPECT_LT(seconds, 4.0) << "the import was not stopped at its timeout";
  expectHealthy(s.port());
}

TEST(ImportIsolation, TheRequestDeadlineCoversTheImport) {
  // The import may run for 20 s, the request only 1.5: the 504 comes on time, not after it.
  ServerProcess s({"--models", isolationModels().string(), "-q", "--import-timeout", "20000",
                   "--timeout-ms", "1500"});
  const auto start = std::chrono::steady_clock::now();
  const auto ask = [&] {
    return std::async(std::launch::async, [&] {
      return rawRequest(s.port(), get("/api/v1/render?model=slow.obj"), 30s);
    });
  };
  auto first = ask();  // starts the import
  std::this_thread::sleep_for(300ms);
  auto second = ask();  // waits for the same import
  for (auto* f : {&first, &second}) {
    const RawResponse r = f->get();
    EXPECT_EQ(r.status, 504) << r.body;
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_LT(seconds, 4.0) << "a 504 waited for the import";
  expectHealthy(s.port());
  // The import went on, and its scene is kept: once it is done, renders are quick.
  int status = 0;
  for (int i = 0; i < 40 && status != 200; ++i) {
    std::this_thread::sleep_for(500ms);
    status =
        rawRequest(s.port(), get("/api/v1/render?model=slow.obj&width=64&height=48"), 30s).status;
  }
  EXPECT_EQ(status, 200);
}

TEST(ImportIsolation, AnImporterThatCrashesOrIsKilledIsA422) {
  ServerProcess s({"--models", isolationModels().string(), "-q"});
  for (const int signal : {SIGSEGV, SIGKILL}) {
    auto answer = std::async(std::launch::async, [&] {
      return rawRequest(s.port(), get("/api/v1/models/slow.obj"), 30s);
    });
    const pid_t importer = importerOf(s.pid());
    ASSERT_GT(importer, 0) << "no importer process under the server";
    kill(importer, signal);
    const RawResponse r = answer.get();
    EXPECT_EQ(r.status, 422) << r.body;
    EXPECT_NE(messageOf(r).find("slow.obj: the importer crashed on this file ("), std::string::npos)
        << messageOf(r);
    expectHealthy(s.port());
  }
  const json health = json::parse(rawRequest(s.port(), get("/api/v1/health")).body);
  EXPECT_EQ(health["imports"]["isolated"], true);
  EXPECT_EQ(health["imports"]["crashes"], 2);
}

TEST(ImportIsolation, ShutdownDuringAStuckImportKeepsToTheGrace) {
  ServerProcess s({"--models", isolationModels().string(), "-q", "--grace", "1"});
  auto answer = std::async(std::launch::async, [&] {
    return rawRequest(s.port(), get("/api/v1/models/slow.obj"), 30s);
  });
  ASSERT_GT(importerOf(s.pid()), 0);
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(s.terminate(15), 0) << s.log();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_LT(seconds, 3.5) << "the stuck import held the shutdown past --grace 1";
  answer.get();  // answered or closed, but over
}

TEST(ImportIsolation, InProcessImportsStayAvailable) {
  ServerProcess s({"--models", isolationModels().string(), "-q", "--in-process-imports"});
  const json health = json::parse(rawRequest(s.port(), get("/api/v1/health")).body);
  EXPECT_EQ(health["imports"]["isolated"], false);
  expectHealthy(s.port());
}

// The importer runs a client's file: it gets an environment of its own, not the server's
// (where the token and other secrets live), so code smuggled into an import has none to leak.
TEST(ImportIsolation, TheImportWorkerInheritsNoneOfTheServersEnvironment) {
  setenv("ATELIER_TOKEN", "token-that-must-stay-home", 1);
  setenv("ATELIER_TEST_SECRET", "secret-that-must-stay-home", 1);
  ServerProcess s({"--models", isolationModels().string(), "-q"});
  unsetenv("ATELIER_TOKEN");
  unsetenv("ATELIER_TEST_SECRET");
  const std::vector<pid_t> workers = childrenOf(s.pid());
  ASSERT_FALSE(workers.empty()) << "no import worker under the server";
  for (pid_t worker : workers) {
    std::ifstream in("/proc/" + std::to_string(worker) + "/environ", std::ios::binary);
    const std::string env{std::istreambuf_iterator<char>(in), {}};
    EXPECT_FALSE(env.empty()) << "cannot read the worker's environment";
    EXPECT_EQ(env.find("must-stay-home"), std::string::npos) << env;
    EXPECT_EQ(env.find("ATELIER_TOKEN"), std::string::npos) << env;
  }
}

// A worker killed while its importer works is reported at once, not when the import timeout
// ends (the importer used to hold the worker's pipe open), and the importer goes with it.
TEST(ImportIsolation, AKilledWorkerIsReportedWhenItDies) {
  ServerProcess s({"--models", isolationModels().string(), "-q", "--import-timeout", "20000"});
  auto answer = std::async(std::launch::async, [&] {
    return rawRequest(s.port(), get("/api/v1/models/slow.obj"), 30s);
  });
  const pid_t importer = importerOf(s.pid());
  ASSERT_GT(importer, 0) << "no importer process under the server";
  pid_t worker = -1;
  for (pid_t w : childrenOf(s.pid()))
    for (pid_t i : childrenOf(w))
      if (i == importer) worker = w;
  ASSERT_GT(worker, 0);
  const auto start = std::chrono::steady_clock::now();
  kill(worker, SIGKILL);
  const RawResponse r = answer.get();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(r.status, 422) << r.body;
  EXPECT_NE(messageOf(r).find("the importer crashed"), std::string::npos) << messageOf(r);
  EXPECT_LT(seconds, 2.0) << "the crash was reported late";
  bool importerGone = false;
  for (int i = 0; i < 100 && !importerGone; ++i) {
    importerGone = kill(importer, 0) != 0;
    std::this_thread::sleep_for(20ms);
  }
  EXPECT_TRUE(importerGone) << "the importer outlived its worker";
  expectHealthy(s.port());
}

// Imports that hang (an .smd that never ends, from the fuzzer's findings) hold importers and
// handler threads, not the server: a cached image is answered at once, every upload gets its
// answer by its deadline (counted from its arrival) instead of waiting for a worker forever.
TEST(ImportIsolation, HangingImportsDelayNeitherCachedRendersNorOtherAnswers) {
  const fs::path data = processOutputDir("hanging-imports");
  ServerProcess s({"--models", isolationModels().string(), "-q", "--allow-upload", "--data-dir",
                   data.string(), "--threads", "4", "--import-timeout", "2000", "--timeout-ms",
                   "3000"});
  const std::string cached = get("/api/v1/render?model=knot.obj&width=64&height=48");
  ASSERT_EQ(rawRequest(s.port(), cached).status, 200);
  const std::string turntable = get("/api/v1/turntable?model=knot.obj&width=32&height=32&frames=4");
  ASSERT_EQ(rawRequest(s.port(), turntable).status, 200);
  std::ifstream in(
      sourceDir() /
          "tests/fuzz/crashes/scene_import/timeout-77c8d8d5cfb47a34ddaa426206c00e8f1202878f",
      std::ios::binary);
  const std::string hang{std::istreambuf_iterator<char>(in), {}};
  ASSERT_FALSE(hang.empty());
  const auto start = std::chrono::steady_clock::now();
  std::vector<std::future<std::pair<int, double>>> uploads;
  for (int i = 0; i < 20; ++i)
    uploads.push_back(std::async(std::launch::async, [&, i] {
      const RawResponse r = rawRequest(s.port(),
                                       "POST /api/v1/models?filename=hang" + std::to_string(i) +
                                           ".smd HTTP/1.1\r\nHost: x\r\nContent-Length: " +
                                           std::to_string(hang.size()) + "\r\n\r\n" + hang,
                                       60s);
      return std::make_pair(
          r.status,
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    }));
  std::this_thread::sleep_for(500ms);
  for (int i = 0; i < 3; ++i) {
    const auto asked = std::chrono::steady_clock::now();
    EXPECT_EQ(rawRequest(s.port(), cached, 30s).status, 200);
    EXPECT_EQ(rawRequest(s.port(), turntable, 30s).status, 200);
    EXPECT_EQ(rawRequest(s.port(), get("/api/v1/health/live"), 30s).status, 200);
    EXPECT_LT(std::chrono::steady_clock::now() - asked, 1s) << "a cached image waited";
    std::this_thread::sleep_for(300ms);
  }
  for (auto& u : uploads) {
    const auto [status, seconds] = u.get();
    EXPECT_TRUE(status == 422 || status == 504) << status;
    // The deadline (3 s) plus the import timeout (2 s) of an import that started just before it.
    EXPECT_LT(seconds, 7.0) << "an upload was answered late";
  }
  expectHealthy(s.port());
}

// A turntable of a model that cannot be imported is a 422 that gives its place back: the
// next turntables are served, not refused as "too many turntables" until a deadline passes.
TEST(ImportIsolation, ATurntableOfABrokenModelGivesItsPlaceBack) {
  const fs::path dir = processOutputDir("turntable-broken");
  fs::create_directories(dir);
  fs::copy_file(samplePath("knot.obj"), dir / "knot.obj", fs::copy_options::overwrite_existing);
  std::ofstream(dir / "broken.glb") << "glTF\x02garbage";
  ServerProcess s({"--models", dir.string(), "-q"});
  for (int i = 0; i < 3; ++i)
    EXPECT_EQ(rawRequest(s.port(), get("/api/v1/turntable?model=broken.glb&width=32&height=32"
                                       "&frames=4&seed=" +
                                       std::to_string(i + 1)))
                  .status,
              422);
  EXPECT_EQ(
      rawRequest(s.port(), get("/api/v1/turntable?model=knot.obj&width=32&height=32&frames=4"))
          .status,
      200);
}

}  // namespace
}  // namespace atelier::test
