#pragma once
// Settings of `atelier serve` (flags, each also an ATELIER_* environment variable).
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace atelier::server {

struct ServerOptions {
  std::string host = "127.0.0.1";
  int port = 8080;  // 0 = any free port (tests)
  std::filesystem::path models = "samples";
  std::filesystem::path dataDir = "atelier-data";  // uploads live here
  int workers = 2;            // render threads, each with its own GL context (2: +30% on llvmpipe)
  int encoders = 2;           // PNG encoder threads
  std::size_t queue = 64;     // jobs waiting for a worker before 429
  std::size_t cacheMb = 256;  // imported models kept in memory (and as much in GPU copies)
  std::size_t responseCacheMb = 128;  // encoded PNGs kept for repeated jobs
  std::size_t turntableCacheMb = 64;  // encoded turntables kept (a budget of its own)
  std::size_t renderMemoryMb = 768;   // frames in flight, kept targets, images being encoded
  std::size_t recycleRssMb = 1024;    // a worker restarts its GL context above this RSS (0 = never)
  bool allowUpload = false;
  std::size_t maxUploadMb = 64;
  std::string token;  // bearer token; empty = none
  // Serve /metrics without the token (a scraper that sends none); probes never need it.
  bool metricsWithoutToken = false;
  int cacheMaxAge = 300;             // Cache-Control max-age of images, seconds; 0 = no-cache
  int maxSide = 4096;                // largest width or height a request may ask for
  long long maxPixels = 16LL << 20;  // largest width x height
  long long maxTurntablePixels = 16LL << 20;  // largest frames x width x height of a turntable
  int maxSamples = 8;
  std::size_t maxBodyKb = 256;        // JSON request bodies
  std::size_t maxBodyMemoryMb = 256;  // request bodies held at once, all connections (503 beyond)
  std::size_t maxResponseMemoryMb = 256;  // response bodies being written, each buffer once
  int writeStallMs = 10000;  // a client that takes no byte of its response this long is cut
  std::size_t maxTriangles = 5'000'000;
  int maxTextureSide = 4096;                 // textures are halved past this side
  std::size_t maxTexturePixels = 64u << 20;  // all of one model's textures together
  int timeoutMs = 30000;                     // per-request deadline (queue + render + encode)
  int threads = 16;                   // handler threads (imports, uploads); connections need none
  int keepAliveSeconds = 5;           // idle keep-alive connections are closed after this
  std::size_t maxConnections = 4096;  // open connections (idle closed first, then 503)
  std::size_t maxHeaders = 100;       // header fields per request (431 beyond)
  std::size_t maxHeadKb = 16;         // request line + headers (431 beyond)
  int headTimeoutMs = 10000;          // the whole request head must arrive within this
  int bodyTimeoutMs = 60000;          // the whole body must arrive within this
  bool isolateImports = true;         // import in sandboxed worker processes (off: in this process)
  int importWorkers = 2;
  int importTimeoutMs = 10000;  // an import running longer is killed (422)
  int graceSeconds = 20;        // SIGTERM: time given to in-flight requests before closing
  int drainDelaySeconds = 5;    // SIGTERM: not ready (still serving) this long before closing
  std::string instance;         // X-Atelier-Instance on every response (empty: the host name)
  // Balancers (CIDRs or addresses) whose X-Forwarded-For / Forwarded name the client: clients
  // are keyed by that for fairness, X-Atelier-Stream and the logs; from any other peer the
  // headers are ignored.
  std::vector<std::string> trustedProxies;
  // The header those balancers write: "x-forwarded-for" (HAProxy's option forwardfor) or
  // "forwarded" (RFC 7239); only that one is read.
  std::string forwardedHeader = "x-forwarded-for";
  std::optional<int> gpu;  // EGL device
  // Refuse to serve on a CPU rasteriser: start-up fails, readiness says no_gpu (a GPU node
  // whose driver's EGL is missing would otherwise render on llvmpipe, Ready and slow).
  bool requireGpu = false;
  bool quiet = false;      // no per-request log lines
  bool logProbes = false;  // log liveness and readiness probes too (omitted: they drown it)
  bool warmup = true;      // workers render every style once before taking requests
};

}  // namespace atelier::server
