// The HTTP API against a real `atelier serve` on an ephemeral loopback port.
#include <gtest/gtest.h>
#include <httplib.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <fstream>
#include <future>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "atelier/media/png.hpp"
#include "image_compare.hpp"
#include "run_process.hpp"
#include "server_process.hpp"
#include "test_paths.hpp"

namespace atelier::test {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string sample(const std::string& name) {
  return samplePath(name).string();
}

// A models directory with the samples, a corrupt model and a symlink pointing out of it.
fs::path modelsDir() {
  static fs::path dir = [] {
    fs::path d = processOutputDir("http-models");
    fs::remove_all(d);
    fs::create_directories(d / "sub");
    for (const char* f : {"knot.obj", "gear.obj", "crate.gltf", "crate.bin", "crate.png"})
      fs::copy_file(sample(f), d / f);
    fs::copy_file(sample("gear.obj"), d / "sub" / "gear-copy.obj");
    std::ofstream(d / "corrupt.glb") << "glTF\x02 this is not a binary glTF";
    std::ofstream(processOutputDir("http-outside") / "secret.obj")
        << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    fs::create_symlink(processOutputDir("http-outside") / "secret.obj", d / "escape.obj");
    return d;
  }();
  return dir;
}

class Http : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    server = new ServerProcess({"--models", modelsDir().string(), "-q"});
  }
  static void TearDownTestSuite() {
    delete server;
    server = nullptr;
  }
  static httplib::Client client() {
    httplib::Client c("127.0.0.1", server->port());
    c.set_read_timeout(120, 0);
    return c;
  }
  static json errorOf(const httplib::Result& r, int status, const std::string& code) {
    EXPECT_TRUE(r) << "no response";
    if (!r) return {};
    EXPECT_EQ(r->status, status) << r->body;
    EXPECT_EQ(r->get_header_value("Content-Type"), "application/json");
    const json j = json::parse(r->body, nullptr, false);
    EXPECT_TRUE(j.contains("error")) << r->body;
    EXPECT_EQ(j["error"]["code"], code) << r->body;
    EXPECT_FALSE(j["error"]["message"].get<std::string>().empty());
    return j["error"];
  }
  static void expectHealthy() {
    auto c = client();
    auto h = c.Get("/api/v1/health");
    ASSERT_TRUE(h);
    EXPECT_EQ(h->status, 200);
    auto r = c.Get("/api/v1/render?model=knot.obj&width=64&height=48&seed=" +
                   std::to_string(++healthSeed));
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 200);
  }
  static inline ServerProcess* server = nullptr;
  static inline int healthSeed = 1000;
};

TEST_F(Http, HealthStylesModelsOpenapiMetrics) {
  auto c = client();
  auto h = c.Get("/api/v1/health");
  ASSERT_TRUE(h);
  const json health = json::parse(h->body);
  EXPECT_EQ(health["status"], "ok");
  EXPECT_FALSE(health["gl"]["renderer"].get<std::string>().empty());
  EXPECT_GE(health["workers"].get<int>(), 1);
  EXPECT_TRUE(health.contains("queue_depth"));

  auto s = c.Get("/api/v1/styles");
  ASSERT_TRUE(s);
  const ProcessResult cli = runProcess({atelierBinary().string(), "styles", "--json"});
  EXPECT_EQ(json::parse(s->body), json::parse(cli.out))
      << "server and CLI publish different schemas";

  auto m = c.Get("/api/v1/models");
  ASSERT_TRUE(m);
  std::set<std::string> ids;
  const json models = json::parse(m->body);
  for (const json& e : models["models"]) ids.insert(e["id"].get<std::string>());
  for (const char* id : {"knot.obj", "gear.obj", "crate.gltf", "sub/gear-copy.obj"})
    EXPECT_TRUE(ids.count(id)) << id;
  EXPECT_FALSE(ids.count("crate.bin"));
  EXPECT_FALSE(ids.count("escape.obj")) << "a symlink out of the models directory is listed";

  auto d = c.Get("/api/v1/models/crate.gltf");
  ASSERT_TRUE(d);
  ASSERT_EQ(d->status, 200) << d->body;
  const json crate = json::parse(d->body);
  EXPECT_EQ(crate["triangles"], 12);
  EXPECT_EQ(crate["textures"]["found"], 1);
  EXPECT_EQ(crate["textures"]["missing"], 0);
  // The animation summary comes through the importer process's blob too.
  EXPECT_EQ(crate["animations"], json::array());
  EXPECT_EQ(crate["skins"]["joints"], 0);
  EXPECT_EQ(crate["morph_targets"], 0);

  auto o = c.Get("/api/v1/openapi.json");
  ASSERT_TRUE(o);
  EXPECT_EQ(json::parse(o->body)["openapi"], "3.0.3");

  c.Get("/api/v1/render?model=knot.obj&width=32&height=32&style=cel");
  auto metrics = c.Get("/metrics");
  ASSERT_TRUE(metrics);
  for (const char* name : {"atelier_http_requests_total", "atelier_render_duration_seconds_bucket",
                           "atelier_encode_duration_seconds", "atelier_queue_depth",
                           "atelier_response_cache_hits_total", "atelier_models_loaded"})
    EXPECT_NE(metrics->body.find(name), std::string::npos) << name;
  // Which build on which GL: one series, value 1, the renderer's name as the health says it.
  const std::string renderer = health["gl"]["renderer"].get<std::string>();
  EXPECT_NE(metrics->body.find("atelier_build_info{version=\""), std::string::npos);
  EXPECT_NE(metrics->body.find("gl_renderer=\"" + renderer.substr(0, 8)), std::string::npos)
      << renderer;
}

TEST_F(Http, PostRenderIsByteIdenticalToTheCli) {
  const fs::path out = processOutputDir("http") / "cli.png";
  const ProcessResult cli = runProcess(
      {atelierBinary().string(), "render", (modelsDir() / "knot.obj").string(), "-o", out.string(),
       "--style", "cel", "--size", "320x240", "--azimuth", "45", "--elevation", "10", "--param",
       "line_width=4", "--background", "transparent", "--seed", "7"});
  ASSERT_EQ(cli.exitCode, 0) << cli.err;
  std::ifstream in(out, std::ios::binary);
  const std::string expected((std::istreambuf_iterator<char>(in)), {});
  const json job = {{"model", "knot.obj"},
                    {"style", "cel"},
                    {"params", {{"line_width", 4}}},
                    {"camera", {{"azimuth", 45}, {"elevation", 10}}},
                    {"width", 320},
                    {"height", 240},
                    {"background", "transparent"},
                    {"seed", 7}};
  auto c = client();
  auto r = c.Post("/api/v1/render", job.dump(), "application/json");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  EXPECT_EQ(r->get_header_value("Content-Type"), "image/png");
  EXPECT_TRUE(r->body == expected) << "server PNG differs from atelier render";
  EXPECT_NE(r->get_header_value("Server-Timing").find("render;dur="), std::string::npos);
  // The GET form of the same job: same bytes, same ETag.
  auto g = c.Get(
      "/api/v1/"
      "render?model=knot.obj&style=cel&p.line_width=4&azimuth=45&elevation=10&width=320&height=240&"
      "background=transparent&seed=7");
  ASSERT_TRUE(g);
  EXPECT_EQ(g->status, 200) << g->body;
  EXPECT_TRUE(g->body == expected);
  EXPECT_EQ(g->get_header_value("ETag"), r->get_header_value("ETag"));
}

TEST_F(Http, EtagRevalidationAndResponseCache) {
  auto c = client();
  const std::string url = "/api/v1/render?model=gear.obj&width=120&height=90&style=gooch";
  auto first = c.Get(url);
  ASSERT_TRUE(first);
  ASSERT_EQ(first->status, 200);
  const std::string etag = first->get_header_value("ETag");
  ASSERT_FALSE(etag.empty());
  EXPECT_NE(first->get_header_value("Cache-Control").find("max-age"), std::string::npos);
  auto again = c.Get(url);
  EXPECT_EQ(again->get_header_value("X-Atelier-Cache"), "hit");
  EXPECT_EQ(again->body, first->body);
  auto revalidate = c.Get(url, {{"If-None-Match", etag}});
  ASSERT_TRUE(revalidate);
  EXPECT_EQ(revalidate->status, 304);
  EXPECT_TRUE(revalidate->body.empty());
  auto other = c.Get(url + "&seed=5&azimuth=10");
  EXPECT_NE(other->get_header_value("ETag"), etag);
}

TEST_F(Http, UpAxisTurnsTheModelAndIsPartOfTheKey) {
  auto c = client();
  const std::string url = "/api/v1/render?model=gear.obj&width=80&height=60&view=front";
  auto plain = c.Get(url);
  auto turned = c.Get(url + "&up_axis=z");
  ASSERT_TRUE(plain && turned);
  ASSERT_EQ(turned->status, 200) << turned->body;
  EXPECT_NE(turned->body, plain->body);
  EXPECT_NE(turned->get_header_value("ETag"), plain->get_header_value("ETag"));
  // The POST form of the same job: the same image.
  auto posted = c.Post("/api/v1/render",
                       json{{"model", "gear.obj"},
                            {"width", 80},
                            {"height", 60},
                            {"camera", {{"view", "front"}}},
                            {"up_axis", "z"}}
                           .dump(),
                       "application/json");
  ASSERT_TRUE(posted);
  EXPECT_EQ(posted->body, turned->body);
  const json e = errorOf(c.Get(url + "&up_axis=w"), 400, "invalid_argument");
  EXPECT_EQ(e["field"], "up_axis");
}

// pass= answers one pass instead of the beauty: a PNG (16-bit grey for depth), its own ETag;
// a format other than PNG, an unknown pass, a list, a sheet or a turntable are 400s naming it.
TEST_F(Http, PassesAreAnsweredAsPngs) {
  auto c = client();
  const std::string url = "/api/v1/render?model=knot.obj&width=64&height=48";
  auto beauty = c.Get(url, {{"Accept", "image/webp"}});
  auto depth = c.Get(url + "&pass=depth", {{"Accept", "image/webp"}});
  ASSERT_TRUE(beauty && depth);
  ASSERT_EQ(depth->status, 200) << depth->body;
  EXPECT_EQ(depth->get_header_value("Content-Type"), "image/png");
  ASSERT_GT(depth->body.size(), 26u);
  EXPECT_EQ(static_cast<unsigned char>(depth->body[24]), 16) << "16-bit";
  EXPECT_EQ(static_cast<unsigned char>(depth->body[25]), 0) << "grey";
  EXPECT_NE(depth->get_header_value("ETag"), beauty->get_header_value("ETag"));
  auto normal =
      c.Post("/api/v1/render",
             json{{"model", "knot.obj"}, {"width", 64}, {"height", 48}, {"pass", "normal"}}.dump(),
             "application/json");
  ASSERT_TRUE(normal);
  EXPECT_EQ(normal->status, 200) << normal->body;
  EXPECT_EQ(static_cast<unsigned char>(normal->body[25]), 2) << "RGB";
  EXPECT_EQ(errorOf(c.Get(url + "&pass=depth&format=webp"), 400, "invalid_argument")["field"],
            "format");
  EXPECT_EQ(errorOf(c.Get(url + "&pass=deep"), 400, "invalid_argument")["field"], "pass");
  EXPECT_EQ(errorOf(c.Get(url + "&pass=depth,normal"), 400, "invalid_argument")["field"], "pass");
  EXPECT_EQ(
      errorOf(c.Get("/api/v1/sheet?model=knot.obj&pass=depth"), 400, "invalid_argument")["field"],
      "pass");
  EXPECT_EQ(errorOf(c.Get("/api/v1/turntable?model=knot.obj&pass=depth"), 400,
                    "invalid_argument")["field"],
            "pass");
}

TEST_F(Http, SheetsInSeveralStyles) {
  auto c = client();
  const json job = {{"model", "knot.obj"},
                    {"width", 100},
                    {"height", 80},
                    {"styles", {"phong", "cel", "pencil"}},
                    {"columns", 3}};
  auto r = c.Post("/api/v1/sheet", job.dump(), "application/json");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  const Image sheet =
      decodeImage(std::span(reinterpret_cast<const std::uint8_t*>(r->body.data()), r->body.size()));
  EXPECT_GT(sheet.width, 300);
  EXPECT_LT(sheet.height, 2 * 80);
  auto g = c.Get("/api/v1/sheet?model=gear.obj&width=64&height=48&styles=cel,gooch");
  ASSERT_TRUE(g);
  EXPECT_EQ(g->status, 200) << g->body;
  errorOf(c.Get("/api/v1/sheet?model=gear.obj&styles=cel,cubism"), 404, "not_found");
}

TEST_F(Http, ErrorsAreJsonWithTheRightStatus) {
  auto c = client();
  json e = errorOf(
      c.Post("/api/v1/render", R"({"model": "knot.obj", "width": "wide"})", "application/json"),
      400, "invalid_argument");
  EXPECT_EQ(e["field"], "width");
  e = errorOf(c.Post("/api/v1/render",
                     R"({"model": "knot.obj", "style": "cel", "params": {"line_width": 99}})",
                     "application/json"),
              400, "invalid_argument");
  EXPECT_EQ(e["field"], "params.line_width");
  EXPECT_NE(e["message"].get<std::string>().find("[0, 24]"), std::string::npos);
  e = errorOf(c.Get("/api/v1/render?model=knot.obj&samples=64"), 400, "invalid_argument");
  EXPECT_EQ(e["field"], "samples");
  errorOf(c.Get("/api/v1/render?model=knot.obj&zoom=2"), 400, "invalid_argument");
  errorOf(c.Post("/api/v1/render", "{not json", "application/json"), 400, "invalid_json");
  errorOf(c.Post("/api/v1/render", R"({"style": "cel"})", "application/json"), 400,
          "invalid_argument");
  errorOf(c.Get("/api/v1/render?model=nope.obj"), 404, "not_found");
  e = errorOf(c.Get("/api/v1/render?model=knot.obj&style=cubism"), 404, "not_found");
  EXPECT_EQ(e["field"], "style");
  errorOf(c.Get("/api/v1/nothing-here"), 404, "not_found");
  e = errorOf(c.Get("/api/v1/render?model=knot.obj&width=5000&height=10"), 413, "limit_exceeded");
  EXPECT_NE(e["message"].get<std::string>().find("--max-side"), std::string::npos);
  errorOf(c.Post("/api/v1/render", std::string(std::size_t{300} * 1024, ' '), "application/json"),
          413, "too_large");
  errorOf(c.Get("/api/v1/render?model=corrupt.glb"), 422, "invalid_model");
  errorOf(c.Post("/api/v1/models?filename=x.obj", "v 0 0 0", "text/plain"), 403,
          "uploads_disabled");
  expectHealthy();
}

TEST_F(Http, PathTraversalIsRefused) {
  auto c = client();
  for (const char* id : {"../knot.obj", "..%2Fhttp-outside%2Fsecret.obj", "%2Fetc%2Fpasswd",
                         "sub/../../x.obj", "escape.obj", "sub%5C..%5Cknot.obj", "./knot.obj"})
    errorOf(c.Get(std::string("/api/v1/render?model=") + id), 404, "not_found");
  errorOf(c.Get("/api/v1/models/..%2F..%2Fetc%2Fpasswd"), 404, "not_found");
  expectHealthy();
}

// 32 concurrent mixed requests against a server without a response cache (so every answer is
// a real render), two workers: each must equal the same job rendered alone.
TEST(HttpServer, ConcurrentMixedRequestsAllGetTheirImage) {
  ServerProcess s(
      {"--models", modelsDir().string(), "--response-cache-mb", "0", "--workers", "2", "-q"});
  const auto get = [&](const std::string& url) {
    httplib::Client c("127.0.0.1", s.port());
    c.set_read_timeout(120, 0);
    auto r = c.Get(url);
    return r ? std::make_pair(r->status, r->body) : std::make_pair(-1, std::string());
  };
  std::vector<std::string> urls;
  const char* styles[] = {"phong", "cel", "pencil", "watercolor", "gooch", "cel-thesis-3"};
  const char* models[] = {"knot.obj", "gear.obj", "crate.gltf"};
  for (int i = 0; i < 32; ++i)
    urls.push_back("/api/v1/render?model=" + std::string(models[i % 3]) + "&style=" +
                   styles[i % 6] + "&width=96&height=72&azimuth=" + std::to_string(i * 11) +
                   "&seed=" + std::to_string(100 + i));
  std::vector<std::string> alone;
  for (const std::string& url : urls) {
    auto [status, body] = get(url);
    ASSERT_EQ(status, 200) << url << " " << body;
    alone.push_back(body);
  }
  std::vector<std::future<std::pair<int, std::string>>> results;
  for (const std::string& url : urls) results.push_back(std::async(std::launch::async, get, url));
  for (size_t i = 0; i < urls.size(); ++i) {
    auto [status, body] = results[i].get();
    EXPECT_EQ(status, 200) << body;
    EXPECT_TRUE(body == alone[i]) << "concurrent answer differs for " << urls[i];
  }
}

TEST(HttpServer, WarmupRendersEveryStyleFirstAndChangesNoImage) {
  ServerProcess warm({"--models", modelsDir().string(), "--warmup", "--workers", "2", "-q"});
  ServerProcess cold({"--models", modelsDir().string(), "--workers", "1", "-q"});
  const auto get = [](const ServerProcess& s, const std::string& url) {
    httplib::Client c("127.0.0.1", s.port());
    c.set_read_timeout(120, 0);
    auto r = c.Get(url);
    return r ? std::make_pair(r->status, r->body) : std::make_pair(-1, std::string());
  };
  const auto warmWorkers = [&](const ServerProcess& s) {
    auto [status, body] = get(s, "/api/v1/health");
    return status == 200 ? json::parse(body)["warm_workers"].get<int>() : -1;
  };
  EXPECT_EQ(warmWorkers(cold), 1) << "without warm-up every worker is ready at once";
  // Asked while the workers may still be warming up: queued, then answered like anywhere else.
  const std::string url = "/api/v1/render?model=knot.obj&style=cel-comic&width=120&height=90";
  const auto [status, body] = get(warm, url);
  ASSERT_EQ(status, 200) << body;
  EXPECT_TRUE(body == get(cold, url).second) << "warm-up changed a rendered image";
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(90);
  while (warmWorkers(warm) < 2 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_EQ(warmWorkers(warm), 2) << "the workers never finished warming up";
}

TEST(HttpServer, UploadsWhenAllowed) {
  ServerProcess s({"--models", modelsDir().string(), "--allow-upload", "--data-dir",
                   processOutputDir("http-data").string(), "-q"});
  httplib::Client c("127.0.0.1", s.port());
  c.set_read_timeout(60, 0);
  std::ifstream in(sample("gear.obj"));
  const std::string gear((std::istreambuf_iterator<char>(in)), {});
  httplib::MultipartFormDataItems items = {{"file", gear, "my gear.obj", "text/plain"}};
  auto up = c.Post("/api/v1/models", items);
  ASSERT_TRUE(up);
  ASSERT_EQ(up->status, 201) << up->body;
  const json model = json::parse(up->body);
  const std::string id = model["id"];
  EXPECT_EQ(id.rfind("uploads/", 0), 0u);
  EXPECT_GT(model["triangles"].get<int>(), 100);
  auto r = c.Get("/api/v1/render?width=64&height=64&model=" + id);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200) << r->body;
  // Content-addressed by its names and bytes: the same file by the raw route is the same id.
  auto again = c.Post("/api/v1/models?filename=my%20gear.obj", gear, "text/plain");
  ASSERT_TRUE(again);
  EXPECT_EQ(json::parse(again->body)["id"].get<std::string>(), id);
  auto bad = c.Post("/api/v1/models?filename=broken.glb", std::string("glTF\x02garbage", 12),
                    "application/octet-stream");
  ASSERT_TRUE(bad);
  EXPECT_EQ(bad->status, 422) << bad->body;
  auto wrongType = c.Post("/api/v1/models?filename=notes.txt", std::string("hello"), "text/plain");
  ASSERT_TRUE(wrongType);
  EXPECT_EQ(wrongType->status, 400) << wrongType->body;
  EXPECT_EQ(c.Get("/api/v1/health")->status, 200);
}

TEST(HttpServer, TokenGuardsEverything) {
  ServerProcess s({"--models", modelsDir().string(), "--token", "s3cret", "-q"});
  httplib::Client c("127.0.0.1", s.port());
  auto denied = c.Get("/api/v1/health");
  ASSERT_TRUE(denied);
  EXPECT_EQ(denied->status, 401);
  EXPECT_EQ(json::parse(denied->body)["error"]["code"], "unauthorized");
  EXPECT_EQ(c.Get("/api/v1/health", {{"Authorization", "Bearer wrong"}})->status, 401);
  EXPECT_EQ(c.Get("/api/v1/health", {{"Authorization", "Bearer s3cret"}})->status, 200);
  EXPECT_EQ(c.Get("/api/v1/render?model=knot.obj&width=32&height=32",
                  {{"Authorization", "Bearer s3cret"}})
                ->status,
            200);
  // Kubelet probes, HAProxy's check and the image's HEALTHCHECK send no token: liveness and
  // readiness answer without one (they tell nothing but up and ready), HEAD too; the detailed
  // health, renders and /metrics stay behind it (before, every probe got 401 and no pod
  // became ready).
  EXPECT_EQ(c.Get("/api/v1/health/live")->status, 200);
  EXPECT_EQ(c.Get("/api/v1/health/ready")->status, 200);
  EXPECT_EQ(c.Head("/api/v1/health/ready")->status, 200);
  EXPECT_EQ(c.Get("/metrics")->status, 401);
  EXPECT_EQ(c.Get("/api/v1/render?model=knot.obj&width=32&height=32")->status, 401);
  EXPECT_EQ(c.Post("/api/v1/health/ready", "", "text/plain")->status, 401)
      << "only the probes' own GET and HEAD are open";
}

// --cache-max-age sets how long clients and CDNs keep an image (300 s before, fixed); 0 makes
// them revalidate by ETag every time.
TEST(HttpServer, CacheMaxAgeIsConfigurable) {
  for (const auto& [age, expected] :
       {std::pair{"60", "public, max-age=60"}, std::pair{"0", "no-cache"}}) {
    ServerProcess s({"--models", modelsDir().string(), "--cache-max-age", age, "-q"});
    httplib::Client c("127.0.0.1", s.port());
    const std::string url = "/api/v1/render?model=knot.obj&width=32&height=32";
    auto first = c.Get(url);
    ASSERT_TRUE(first);
    EXPECT_EQ(first->get_header_value("Cache-Control"), expected);
    EXPECT_EQ(c.Get(url)->get_header_value("Cache-Control"), expected) << "a cache hit too";
    auto spin = c.Get("/api/v1/turntable?model=knot.obj&width=32&height=32&frames=2");
    ASSERT_TRUE(spin);
    EXPECT_EQ(spin->get_header_value("Cache-Control"), expected);
  }
}

// Every answer carries X-Request-Id: the client's when well-formed, else a new one, and the
// request's log line names it (with the W3C traceparent when sent).
TEST(HttpServer, RequestIdsAreEchoedOrMadeAndLogged) {
  ServerProcess s({"--models", modelsDir().string()});
  httplib::Client c("127.0.0.1", s.port());
  auto given = c.Get("/api/v1/health",
                     {{"X-Request-Id", "lb-7f3a.2:x_9"},
                      {"traceparent", "00-4bf92f3577b34da6a3ce929d0e0e4736-00f067aa0ba902b7-01"}});
  ASSERT_TRUE(given);
  EXPECT_EQ(given->get_header_value("X-Request-Id"), "lb-7f3a.2:x_9");
  auto made = c.Get("/api/v1/health");
  auto again = c.Get("/no/such/route");
  ASSERT_TRUE(made && again);
  const std::string id = made->get_header_value("X-Request-Id");
  EXPECT_EQ(id.size(), 32u);
  EXPECT_EQ(id.find_first_not_of("0123456789abcdef"), std::string::npos) << id;
  EXPECT_NE(again->get_header_value("X-Request-Id"), id);
  EXPECT_EQ(again->status, 404);
  // A forged one (a line break, a quote, too long) is replaced, never echoed.
  auto forged = c.Get("/api/v1/health/live", {{"X-Request-Id", "a\"b c"}});
  ASSERT_TRUE(forged);
  EXPECT_EQ(forged->get_header_value("X-Request-Id").size(), 32u);
  EXPECT_EQ(c.Get("/api/v1/health/live", {{"X-Request-Id", std::string(129, 'a')}})
                ->get_header_value("X-Request-Id")
                .size(),
            32u);
  std::string log;
  for (int i = 0; i < 50 && log.find(id) == std::string::npos; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    log = s.log();
  }
  EXPECT_NE(log.find("\"request_id\":\"lb-7f3a.2:x_9\""), std::string::npos) << log;
  EXPECT_NE(log.find("\"traceparent\":\"00-4bf92f3577b34da6"), std::string::npos) << log;
  EXPECT_NE(log.find("\"request_id\":\"" + id + "\""), std::string::npos) << log;
}

// The log an operator reads: one JSON line a request, with the time to the millisecond, the
// client (the one a trusted balancer names in X-Forwarded-For, never one an untrusted peer
// claims), the instance, a render's model, style and where its time went; probes left out
// unless --log-probes; and the lifecycle as JSON lines on the same stream.
std::vector<json> logLines(ServerProcess& s, std::size_t atLeast) {
  std::vector<json> lines;
  for (int i = 0; i < 100; ++i) {
    lines.clear();
    std::istringstream in(s.log());
    for (std::string line; std::getline(in, line);) {
      const json j = json::parse(line, nullptr, false);
      EXPECT_TRUE(j.is_object()) << "not a JSON line: " << line;
      if (j.is_object()) lines.push_back(j);
    }
    if (lines.size() >= atLeast) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return lines;
}

TEST(HttpServer, LogLinesNameTheClientTheModelAndWhereTheTimeWent) {
  for (const bool trusted : {true, false}) {
    std::vector<std::string> args = {"--models", modelsDir().string(), "--instance", "pod-7"};
    if (trusted) args.insert(args.end(), {"--trusted-proxy", "127.0.0.0/8"});
    ServerProcess s(args);
    httplib::Client c("127.0.0.1", s.port());
    const httplib::Headers via = {{"X-Forwarded-For", "6.6.6.6, 198.51.100.7"}};
    ASSERT_EQ(c.Get("/api/v1/render?model=knot.obj&width=40&height=30&style=cel", via)->status,
              200);
    ASSERT_EQ(c.Get("/api/v1/health/ready", via)->status, 200);
    ASSERT_EQ(c.Get("/api/v1/health/live", via)->status, 200);
    ASSERT_EQ(c.Get("/api/v1/styles", via)->status, 200);
    std::vector<json> lines = logLines(s, 3);
    ASSERT_EQ(s.terminate(), 0);
    lines = logLines(s, 5);
    std::vector<json> requests, events;
    for (const json& j : lines) (j.contains("event") ? events : requests).push_back(j);
    ASSERT_EQ(requests.size(), 2u) << "the render and the styles, no probes: " << s.log();
    const json& render = requests[0];
    EXPECT_EQ(render["client"], trusted ? "198.51.100.7" : "127.0.0.1") << render;
    EXPECT_EQ(render["instance"], "pod-7");
    EXPECT_EQ(render["model"], "knot.obj");
    EXPECT_EQ(render["style"], "cel");
    EXPECT_EQ(render["cache"], "miss");
    for (const char* t : {"queue_ms", "render_ms", "encode_ms"})
      EXPECT_TRUE(render.contains(t) && render[t].is_number()) << t << " in " << render;
    // 2026-12-20T05:41:07.123Z
    EXPECT_EQ(render["ts"].get<std::string>().size(), 24u) << render["ts"];
    EXPECT_FALSE(requests[1].contains("model")) << "a route without one";
    std::vector<std::string> names;
    for (const json& e : events) {
      names.push_back(e["event"]);
      EXPECT_TRUE(e.contains("ts") && e.contains("level") && e.contains("message")) << e;
    }
    EXPECT_EQ(names, (std::vector<std::string>{"serving", "closing", "stopped"}));
  }
  // --log-probes: the kubelet's polls are in the log too.
  ServerProcess s({"--models", modelsDir().string(), "--log-probes"});
  httplib::Client c("127.0.0.1", s.port());
  ASSERT_EQ(c.Get("/api/v1/health/live")->status, 200);
  const std::vector<json> lines = logLines(s, 2);
  ASSERT_EQ(lines.size(), 2u) << s.log();
  EXPECT_EQ(lines[1]["route"], "/api/v1/health/live");
}

// --metrics-without-token: a Prometheus that sends no token can scrape; nothing else opens.
TEST(HttpServer, MetricsCanBeScrapedWithoutTheToken) {
  ServerProcess s(
      {"--models", modelsDir().string(), "--token", "s3cret", "--metrics-without-token", "-q"});
  httplib::Client c("127.0.0.1", s.port());
  auto metrics = c.Get("/metrics");
  ASSERT_TRUE(metrics);
  EXPECT_EQ(metrics->status, 200);
  EXPECT_NE(metrics->body.find("atelier_http_requests_total"), std::string::npos);
  EXPECT_EQ(c.Get("/api/v1/health")->status, 401);
  EXPECT_EQ(c.Get("/api/v1/models")->status, 401);
}

TEST(HttpServer, QueueFullGives429AndTimeoutsGive504) {
  ServerProcess s({"--models", modelsDir().string(), "--queue", "1", "--workers", "1", "-q"});
  std::vector<std::future<int>> statuses;
  for (int i = 0; i < 8; ++i)
    statuses.push_back(std::async(std::launch::async, [&, i] {
      httplib::Client c("127.0.0.1", s.port());
      c.set_read_timeout(120, 0);
      auto r = c.Get("/api/v1/render?model=knot.obj&style=watercolor&width=1024&height=1024&seed=" +
                     std::to_string(i));
      if (r && r->status == 429) {
        EXPECT_EQ(r->get_header_value("Retry-After"), "1");
      }
      return r ? r->status : -1;
    }));
  int ok = 0, full = 0;
  for (auto& f : statuses) {
    const int st = f.get();
    ok += st == 200;
    full += st == 429;
    EXPECT_TRUE(st == 200 || st == 429) << st;
  }
  EXPECT_GE(ok, 1);
  EXPECT_GE(full, 1) << "a queue of 1 never filled with 8 concurrent slow renders";
  httplib::Client c("127.0.0.1", s.port());
  EXPECT_EQ(c.Get("/api/v1/health")->status, 200);

  ServerProcess slow({"--models", modelsDir().string(), "--timeout-ms", "5", "-q"});
  httplib::Client d("127.0.0.1", slow.port());
  d.set_read_timeout(60, 0);
  auto r = d.Get("/api/v1/render?model=gear.obj&style=pencil&width=1024&height=1024");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 504) << r->body;
  EXPECT_EQ(json::parse(r->body)["error"]["code"], "timeout");
}

// Idle connections (opened, never sending a request) hold HTTP threads only until the read
// timeout: with more of them than threads, a real client is still served.
TEST(HttpServer, IdleConnectionsDoNotStarveTheServer) {
  ServerProcess s({"--models", modelsDir().string(), "--threads", "4", "--keep-alive", "2", "-q"});
  std::vector<int> idle;
  for (int i = 0; i < 12; ++i) {
    const int fd = socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(static_cast<uint16_t>(s.port()));
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ASSERT_EQ(connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
    idle.push_back(fd);
  }
  const auto start = std::chrono::steady_clock::now();
  httplib::Client c("127.0.0.1", s.port());
  c.set_connection_timeout(30, 0);
  c.set_read_timeout(30, 0);
  auto r = c.Get("/api/v1/health");
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_TRUE(r) << "no answer while 12 idle connections hold 4 threads";
  EXPECT_EQ(r->status, 200);
  // Three rounds of 4 idle connections, each cut after the 5 s read timeout, at most.
  EXPECT_LT(seconds, 20.0);
  for (int fd : idle) close(fd);
}

TEST(HttpServer, SigtermDuringLoadDrainsAndExitsZero) {
  ServerProcess s({"--models", modelsDir().string(), "-q"});
  std::atomic<int> started{0};
  std::vector<std::future<int>> statuses;
  for (int i = 0; i < 6; ++i)
    statuses.push_back(std::async(std::launch::async, [&, i] {
      httplib::Client c("127.0.0.1", s.port());
      c.set_read_timeout(120, 0);
      ++started;
      auto r = c.Get("/api/v1/render?model=gear.obj&style=cel&width=768&height=768&seed=" +
                     std::to_string(i));
      return r ? r->status : -1;
    }));
  while (started < 6) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  std::this_thread::sleep_for(std::chrono::milliseconds(150));  // requests are in flight
  const int exitCode = s.terminate(60);
  EXPECT_EQ(exitCode, 0) << s.log();
  int completed = 0;
  for (auto& f : statuses) {
    const int st = f.get();
    EXPECT_TRUE(st == 200 || st == 503 || st == -1) << st;  // in flight: 200; too late: refused
    completed += st == 200;
  }
  EXPECT_GE(completed, 1) << "no in-flight request finished";
}

}  // namespace
}  // namespace atelier::test
