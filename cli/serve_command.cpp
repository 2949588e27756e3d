// `atelier serve`: the HTTP render server. Every flag is also an ATELIER_* environment variable.
#include <pthread.h>
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <thread>

#include "atelier/api/api_server.hpp"
#include "atelier/core/error.hpp"
#include "atelier/core/log_event.hpp"
#include "atelier/pool/render_pool.hpp"
#include "commands.hpp"
#include "exit_codes.hpp"

namespace atelier::cli {

namespace {

struct ServeOptions {
  server::ServerOptions s;
  int gpu = -1;
};

constexpr std::size_t kMiB = std::size_t{1} << 20;

// The pool `atelier serve` runs: --workers GL workers on --gpu, --encoders, --queue, warm-up
// unless --no-warmup, --render-memory-mb, scene copies within --cache-mb. Throws
// Error(kGlUnavailable) when no context can be created.
std::unique_ptr<engine::RenderPool> makeRenderPool(const server::ServerOptions& o) {
  engine::RenderPoolOptions p;
  p.workers = std::max(1, o.workers);
  p.encoders = o.encoders;
  p.queueCapacity = o.queue;
  p.gl.device = o.gpu;
  if (o.warmup) p.warmup = engine::warmupJobs();
  p.frameMemoryBytes = o.renderMemoryMb * kMiB;
  // The model cache holds the scenes; each worker's GPU copies take at most its share of as
  // much again (llvmpipe keeps them in RAM).
  p.sceneBytesPerWorker = o.cacheMb * kMiB / static_cast<std::size_t>(p.workers);
  p.recycleAboveBytes = o.recycleRssMb * kMiB;
  return std::make_unique<engine::RenderPool>(std::move(p));
}

bool isLoopback(const std::string& host) {
  return host == "127.0.0.1" || host == "localhost" || host == "::1";
}

int run(ServeOptions& o) {
  if (o.gpu >= 0) o.s.gpu = o.gpu;
  if (o.s.allowUpload && o.s.token.empty() && !isLoopback(o.s.host))
    throw Error(ErrorCode::kInvalidArgument,
                "--allow-upload on a non-loopback --host needs --token");
  if (o.s.workers < 1 || o.s.workers > 64)
    throw Error(ErrorCode::kInvalidArgument, "--workers must be in [1, 64]");
  if (o.s.port < 0 || o.s.port > 65535)
    throw Error(ErrorCode::kInvalidArgument, "--port must be in [0, 65535]");

  // SIGTERM/SIGINT are taken by this thread (sigwait); every other thread inherits the mask.
  // SIGHUP (a closed terminal, a `kill -HUP` meant to reopen logs) is taken and ignored: the
  // log is stderr, there is nothing to reopen, and it must not kill the server undrained.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGINT);
  sigset_t blocked = signals;
  sigaddset(&blocked, SIGHUP);
  pthread_sigmask(SIG_BLOCK, &blocked, nullptr);

  std::unique_ptr<engine::RenderPool> pool = makeRenderPool(o.s);
  if (o.s.requireGpu && pool->glInfo().software)
    throw Error(ErrorCode::kGlUnavailable,
                "--require-gpu: OpenGL renders on the CPU here (" + pool->glInfo().renderer + ", " +
                    pool->glInfo().platform +
                    "): no GPU driver's EGL was found (with NVIDIA's container runtime, "
                    "NVIDIA_DRIVER_CAPABILITIES must include graphics)");
  server::ApiServer api(o.s, std::move(pool));
  const int port = api.bind();
  api.start();
  std::printf("atelier: serving %s on http://%s:%d/ (%d worker%s, GL ready)\n", o.s.models.c_str(),
              o.s.host.c_str(), port, o.s.workers, o.s.workers == 1 ? "" : "s");
  std::fflush(stdout);
  logEvent("info", "serving", "serving on http://" + o.s.host + ":" + std::to_string(port) + "/",
           {{"host", o.s.host},
            {"port", port},
            {"models", o.s.models.string()},
            {"workers", o.s.workers},
            {"instance", api.instance()}});

  int sig = 0;
  for (;;) {
    sigwait(&blocked, &sig);
    if (sig != SIGHUP) break;
    logEvent("info", "sighup_ignored", "SIGHUP ignored (the log is stderr; SIGTERM stops)");
  }
  // A second signal ends the process at once, whatever is still running.
  std::thread second([signals]() mutable {
    int again = 0;
    if (sigwait(&signals, &again) == 0 && again != 0) {
      logEvent("warning", "exit_now", "a second signal: exiting now", {{"signal", again}});
      std::_Exit(kExitInternal);
    }
  });
  second.detach();
  // SIGTERM is a rolling update's (Kubernetes, systemd): first report not-ready while still
  // serving, so that balancers probing /api/v1/health/ready stop sending; then close. SIGINT
  // (Ctrl-C) closes at once.
  if (sig == SIGTERM && o.s.drainDelaySeconds > 0) {
    logEvent("info", "draining",
             "SIGTERM: not ready for " + std::to_string(o.s.drainDelaySeconds) +
                 " s while serving, then closing",
             {{"signal", sig}, {"drain_delay_s", o.s.drainDelaySeconds}});
    api.beginDrain();
    std::this_thread::sleep_for(std::chrono::seconds(o.s.drainDelaySeconds));
  }
  logEvent("info", "closing",
           "finishing in-flight requests (up to " + std::to_string(o.s.graceSeconds) +
               " s; a second signal exits at once)",
           {{"signal", sig}, {"grace_s", o.s.graceSeconds}});
  api.stop();
  logEvent("info", "stopped", "stopped");
  return kExitOk;
}

}  // namespace

Run addServeCommand(CLI::App& app) {
  auto o = std::make_shared<ServeOptions>();
  server::ServerOptions& s = o->s;
  CLI::App* cmd =
      app.add_subcommand("serve", "Serve renders over HTTP (REST API, web client, metrics)");
  cmd->add_option("--host", s.host, "Address to bind (127.0.0.1 = this machine only)")
      ->envname("ATELIER_HOST")
      ->capture_default_str();
  cmd->add_option("--port", s.port, "TCP port (0 = any free port)")
      ->envname("ATELIER_PORT")
      ->capture_default_str();
  cmd->add_option("--models", s.models, "Directory of models to serve")
      ->envname("ATELIER_MODELS")
      ->capture_default_str();
  cmd->add_option("--data-dir", s.dataDir, "Where uploads are stored")
      ->envname("ATELIER_DATA_DIR")
      ->capture_default_str();
  cmd->add_option("--workers", s.workers, "Render threads, each with its own GL context")
      ->envname("ATELIER_WORKERS")
      ->capture_default_str();
  cmd->add_option("--encoders", s.encoders, "PNG encoder threads")
      ->envname("ATELIER_ENCODERS")
      ->capture_default_str();
  cmd->add_option("--queue", s.queue, "Jobs waiting for a worker before 429")
      ->envname("ATELIER_QUEUE")
      ->capture_default_str();
  cmd->add_option("--cache-mb", s.cacheMb, "Memory for imported models (LRU)")
      ->envname("ATELIER_CACHE_MB")
      ->capture_default_str();
  cmd->add_option("--response-cache-mb", s.responseCacheMb,
                  "Memory for encoded PNGs of repeated jobs")
      ->envname("ATELIER_RESPONSE_CACHE_MB")
      ->capture_default_str();
  cmd->add_option("--turntable-cache-mb", s.turntableCacheMb,
                  "Memory for encoded turntables of repeated jobs (apart from --response-cache-mb)")
      ->envname("ATELIER_TURNTABLE_CACHE_MB")
      ->capture_default_str();
  cmd->add_option("--render-memory-mb", s.renderMemoryMb,
                  "Frame memory of all render workers together (targets, pass textures, images "
                  "being encoded): jobs wait for their share, MSAA is reduced to fit")
      ->envname("ATELIER_RENDER_MEMORY_MB")
      ->check(CLI::Range(64, 1 << 20))
      ->capture_default_str();
  cmd->add_option("--recycle-rss-mb", s.recycleRssMb,
                  "After a heavy render, a worker restarts its GL context when the server's "
                  "resident memory is above this (0 = never)")
      ->envname("ATELIER_RECYCLE_RSS_MB")
      ->capture_default_str();
  cmd->add_flag("--allow-upload", s.allowUpload, "Accept POST /api/v1/models")
      ->envname("ATELIER_ALLOW_UPLOAD");
  cmd->add_option("--max-upload-mb", s.maxUploadMb, "Largest upload")
      ->envname("ATELIER_MAX_UPLOAD_MB")
      ->capture_default_str();
  cmd->add_option("--token", s.token,
                  "Bearer token required for every request but the liveness and readiness "
                  "probes")
      ->envname("ATELIER_TOKEN");
  cmd->add_option("--trusted-proxy", s.trustedProxies,
                  "A balancer's address or network (repeatable; e.g. 10.0.0.0/8): from these "
                  "peers the client is the one X-Forwarded-For or Forwarded names (fairness, "
                  "X-Atelier-Stream, logs); from others those headers are ignored")
      ->envname("ATELIER_TRUSTED_PROXIES")
      ->delimiter(',');
  cmd->add_option("--forwarded-header", s.forwardedHeader,
                  "The header the trusted proxies write, the only one read: x-forwarded-for "
                  "(HAProxy's option forwardfor) or forwarded (RFC 7239)")
      ->envname("ATELIER_FORWARDED_HEADER")
      ->check(CLI::IsMember({"x-forwarded-for", "forwarded"}))
      ->capture_default_str();
  cmd->add_flag("--metrics-without-token", s.metricsWithoutToken,
                "Serve /metrics without the token, for a scraper that sends none (keep the "
                "port where only it reaches)")
      ->envname("ATELIER_METRICS_WITHOUT_TOKEN");
  cmd->add_option("--cache-max-age", s.cacheMaxAge,
                  "Seconds clients and CDNs may keep an image (Cache-Control max-age); 0: "
                  "no-cache, revalidated by ETag every time")
      ->envname("ATELIER_CACHE_MAX_AGE")
      ->check(CLI::Range(0, 31536000))
      ->capture_default_str();
  cmd->add_option("--max-side", s.maxSide, "Largest width or height")
      ->envname("ATELIER_MAX_SIDE")
      ->capture_default_str();
  cmd->add_option("--max-pixels", s.maxPixels, "Largest width x height")
      ->envname("ATELIER_MAX_PIXELS")
      ->capture_default_str();
  cmd->add_option("--max-turntable-pixels", s.maxTurntablePixels,
                  "Largest frames x width x height of a turntable")
      ->envname("ATELIER_MAX_TURNTABLE_PIXELS")
      ->capture_default_str();
  cmd->add_option("--max-samples", s.maxSamples, "Largest MSAA sample count")
      ->envname("ATELIER_MAX_SAMPLES")
      ->capture_default_str();
  cmd->add_option("--max-body-kb", s.maxBodyKb, "Largest JSON request body")
      ->envname("ATELIER_MAX_BODY_KB")
      ->capture_default_str();
  cmd->add_option("--max-body-memory-mb", s.maxBodyMemoryMb,
                  "Request bodies held in memory at once, all connections together (503 beyond)")
      ->envname("ATELIER_MAX_BODY_MEMORY_MB")
      ->capture_default_str();
  cmd->add_option("--max-response-memory-mb", s.maxResponseMemoryMb,
                  "Response bodies being sent at once, all connections, each buffer once (503 "
                  "beyond)")
      ->envname("ATELIER_MAX_RESPONSE_MEMORY_MB")
      ->check(CLI::Range(1, 1 << 20))
      ->capture_default_str();
  cmd->add_option("--write-stall-ms", s.writeStallMs,
                  "A client that takes no byte of its response this long is disconnected")
      ->envname("ATELIER_WRITE_STALL_MS")
      ->check(CLI::Range(100, 3600000))
      ->capture_default_str();
  cmd->add_option("--max-texture-side", s.maxTextureSide,
                  "Textures larger than this on a side are halved until they fit")
      ->envname("ATELIER_MAX_TEXTURE_SIDE")
      ->check(CLI::Range(16, 16384))
      ->capture_default_str();
  cmd->add_option("--max-texture-pixels", s.maxTexturePixels,
                  "Pixels of all of one model's textures together (4 bytes each in memory); "
                  "textures are halved to fit")
      ->envname("ATELIER_MAX_TEXTURE_PIXELS")
      ->check(CLI::Range(std::size_t{4096}, std::size_t{1} << 32))
      ->capture_default_str();
  cmd->add_option("--max-triangles", s.maxTriangles, "Largest model")
      ->envname("ATELIER_MAX_TRIANGLES")
      ->capture_default_str();
  cmd->add_option("--timeout-ms", s.timeoutMs, "Per-request deadline")
      ->envname("ATELIER_TIMEOUT_MS")
      ->capture_default_str();
  cmd->add_option("--threads", s.threads,
                  "Handler threads for requests that may block (imports, uploads)")
      ->envname("ATELIER_THREADS")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  cmd->add_option("--max-connections", s.maxConnections,
                  "Open connections; beyond it idle ones are closed, then 503")
      ->envname("ATELIER_MAX_CONNECTIONS")
      ->check(CLI::Range(1, 1000000))
      ->capture_default_str();
  cmd->add_option("--max-headers", s.maxHeaders, "Header fields per request (431 beyond)")
      ->envname("ATELIER_MAX_HEADERS")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str();
  cmd->add_option("--max-head-kb", s.maxHeadKb, "Request line + headers, KiB (431 beyond)")
      ->envname("ATELIER_MAX_HEAD_KB")
      ->check(CLI::Range(1, 1024))
      ->capture_default_str();
  cmd->add_option("--head-timeout-ms", s.headTimeoutMs,
                  "The whole request head must arrive within this (408)")
      ->envname("ATELIER_HEAD_TIMEOUT_MS")
      ->check(CLI::Range(100, 3600000))
      ->capture_default_str();
  cmd->add_option("--body-timeout-ms", s.bodyTimeoutMs,
                  "The whole request body must arrive within this (408)")
      ->envname("ATELIER_BODY_TIMEOUT_MS")
      ->check(CLI::Range(100, 3600000))
      ->capture_default_str();
  cmd->add_option("--import-timeout", s.importTimeoutMs,
                  "Milliseconds an import may take before its importer is killed (422)")
      ->envname("ATELIER_IMPORT_TIMEOUT")
      ->check(CLI::Range(100, 3600000))
      ->capture_default_str();
  cmd->add_option("--import-workers", s.importWorkers, "Sandboxed importer processes")
      ->envname("ATELIER_IMPORT_WORKERS")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  cmd->add_flag("--isolate-imports,!--in-process-imports", s.isolateImports,
                "Import models in sandboxed worker processes (default on)")
      ->envname("ATELIER_ISOLATE_IMPORTS");
  cmd->add_option("--grace", s.graceSeconds,
                  "SIGTERM: seconds for in-flight requests before connections are closed")
      ->envname("ATELIER_GRACE")
      ->check(CLI::Range(0, 3600))
      ->capture_default_str();
  cmd->add_option("--drain-delay", s.drainDelaySeconds,
                  "SIGTERM: seconds of answering not-ready on /api/v1/health/ready while still "
                  "serving, before --grace begins (SIGINT skips it)")
      ->envname("ATELIER_DRAIN_DELAY")
      ->check(CLI::Range(0, 3600))
      ->capture_default_str();
  cmd->add_option("--instance", s.instance,
                  "This server's name in the X-Atelier-Instance header (default: the host name)")
      ->envname("ATELIER_INSTANCE");
  cmd->add_option("--keep-alive", s.keepAliveSeconds, "Idle keep-alive timeout, seconds")
      ->envname("ATELIER_KEEP_ALIVE")
      ->check(CLI::Range(1, 3600))
      ->capture_default_str();
  // ATELIER_EGL_DEVICE is read by the GL layer itself (for every command).
  cmd->add_option("--gpu", o->gpu,
                  "EGL device index (default: ATELIER_EGL_DEVICE, else the first GPU)");
  cmd->add_flag("-q,--quiet", s.quiet, "No per-request log lines")->envname("ATELIER_QUIET");
  cmd->add_flag("--require-gpu", s.requireGpu,
                "Refuse to serve on a CPU rasteriser (llvmpipe): start-up fails, readiness "
                "says no_gpu")
      ->envname("ATELIER_REQUIRE_GPU");
  cmd->add_flag("--log-probes", s.logProbes,
                "Log liveness and readiness probes too (omitted by default: kubelets and "
                "balancers poll them every few seconds)")
      ->envname("ATELIER_LOG_PROBES");
  cmd->add_flag("--warmup,!--no-warmup", s.warmup,
                "Workers render every style once at start (default on; the first request of a "
                "style is then as fast as the next)")
      ->envname("ATELIER_WARMUP");
  return [o] { return run(*o); };
}

}  // namespace atelier::cli
