// The HTTP side without sockets or GL: UTF-8, targets, multipart, routes, query parsing, the
// OpenAPI document against the real routes, and whole requests through http::exchange.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>
#include <webp/demux.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "atelier/api/api_server.hpp"
#include "atelier/api/metrics.hpp"
#include "atelier/http/client_address.hpp"
#include "atelier/http/http_error.hpp"
#include "atelier/http/multipart.hpp"
#include "atelier/http/router.hpp"
#include "atelier/http/utf8.hpp"
#include "atelier/importers/sandbox.hpp"
#include "atelier/service/render_costs.hpp"
#include "exchange.hpp"
#include "instant_renders.hpp"
#include "job_request.hpp"
#include "render_streams.hpp"
#include "target.hpp"
#include "test_paths.hpp"

namespace atelier::test {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;
namespace http = atelier::http;

TEST(Utf8, AcceptsWellFormedAndRefusesTheRest) {
  EXPECT_TRUE(http::isValidUtf8(""));
  EXPECT_TRUE(http::isValidUtf8("caf\xC3\xA9 \xE2\x82\xAC \xF0\x9F\x8E\xA8"));
  for (const char* bad : {"\xFF", "\xC0\xAF", "\xE0\x80\xAF", "\xED\xA0\x80", "\xF4\x90\x80\x80",
                          "\xC3", "\xE2\x82", "a\x80"})
    EXPECT_FALSE(http::isValidUtf8(bad)) << bad;
  EXPECT_EQ(http::printable("a\xFF\nb"), "a\xEF\xBF\xBD?b");
}

std::string fieldOf(const std::string& target) {
  try {
    http::parseTarget(target);
  } catch (const http::HttpError& e) {
    EXPECT_EQ(e.status(), 400);
    return e.field();
  }
  return "(accepted)";
}

TEST(Target, DecodesAndNamesWhatIsWrong) {
  const http::Target t = http::parseTarget("/api/v1/models/a%20b?model=x+y&p.bands=0.3%2C0.7&flag");
  EXPECT_EQ(t.path, "/api/v1/models/a b");
  ASSERT_EQ(t.query.size(), 3u);
  EXPECT_EQ(t.query[0], (std::pair<std::string, std::string>{"model", "x y"}));
  EXPECT_EQ(t.query[1].second, "0.3,0.7");
  EXPECT_EQ(t.query[2], (std::pair<std::string, std::string>{"flag", ""}));
  EXPECT_EQ(fieldOf("/%FF"), "path");
  EXPECT_EQ(fieldOf("/a%2"), "path");
  EXPECT_EQ(fieldOf("/a%00b"), "path");
  EXPECT_EQ(fieldOf("/x?model=%FF"), "query.model");
  EXPECT_EQ(fieldOf("/x?%FF=1"), "query");
  EXPECT_EQ(fieldOf("http://host/x"), "path");
  EXPECT_EQ(fieldOf("/ok?a=1"), "(accepted)");
}

TEST(Multipart, SplitsPartsAndRefusesMalformedBodies) {
  const std::string body =
      "--XyZ\r\nContent-Disposition: form-data; name=\"note\"\r\n\r\nhello\r\n"
      "--XyZ\r\nContent-Disposition: form-data; name=\"file\"; filename=\"my \\\"gear\\\".obj\"\r\n"
      "Content-Type: text/plain\r\n\r\nv 0 0 0\r\n--XyZ\r\n\r\n--XyZ--\r\n";
  const auto boundary = http::multipartBoundary("multipart/form-data; boundary=XyZ");
  ASSERT_EQ(boundary, "XyZ");
  std::vector<http::FormPart> parts;
  EXPECT_THROW(http::parseMultipart(body, *boundary), http::HttpError)
      << "a part without Content-Disposition is refused";
  const std::string good = body.substr(0, body.find("--XyZ\r\n\r\n")) + "--XyZ--\r\n";
  parts = http::parseMultipart(good, *boundary);
  ASSERT_EQ(parts.size(), 2u);
  EXPECT_EQ(parts[0].name, "note");
  EXPECT_EQ(parts[0].content, "hello");
  EXPECT_EQ(parts[1].filename, "my \"gear\".obj");
  EXPECT_EQ(parts[1].content, "v 0 0 0");
  EXPECT_EQ(http::multipartBoundary("application/json"), std::nullopt);
  EXPECT_THROW(http::multipartBoundary("multipart/form-data"), http::HttpError);
  EXPECT_THROW(http::parseMultipart(
                   "--XyZ\r\nContent-Disposition: form-data; name=\"a\"\r\n\r\nno end", "XyZ"),
               http::HttpError);
}

TEST(Router, MatchesTemplatesAndListsAllowedMethods) {
  http::Router r;
  const auto none = [](http::Request&, const http::Responder&) {};
  r.add("GET", "/api/v1/models", none, {});
  r.add("GET", "/api/v1/models/{id...}", none, {});
  r.add("POST", "/api/v1/models", none, {});
  r.add("GET", "/{file}", none, {});
  auto m = r.match("GET", "/api/v1/models/uploads/ab/x.obj");
  ASSERT_TRUE(m.route);
  EXPECT_EQ(m.route->pattern, "/api/v1/models/{id...}");
  EXPECT_EQ(m.params, std::vector<std::string>{"uploads/ab/x.obj"});
  EXPECT_FALSE(r.match("GET", "/api/v1/models/").route) << "a placeholder matches nothing";
  m = r.match("DELETE", "/api/v1/models");
  EXPECT_FALSE(m.route);
  EXPECT_EQ(m.allowed, (std::vector<std::string>{"GET", "POST"}));
  EXPECT_TRUE(r.match("GET", "/app.js").route);
  EXPECT_FALSE(r.match("GET", "/a/b").route) << "{file} is one segment";
}

Error jobError(const std::string& query, bool sheet = false) {
  http::Request req;
  req.method = "GET";
  req.query = http::parseTarget("/x?" + query).query;
  try {
    server::checkServerLimits(server::parseRenderRequest(req, sheet), server::ServerOptions{});
  } catch (const Error& e) {
    return e;
  }
  return Error(ErrorCode::kInternal, "accepted");
}

TEST(JobRequest, ErrorsNameTheirFieldWhereTheyAreRaised) {
  EXPECT_EQ(jobError("model=k.obj&light_intensity=99").field(), "light.intensity");
  EXPECT_EQ(jobError("model=k.obj&fov=500").field(), "camera.fov");
  EXPECT_EQ(jobError("model=k.obj&width=0").field(), "width");
  EXPECT_EQ(jobError("model=k.obj&style=cel&p.line_width=99").field(), "params.line_width");
  EXPECT_EQ(jobError("model=k.obj&style=cel&p.nope=1").field(), "params.nope");
  EXPECT_EQ(jobError("model=k.obj&style=cubism").code(), ErrorCode::kNotFound);
  EXPECT_EQ(jobError("model=k.obj&zoom=2").field(), "zoom");
  EXPECT_EQ(jobError("model=k.obj&columns=2").field(), "columns") << "columns outside a sheet";
  EXPECT_EQ(jobError("model=k.obj&styles=cel&columns=abc", true).field(), "columns");
  EXPECT_EQ(jobError("model=k.obj&styles=cel&columns=99", true).field(), "columns");
  EXPECT_EQ(jobError("model=k.obj&ortho=maybe").field(), "ortho");
  EXPECT_EQ(jobError("model=k.obj&ortho=yes").what(), std::string("accepted"));
  EXPECT_EQ(jobError("model=k.obj&width=1e3").field(), "width");
}

TEST(JobRequest, SheetCellsCountTowardMaxPixels) {
  // 4096 x 4096 = --max-pixels exactly: one cell passes, two cells do not.
  EXPECT_EQ(std::string(jobError("model=k.obj&width=4096&height=4096").what()), "accepted");
  const Error e = jobError("model=k.obj&width=4096&height=4096&styles=cel,phong", true);
  EXPECT_EQ(e.code(), ErrorCode::kLimitExceeded);
  EXPECT_EQ(e.field(), "styles");
}

// A sheet too large to compose is refused before any cell is drawn (it was a 413 after all
// 24 cells of a column had been rendered).
TEST(JobRequest, ASheetTooLargeToComposeIsRefusedBeforeRendering) {
  std::string styles;
  for (int i = 0; i < 24; ++i) styles += std::string(i ? "," : "") + (i % 2 ? "cel" : "phong");
  const Error e = jobError("model=k.obj&width=700&height=700&columns=1&styles=" + styles, true);
  EXPECT_EQ(e.code(), ErrorCode::kLimitExceeded) << e.what();
  EXPECT_NE(std::string(e.what()).find("larger than 16384"), std::string::npos) << e.what();
  EXPECT_EQ(
      std::string(
          jobError("model=k.obj&width=700&height=700&columns=6&styles=" + styles, true).what()),
      "accepted");
}

// A POST may name its model in the query as well (HAProxy hashes POSTs by ?model= like GETs):
// the body may leave it out, must agree when it has one, and nothing else may be in the query.
TEST(JobRequest, APostNamesItsModelInTheQueryForTheBalancer) {
  const auto post = [](const std::string& query, const std::string& body) {
    http::Request req;
    req.method = "POST";
    req.query = http::parseTarget("/x?" + query).query;
    req.body = body;
    return req;
  };
  EXPECT_EQ(server::parseRenderRequest(post("model=k.obj", R"({"style":"cel"})"), false).job.model,
            "k.obj");
  EXPECT_EQ(
      server::parseRenderRequest(post("model=k.obj", R"({"model":"k.obj"})"), false).job.model,
      "k.obj");
  const auto refused = [&](const std::string& query, const std::string& body) {
    try {
      server::parseRenderRequest(post(query, body), false);
    } catch (const Error& e) {
      return std::string(e.field()) + ": " + e.what();
    }
    return std::string("accepted");
  };
  EXPECT_EQ(refused("model=k.obj", R"({"model":"other.obj"})"),
            "model: model in the query differs from the body's");
  EXPECT_EQ(refused("model=k.obj&model=k.obj", R"({})"),
            "model: model is named more than once in the query");
  EXPECT_EQ(refused("model=k.obj&width=64", R"({})")
                .rfind("width: width is not taken from a POST's query", 0),
            0u);
  // A turntable's POST takes the same query.
  http::Request t = post("model=k.obj", R"({"frames":4})");
  EXPECT_EQ(server::parseTurntableRequest(t).still.job.model, "k.obj");
}

// Behind a balancer the client is the one the balancer names, and only a trusted balancer:
// from any other peer X-Forwarded-For is the client's own claim and ignored.
TEST(ClientAddress, OnlyTrustedProxiesNameTheClient) {
  const http::TrustedProxies trusted({"10.0.0.0/8", "fd00::/8", "127.0.0.1"});
  const auto from = [&](const std::string& peer, const http::Fields& headers) {
    return http::clientAddress(peer, headers, trusted);
  };
  EXPECT_EQ(from("203.0.113.9", {{"x-forwarded-for", "198.51.100.1"}}), "203.0.113.9");
  EXPECT_EQ(from("10.1.2.3", {{"x-forwarded-for", "198.51.100.1"}}), "198.51.100.1");
  EXPECT_EQ(from("10.1.2.3", {}), "10.1.2.3") << "a trusted peer that names nobody";
  // Walked from the nearest hop: trusted hops are skipped, a forged leftmost entry is not
  // reached, several headers are one list in order.
  EXPECT_EQ(from("10.1.2.3", {{"x-forwarded-for", "6.6.6.6, 198.51.100.1, 10.9.9.9"}}),
            "198.51.100.1");
  EXPECT_EQ(from("10.1.2.3", {{"x-forwarded-for", "6.6.6.6"}, {"x-forwarded-for", "10.0.0.7"}}),
            "6.6.6.6");
  // A hop that is no address ends the walk at the hop before it.
  EXPECT_EQ(from("10.1.2.3", {{"x-forwarded-for", "198.51.100.1, evil\"name"}}), "10.1.2.3");
  EXPECT_EQ(from("10.1.2.3", {{"x-forwarded-for", "198.51.100.1, unknown, 10.0.0.1"}}), "10.0.0.1");
  // IPv6, mapped IPv4, hops with ports, and RFC 7239's Forwarded (quoted, bracketed, with
  // ports) where the proxies are said to write it.
  EXPECT_EQ(from("::ffff:127.0.0.1", {{"x-forwarded-for", "2001:DB8::0:1"}}), "2001:db8::1");
  EXPECT_EQ(from("10.1.2.3", {{"x-forwarded-for", "198.51.100.1:4711"}}), "198.51.100.1");
  const auto rfc = [&](const std::string& peer, const http::Fields& headers) {
    return http::clientAddress(peer, headers, trusted, http::ForwardedHeader::kForwarded);
  };
  EXPECT_EQ(rfc("fd00::5",
                {{"forwarded", "for=192.0.2.60;proto=http, For=\"[2001:db8:cafe::17]:4711\""}}),
            "2001:db8:cafe::17");
  EXPECT_EQ(rfc("127.0.0.1", {{"forwarded", "for=192.0.2.60:8080;by=10.0.0.1"}}), "192.0.2.60");
  EXPECT_EQ(rfc("127.0.0.1", {{"forwarded", "for=_hidden"}}), "127.0.0.1");
  // Only the header the proxies write is read: behind one that writes Forwarded, a client's
  // own X-Forwarded-For names nobody (and the other way round).
  EXPECT_EQ(rfc("127.0.0.1", {{"forwarded", "for=192.0.2.1"}, {"x-forwarded-for", "6.6.6.6"}}),
            "192.0.2.1");
  EXPECT_EQ(rfc("127.0.0.1", {{"x-forwarded-for", "6.6.6.6"}}), "127.0.0.1");
  EXPECT_EQ(from("127.0.0.1", {{"forwarded", "for=6.6.6.6"}, {"x-forwarded-for", "192.0.2.2"}}),
            "192.0.2.2");
  EXPECT_EQ(from("127.0.0.1", {{"forwarded", "for=6.6.6.6"}}), "127.0.0.1");
  // Nothing trusted: the peer, whatever the headers say.
  EXPECT_EQ(http::clientAddress("127.0.0.1", {{"x-forwarded-for", "1.2.3.4"}}, {}), "127.0.0.1");
  for (const char* bad : {"10.0.0.0/33", "fd00::/129", "example.com", "10.0.0.0/", "1.2.3.4/8x", "",
                          "::ffff:10.0.0.0/8"}) {
    try {
      http::TrustedProxies t({bad});
      ADD_FAILURE() << bad << " accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.field(), "trusted-proxy");
    }
  }
  EXPECT_TRUE(http::TrustedProxies({"10.0.0.0/8"}).contains("::ffff:10.255.0.1"));
  EXPECT_FALSE(http::TrustedProxies({"10.0.0.0/8"}).contains("11.0.0.1"));
  EXPECT_TRUE(http::TrustedProxies({" 10.0.0.0/8", "fd00::/8 "}).contains("fd00::1"))
      << "entries from ATELIER_TRUSTED_PROXIES=\"a, b\" are trimmed";
  EXPECT_TRUE(http::TrustedProxies({"::ffff:10.0.0.0/104"}).contains("10.9.9.9"));
  EXPECT_TRUE(http::TrustedProxies({"0.0.0.0/0"}).contains("8.8.8.8"));
  EXPECT_FALSE(http::TrustedProxies({"0.0.0.0/0"}).contains("2001:db8::1")) << "IPv4's /0 only";
}

// X-Atelier-Stream's bookkeeping: a request supersedes only the previous one of its own key,
// an answered request's stream is forgotten unless a newer one took it, and the number of
// streams remembered is bounded.
TEST(RenderStreams, EachRequestSupersedesThePreviousOfItsStreamOnly) {
  server::RenderStreams streams;
  const auto a1 = streams.next("1.2.3.4|drag");
  const auto b1 = streams.next("5.6.7.8|drag");
  const auto a2 = streams.next("1.2.3.4|drag");
  EXPECT_TRUE(a1->load());
  EXPECT_FALSE(a2->load());
  EXPECT_FALSE(b1->load());
  streams.done("1.2.3.4|drag", a1);  // superseded: a2 is still the latest
  EXPECT_EQ(streams.size(), 2u);
  streams.done("1.2.3.4|drag", a2);
  EXPECT_EQ(streams.size(), 1u);
  for (std::size_t i = 0; i < server::RenderStreams::kMaxStreams + 10; ++i)
    streams.next("client|" + std::to_string(i));
  EXPECT_EQ(streams.size(), server::RenderStreams::kMaxStreams);
}

TEST(Metrics, LabelValuesAreEscaped) {
  EXPECT_EQ(server::Metrics::escapeLabel("a\"b\\c\nd"), "a\\\"b\\\\c\\nd");
}

json openapi() {
  std::ifstream in(sourceDir() / "docs/openapi.json");
  return json::parse(in);
}

server::ApiServer& api() {
  static server::ApiServer* s = [] {
    server::ServerOptions o;
    o.models = sourceDir() / "samples";
    o.quiet = true;
    o.isolateImports = false;  // /proc/self/exe is this test, not atelier-bin
    return new server::ApiServer(o, std::make_unique<InstantRenders>());
  }();
  return *s;
}

// The document and the code describe the same API: every route of /api/ and /metrics is
// documented with its method, every documented operation is a route, and the render and
// sheet queries list exactly the parameters the parser accepts.
TEST(OpenApi, MatchesTheRealRoutesAndParameters) {
  const json doc = openapi();
  std::set<std::string> routes, documented;
  for (const http::Route& r : api().router().routes()) {
    if (r.pattern.rfind("/api/", 0) != 0 && r.pattern != "/metrics") continue;  // web client
    std::string path = r.pattern;
    const auto rest = path.find("...}");
    if (rest != std::string::npos) path.erase(rest, 3);
    std::string method = r.method;
    for (char& c : method) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    routes.insert(method + " " + path);
  }
  for (const auto& [path, item] : doc["paths"].items())
    for (const auto& [method, op] : item.items()) documented.insert(method + " " + path);
  EXPECT_EQ(routes, documented);
  for (const bool sheet : {false, true}) {
    const std::string path = sheet ? "/api/v1/sheet" : "/api/v1/render";
    std::vector<std::string> names;
    for (const json& p : doc["paths"][path]["get"]["parameters"]) names.push_back(p["name"]);
    EXPECT_EQ(names, server::renderQueryParameters(sheet)) << path;
  }
}

std::vector<int> statusesOf(const std::string& responses) {
  std::vector<int> out;
  for (std::size_t at = 0; (at = responses.find("HTTP/1.1 ", at)) != std::string::npos; at += 9)
    out.push_back(std::atoi(responses.c_str() + at + 9));
  return out;
}

// Readiness says why an instance should get no traffic: warming up, a failed warm-up, a full
// queue, SIGTERM's drain (while every other route still answers), shutting down. Liveness
// stays 200 throughout.
TEST(Readiness, NamesWhyAnInstanceShouldGetNoTraffic) {
  server::ServerOptions o;
  o.models = sourceDir() / "samples";
  o.quiet = true;
  o.isolateImports = false;
  o.instance = "unit-a";
  auto renders = std::make_unique<InstantRenders>();
  InstantRenders& pool = *renders;
  server::ApiServer server(o, std::move(renders));
  const http::ServerLimits limits;
  const auto ready = [&] {
    const std::string out =
        http::exchange("GET /api/v1/health/ready HTTP/1.1\r\nHost: x\r\n\r\n", server, limits);
    const auto body = out.find("\r\n\r\n");
    return std::pair{statusesOf(out).at(0), json::parse(out.substr(body + 4))};
  };
  const auto live = [&] {
    return statusesOf(
        http::exchange("GET /api/v1/health/live HTTP/1.1\r\nHost: x\r\n\r\n", server, limits));
  };
  auto [status, doc] = ready();
  EXPECT_EQ(status, 200);
  EXPECT_EQ(doc["ready"], true);
  EXPECT_EQ(doc["instance"], "unit-a");
  const auto reasonWhen = [&](auto change, auto undo) {
    change();
    auto [s, d] = ready();
    undo();
    EXPECT_EQ(s, 503);
    EXPECT_EQ(d["ready"], false);
    EXPECT_EQ(live(), std::vector<int>{200});
    return d.value("reason", std::string());
  };
  EXPECT_EQ(reasonWhen([&] { pool.warm = 0; }, [&] { pool.warm = 1; }), "warming_up");
  EXPECT_EQ(reasonWhen([&] { pool.failures = 1; }, [&] { pool.failures = 0; }), "warmup_failed");
  // A full queue keeps the instance ready: the render is a 429, cache hits still answer.
  pool.queued = 8;
  EXPECT_EQ(ready().first, 200);
  pool.queued = 0;
  EXPECT_EQ(ready().first, 200);
  server.beginDrain();
  EXPECT_EQ(ready().second["reason"], "draining");
  const std::string render = http::exchange(
      "GET /api/v1/render?model=knot.obj&width=8&height=8&seed=1 HTTP/1.1\r\nHost: x\r\n\r\n",
      server, limits);
  EXPECT_EQ(statusesOf(render), std::vector<int>{200});  // draining still serves
  const std::string health =
      http::exchange("GET /api/v1/health HTTP/1.1\r\nHost: x\r\n\r\n", server, limits);
  EXPECT_NE(health.find("\"status\": \"draining\""), std::string::npos) << health;
}

// --require-gpu: an instance whose renderer is a CPU rasteriser is never ready (no_gpu).
TEST(Readiness, RequireGpuMakesASoftwareRendererNotReady) {
  EXPECT_TRUE(isSoftwareRenderer("llvmpipe (LLVM 15.0.6, 256 bits)"));
  EXPECT_TRUE(isSoftwareRenderer("softpipe"));
  EXPECT_TRUE(isSoftwareRenderer("Google SwiftShader"));
  EXPECT_FALSE(isSoftwareRenderer("NVIDIA H100 80GB HBM3/PCIe/SSE2"));
  EXPECT_FALSE(isSoftwareRenderer("AMD Radeon RX 7900 XTX (radeonsi, navi31, LLVM 15.0.7)"));
  for (const bool software : {true, false}) {
    server::ServerOptions o;
    o.models = sourceDir() / "samples";
    o.quiet = true;
    o.isolateImports = false;
    o.requireGpu = true;
    auto renders = std::make_unique<InstantRenders>();
    renders->info.renderer = software ? "llvmpipe (LLVM 15.0.6, 256 bits)" : "NVIDIA H100";
    renders->info.software = isSoftwareRenderer(renders->info.renderer);
    server::ApiServer server(o, std::move(renders));
    const std::string out = http::exchange("GET /api/v1/health/ready HTTP/1.1\r\nHost: x\r\n\r\n",
                                           server, http::ServerLimits{});
    EXPECT_EQ(statusesOf(out), std::vector<int>{software ? 503 : 200}) << out;
    EXPECT_EQ(out.find("\"no_gpu\"") != std::string::npos, software) << out;
  }
}

TEST(Exchange, AnswersPipelinedRequestsInOrderAndClosesOnlyWhenItMust) {
  const http::ServerLimits limits;
  const std::string out = http::exchange(
      "GET /api/v1/health HTTP/1.1\r\nHost: x\r\n\r\n"
      "GET /nowhere HTTP/1.1\r\nHost: x\r\n\r\n"
      "DELETE /api/v1/health HTTP/1.1\r\nHost: x\r\n\r\n"
      "GET /api/v1/render?model=knot.obj&width=8&height=8&seed=1 HTTP/1.1\r\nHost: x\r\n\r\n"
      "GET /api/v1/render?model=knot.obj&width=8&height=8&seed=3 HTTP/1.1\r\nHost: x\r\n\r\n"
      "POST /api/v1/render HTTP/1.1\r\nHost: x\r\nContent-Length: 999999999\r\n\r\n"
      "GET /api/v1/health HTTP/1.1\r\nHost: x\r\n\r\n",
      api(), limits);
  // 413 is answered from the head and closes (its body would follow): the last is not read.
  EXPECT_EQ(statusesOf(out), (std::vector<int>{200, 404, 405, 200, 413, 413}));
}

TEST(Exchange, OnlyImagesCarryValidators) {
  const http::ServerLimits limits;
  const std::string ok = http::exchange(
      "GET /api/v1/render?model=knot.obj&width=8&height=8&seed=4 HTTP/1.1\r\nHost: x\r\n\r\n",
      api(), limits);
  EXPECT_NE(ok.find("ETag: "), std::string::npos);
  EXPECT_NE(ok.find("Cache-Control: public"), std::string::npos);
  const std::string failed = http::exchange(
      "GET /api/v1/render?model=knot.obj&width=8&height=8&seed=6 HTTP/1.1\r\nHost: x\r\n\r\n",
      api(), limits);
  EXPECT_EQ(statusesOf(failed), std::vector<int>{413});
  EXPECT_EQ(failed.find("ETag"), std::string::npos);
  EXPECT_NE(failed.find("Cache-Control: no-store"), std::string::npos);
}

// The image format: named by format= (and quality=), else WebP when Accept names it, else
// PNG; every image response says Vary: Accept, and each format has its own ETag.
TEST(Exchange, FormatsAreNamedOrNegotiatedByAccept) {
  const http::ServerLimits limits;
  const auto get = [&](const std::string& query, const std::string& accept = "") {
    return http::exchange("GET /api/v1/render?model=knot.obj&width=8&height=8&seed=5" + query +
                              " HTTP/1.1\r\nHost: x\r\n" +
                              (accept.empty() ? "" : "Accept: " + accept + "\r\n") + "\r\n",
                          api(), limits);
  };
  const auto header = [](const std::string& response, const std::string& name) {
    const std::size_t at = response.find("\r\n" + name + ": ");
    if (at == std::string::npos) return std::string();
    const std::size_t from = at + name.size() + 4;
    return response.substr(from, response.find("\r\n", from) - from);
  };
  const std::string png = get("");
  EXPECT_EQ(header(png, "Content-Type"), "image/png");
  EXPECT_EQ(header(png, "Vary"), "Accept");
  const std::string browser = get("", "image/avif,image/webp,*/*;q=0.8");
  EXPECT_EQ(header(browser, "Content-Type"), "image/webp");
  EXPECT_NE(header(browser, "ETag"), header(png, "ETag"));
  EXPECT_EQ(header(get("", "image/webp;q=0, */*"), "Content-Type"), "image/png");
  EXPECT_EQ(header(get("", "*/*"), "Content-Type"), "image/png");
  // JPEG is negotiated too: asked alone, or ranked above the others; PNG wins ties.
  EXPECT_EQ(header(get("", "image/jpeg"), "Content-Type"), "image/jpeg");
  EXPECT_EQ(header(get("", "image/png;q=0.5, image/jpeg"), "Content-Type"), "image/jpeg");
  EXPECT_EQ(header(get("", "image/*"), "Content-Type"), "image/png");
  EXPECT_EQ(header(get("", "image/jpeg;q=0.9, image/*"), "Content-Type"), "image/png");
  EXPECT_EQ(header(get("", "text/html"), "Content-Type"), "image/png") << "nothing acceptable";
  // A named format wins over Accept.
  EXPECT_EQ(header(get("&format=jpeg&quality=80", "image/webp"), "Content-Type"), "image/jpeg");
  EXPECT_EQ(header(get("&format=png", "image/webp"), "Content-Type"), "image/png");
  EXPECT_EQ(statusesOf(get("&format=tiff")), std::vector<int>{400});
  EXPECT_EQ(statusesOf(get("&quality=80")), std::vector<int>{400}) << "quality without a format";
  EXPECT_EQ(statusesOf(get("&format=webp&quality=101")), std::vector<int>{400});
}

// If-None-Match compares weakly (RFC 9110 13.1.2): the strong tag, the same tag marked W/,
// one of a list and "*" all revalidate (304) an image this server made; another tag is a 200.
TEST(Exchange, IfNoneMatchComparesWeaklyAndTakesListsAndStar) {
  const http::ServerLimits limits;
  const auto get = [&](const std::string& ifNoneMatch) {
    return http::exchange(
        "GET /api/v1/render?model=knot.obj&width=8&height=8&seed=7 HTTP/1.1\r\nHost: x\r\n" +
            (ifNoneMatch.empty() ? "" : "If-None-Match: " + ifNoneMatch + "\r\n") + "\r\n",
        api(), limits);
  };
  const std::string first = get("");
  const std::size_t at = first.find("\r\nETag: ");
  ASSERT_NE(at, std::string::npos);
  const std::string etag = first.substr(at + 8, first.find("\r\n", at + 8) - at - 8);
  EXPECT_EQ(statusesOf(get(etag)), std::vector<int>{304});
  EXPECT_EQ(statusesOf(get("W/" + etag)), std::vector<int>{304});
  EXPECT_EQ(statusesOf(get("\"other\", W/" + etag)), std::vector<int>{304});
  EXPECT_EQ(statusesOf(get("*")), std::vector<int>{304});
  EXPECT_EQ(statusesOf(get("\"other\"")), std::vector<int>{200});
  EXPECT_EQ(statusesOf(get("W/\"other\", \"x\"")), std::vector<int>{200});
}

// A turntable: an animated WebP of the asked frames (each a job of the render service),
// cached with an ETag; its limits and formats are checked before any frame is queued.
TEST(Exchange, TurntablesAreAnimatedWebpsOfTheAskedFrames) {
  const http::ServerLimits limits;
  const auto get = [&](const std::string& query, const std::string& extra = "") {
    return http::exchange("GET /api/v1/turntable?model=knot.obj&width=8&height=8&seed=4" + query +
                              " HTTP/1.1\r\nHost: x\r\n" + extra + "\r\n",
                          api(), limits);
  };
  const std::string ok = get("&frames=5&fps=10");
  ASSERT_EQ(statusesOf(ok), std::vector<int>{200}) << ok.substr(0, 300);
  const std::size_t body = ok.find("\r\n\r\n") + 4;
  EXPECT_NE(ok.find("Content-Type: image/webp"), std::string::npos);
  const std::string webp = ok.substr(body);
  WebPData data{reinterpret_cast<const std::uint8_t*>(webp.data()), webp.size()};
  WebPAnimDecoderOptions opts;
  ASSERT_TRUE(WebPAnimDecoderOptionsInit(&opts));
  WebPAnimDecoder* dec = WebPAnimDecoderNew(&data, &opts);
  ASSERT_NE(dec, nullptr);
  WebPAnimInfo info;
  ASSERT_TRUE(WebPAnimDecoderGetInfo(dec, &info));
  EXPECT_EQ(info.frame_count, 5u);
  WebPAnimDecoderDelete(dec);
  // Cached and revalidated like stills.
  const std::size_t at = ok.find("ETag: ") + 6;
  const std::string etag = ok.substr(at, ok.find("\r\n", at) - at);
  EXPECT_EQ(statusesOf(get("&frames=5&fps=10", "If-None-Match: " + etag + "\r\n")),
            std::vector<int>{304});
  // More frames than the queue holds (8 here): fed a window at a time, not refused.
  const std::string many = get("&frames=100");
  ASSERT_EQ(statusesOf(many), std::vector<int>{200}) << many.substr(0, 300);
  const std::string manyWebp = many.substr(many.find("\r\n\r\n") + 4);
  WebPData manyData{reinterpret_cast<const std::uint8_t*>(manyWebp.data()), manyWebp.size()};
  WebPAnimDecoder* manyDec = WebPAnimDecoderNew(&manyData, &opts);
  ASSERT_NE(manyDec, nullptr);
  ASSERT_TRUE(WebPAnimDecoderGetInfo(manyDec, &info));
  EXPECT_EQ(info.frame_count, 100u);
  WebPAnimDecoderDelete(manyDec);
  EXPECT_EQ(statusesOf(get("&frames=1")), std::vector<int>{400});
  EXPECT_EQ(statusesOf(get("&frames=5&format=gif")), std::vector<int>{400});
  EXPECT_EQ(statusesOf(get("&frames=5&fps=0")), std::vector<int>{400});
  // frames x width x height past --max-turntable-pixels: 413 before anything is queued.
  const std::string big = http::exchange(
      "GET /api/v1/turntable?model=knot.obj&width=4096&height=4096&frames=2 HTTP/1.1\r\nHost: "
      "x\r\n\r\n",
      api(), limits);
  EXPECT_EQ(statusesOf(big), std::vector<int>{413});
}

}  // namespace
}  // namespace atelier::test

namespace atelier::test {
namespace {

// In a child process (the sandbox cannot be left): reads inside the root work, reads outside
// it, writes, sockets and exec do not. The exit status packs what was allowed.
TEST(Sandbox, ConfinesReadsToTheRootAndRefusesNetworkAndExec) {
  const fs::path root = processOutputDir("sandbox-root");
  fs::create_directories(root);
  std::ofstream(root / "inside.txt") << "ok";
  const engine::SandboxReport probe = engine::probeSandbox();
  engine::SandboxLimits limits;
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  limits.addressSpaceBytes = 0;  // the sanitizers' shadow memory needs terabytes of address space
#endif
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    const engine::SandboxReport r = engine::enterSandbox(root, limits);
    int bits = 0;
    rlimit as{};
    getrlimit(RLIMIT_AS, &as);
    if (limits.addressSpaceBytes == 0 || as.rlim_cur == limits.addressSpaceBytes) bits |= 64;
    const int inside = open((root / "inside.txt").c_str(), O_RDONLY);
    if (inside >= 0) bits |= 1;
    if (open("/etc/hostname", O_RDONLY) >= 0 || open("/etc/passwd", O_RDONLY) >= 0) bits |= 2;
    if (open((root / "new.txt").c_str(), O_WRONLY | O_CREAT, 0644) >= 0) bits |= 4;
    if (socket(AF_INET, SOCK_STREAM, 0) >= 0) bits |= 8;
    char* argv[] = {const_cast<char*>("/bin/true"), nullptr};
    execv("/bin/true", argv);  // returns only when refused
    bits |= 16;
    if (r.landlock) bits |= 32;
    _exit(bits);
  }
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  const int bits = WEXITSTATUS(status);
  EXPECT_TRUE(bits & 1) << "a file inside the root could not be read";
  EXPECT_FALSE(bits & 4) << "a file could be written";
  EXPECT_FALSE(bits & 8) << "a socket could be opened";
  EXPECT_TRUE(bits & 16) << "exec was allowed";
  EXPECT_TRUE(bits & 64) << "the address-space limit is not in force";
  if (probe.landlock) {
    EXPECT_TRUE(bits & 32);
    EXPECT_FALSE(bits & 2) << "a file outside the root could be read";
  } else {
    std::printf("landlock unavailable here: %s\n", probe.notes.c_str());
  }
}

// The cost model behind "do not start a job that cannot finish": per style and size of model,
// learnt from jobs of at least kMinPixels, scaled by pixels, following changes.
TEST(RenderCosts, ExpectsWhatJobsLikeItTookScaledByPixels) {
  engine::RenderCosts costs;
  const double mpx = 1e6;
  EXPECT_FALSE(costs.expectMs("cel", 1000, mpx)) << "nothing learnt yet";
  costs.record("cel", 1000, 64 * 48, 50);  // small: fixed costs, not learnt from
  EXPECT_FALSE(costs.expectMs("cel", 1000, mpx));
  costs.record("cel", 1000, mpx, 200);
  ASSERT_TRUE(costs.expectMs("cel", 1000, 4 * mpx));
  EXPECT_NEAR(*costs.expectMs("cel", 1000, 4 * mpx), 800, 1e-6);
  ASSERT_TRUE(costs.expectMs("cel", 600, mpx)) << "models within a power of two are alike";
  EXPECT_NEAR(*costs.expectMs("cel", 600, mpx), 200, 1e-6);
  EXPECT_FALSE(costs.expectMs("cel", 100000, mpx)) << "a much larger model is not alike";
  EXPECT_FALSE(costs.expectMs("pencil", 1000, mpx)) << "styles are apart";
  EXPECT_FALSE(costs.expectMs("cel", 1000, 100 * 100)) << "small jobs always start";
  costs.record("cel", 1000, mpx, 400);  // the machine got slower: the estimate follows
  ASSERT_TRUE(costs.expectMs("cel", 1000, mpx));
  EXPECT_GT(*costs.expectMs("cel", 1000, mpx), 200);
  EXPECT_LT(*costs.expectMs("cel", 1000, mpx), 400);
}

}  // namespace
}  // namespace atelier::test
