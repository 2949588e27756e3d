// HTTP details the second hostile round found: framing that lets a body pass as a second
// request, Host, the 408 that was logged but never sent, the token's scheme and comparison,
// SIGHUP, half-closed clients and HEAD.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/socket.h>

#include <thread>

#include "raw_http.hpp"
#include "server_process.hpp"
#include "test_paths.hpp"

namespace atelier::test {
namespace {

using namespace std::chrono_literals;

const auto& get = getRequest;

std::vector<std::string> defaultArgs() {
  return {"--models", samplePath("").string(), "-q"};
}

// Everything the server sends on one connection for `bytes`, until it closes (or 3 s pass).
std::vector<RawResponse> exchangeAll(int port, const std::string& bytes) {
  RawConnection c(port);
  c.send(bytes);
  return parseResponses(c.receive(3s));
}

TEST(Protocol, ATransferEncodingThatDoesNotEndInChunkedIsA400AndNothingIsSmuggled) {
  ServerProcess s(defaultArgs());
  // The body is a whole second request: were the coding ignored, it would be answered.
  const std::string smuggled = "GET /api/v1/styles HTTP/1.1\r\nHost: x\r\n\r\n";
  for (const std::string coding :
       {"xchunked", "gzip", "chunked, identity", "identity"}) {  // NOLINT
    const auto answers = exchangeAll(
        s.port(), "POST /api/v1/render HTTP/1.1\r\nHost: x\r\nTransfer-Encoding: " + coding +
                      "\r\n\r\n" + smuggled);
    ASSERT_EQ(answers.size(), 1u) << coding << ": the body was read as a request";
    EXPECT_EQ(answers[0].status, 400) << coding;
    EXPECT_NE(answers[0].body.find("transfer-encoding"), std::string::npos) << answers[0].body;
  }
  const auto http10 = exchangeAll(
      s.port(), "POST /api/v1/render HTTP/1.0\r\nTransfer-Encoding: chunked\r\n\r\n0\r\n\r\n");
  ASSERT_EQ(http10.size(), 1u);
  EXPECT_EQ(http10[0].status, 400) << "Transfer-Encoding on HTTP/1.0";
  EXPECT_EQ(rawRequest(s.port(), get("/api/v1/health")).status, 200);
}

TEST(Protocol, AnHttp11RequestNeedsExactlyOneHost) {
  ServerProcess s(defaultArgs());
  EXPECT_EQ(rawRequest(s.port(), "GET /api/v1/health HTTP/1.1\r\n\r\n").status, 400);
  EXPECT_EQ(
      rawRequest(s.port(), "GET /api/v1/health HTTP/1.1\r\nHost: a\r\nHost: b\r\n\r\n").status,
      400);
  EXPECT_EQ(rawRequest(s.port(), "GET /api/v1/health HTTP/1.1\r\nHost: a\r\n\r\n").status, 200);
  // HTTP/1.0 has no Host requirement (HAProxy's plain health check sends none).
  EXPECT_EQ(rawRequest(s.port(), "GET /api/v1/health HTTP/1.0\r\n\r\n").status, 200);
}

TEST(Protocol, HeadAndBodyDeadlinesAnswer408BeforeClosing) {
  std::vector<std::string> args = defaultArgs();
  args.insert(args.end(), {"--head-timeout-ms", "300", "--body-timeout-ms", "300"});
  ServerProcess s(args);
  RawConnection head(s.port());
  head.send("GET /api/v1/health HTTP/1.1\r\nHost: x\r\n");  // never finished
  auto answers = parseResponses(head.receive(3s));
  ASSERT_EQ(answers.size(), 1u) << "a bare close instead of the 408";
  EXPECT_EQ(answers[0].status, 408);
  RawConnection body(s.port());
  body.send("POST /api/v1/render HTTP/1.1\r\nHost: x\r\nContent-Length: 100\r\n\r\n{\"model\"");
  answers = parseResponses(body.receive(3s));
  ASSERT_EQ(answers.size(), 1u) << "a bare close instead of the 408";
  EXPECT_EQ(answers[0].status, 408);
  EXPECT_TRUE(body.closedByPeer(3s));
}

TEST(Protocol, TheBearerSchemeIsCaseInsensitiveAndOnlyTheWholeTokenPasses) {
  std::vector<std::string> args = defaultArgs();
  args.insert(args.end(), {"--token", "s3cret"});
  ServerProcess s(args);
  const auto with = [&](const std::string& authorization) {
    return rawRequest(s.port(), "GET /api/v1/health HTTP/1.1\r\nHost: x\r\nAuthorization: " +
                                    authorization + "\r\n\r\n")
        .status;
  };
  EXPECT_EQ(with("Bearer s3cret"), 200);
  EXPECT_EQ(with("bearer s3cret"), 200);
  EXPECT_EQ(with("BEARER s3cret"), 200);
  EXPECT_EQ(with("Bearer s3cre"), 401);
  EXPECT_EQ(with("Bearer s3cretX"), 401);
  EXPECT_EQ(with("Bearer "), 401);
  EXPECT_EQ(with("Basic s3cret"), 401);
  EXPECT_EQ(with("Bearers3cret"), 401);
}

TEST(Protocol, SighupIsIgnoredAndSigtermStillDrains) {
  ServerProcess s(defaultArgs());
  ASSERT_EQ(kill(s.pid(), SIGHUP), 0);
  std::this_thread::sleep_for(300ms);
  EXPECT_EQ(rawRequest(s.port(), get("/api/v1/health")).status, 200) << s.log();
  EXPECT_NE(s.log().find("SIGHUP ignored"), std::string::npos) << s.log();
  EXPECT_EQ(s.terminate(30), 0);
}

TEST(Protocol, AClientThatHalfClosesAfterItsRequestGetsItsImage) {
  ServerProcess s(defaultArgs());
  RawConnection c(s.port());
  c.send(get("/api/v1/render?model=knot.obj&style=watercolor&width=512&height=512"));
  ASSERT_EQ(shutdown(c.fd(), SHUT_WR), 0);  // done sending, still reading
  const auto answers = parseResponses(c.receive(30s, [](const std::string& b) {
    const auto got = parseResponses(b);
    return !got.empty() && got.back().status >= 200;
  }));
  ASSERT_FALSE(answers.empty());
  // An interim 100 may come first: the final answer is the image.
  EXPECT_EQ(answers.back().status, 200) << answers.back().body;
  EXPECT_EQ(headerOf(answers.back(), "content-type"), "image/png");
}

TEST(Protocol, HeadIsAnsweredOnEveryGetRoute) {
  ServerProcess s(defaultArgs());
  for (const std::string target : {"/api/v1/health", "/api/v1/styles",
                                   "/api/v1/render?model=knot.obj&width=64&height=48", "/"}) {
    const RawResponse full = rawRequest(s.port(), get(target));
    ASSERT_EQ(full.status, 200) << target;
    RawConnection c(s.port());
    c.send("HEAD " + target + " HTTP/1.1\r\nHost: x\r\n\r\n" + get("/api/v1/health"));
    // The HEAD's headers without a body, then the next request's answer on the same connection.
    const std::string bytes = c.receive(10s, [](const std::string& b) {
      return b.find("HTTP/1.1 200", b.find("\r\n\r\n")) != std::string::npos &&
             hasCompleteResponse(b.substr(b.find("HTTP/1.1 200", b.find("\r\n\r\n"))));
    });
    const std::size_t end = bytes.find("\r\n\r\n");
    ASSERT_NE(end, std::string::npos) << target;
    const std::string headHead = bytes.substr(0, end);
    EXPECT_EQ(headHead.rfind("HTTP/1.1 200", 0), 0u) << headHead;
    RawResponse asHead;
    asHead.head = headHead;
    // The health document changes from one request to the next (uptime); the others do not.
    if (target == "/api/v1/health") {
      EXPECT_GT(std::stoul(headerOf(asHead, "content-length")), 100u) << target;
    } else {
      EXPECT_EQ(headerOf(asHead, "content-length"), std::to_string(full.body.size())) << target;
    }
    EXPECT_EQ(bytes.compare(end + 4, 12, "HTTP/1.1 200"), 0) << "a body followed the HEAD";
  }
  const RawResponse post =
      rawRequest(s.port(), "DELETE /api/v1/health HTTP/1.1\r\nHost: x\r\n\r\n");
  EXPECT_EQ(post.status, 405);
  EXPECT_NE(headerOf(post, "allow").find("HEAD"), std::string::npos) << headerOf(post, "allow");
}

}  // namespace
}  // namespace atelier::test
