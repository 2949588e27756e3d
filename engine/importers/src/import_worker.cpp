#include "atelier/importers/import_worker.hpp"
#include "atelier/import/scene_import.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <nlohmann/json.hpp>

#include "atelier/core/error.hpp"
#include "atelier/core/scene.hpp"
#include "atelier/core/scene_blob.hpp"
#include "atelier/importers/sandbox.hpp"
#include "import_protocol.hpp"

namespace atelier::engine {

namespace {

using nlohmann::json;
constexpr auto kForever = std::chrono::steady_clock::time_point::max();
constexpr std::size_t kMaxBlob = std::size_t{8} << 30;

// In the child: confined, it imports and answers on `out`, then exits.
[[noreturn]] void importInChild(const json& request, int out) {
  SandboxLimits limits;
  limits.addressSpaceBytes = request.value("max_memory", limits.addressSpaceBytes);
  limits.cpuSeconds = request.value("cpu_seconds", limits.cpuSeconds);
  // The worker's pipes are not ours: a server that sees the worker die must see EOF at once,
  // not when this child lets go of them. And this child dies with the worker.
  const int null = open("/dev/null", O_RDWR | O_CLOEXEC);
  if (null >= 0) {
    dup2(null, 0);
    dup2(null, 1);
    close(null);
  }
  prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (getppid() == 1) _exit(3);  // the worker died before the line above
  enterSandbox(request.at("root").get<std::string>(), limits);
  try {
    ImportOptions options;
    options.maxTriangles = request.value("max_triangles", std::size_t{0});
    options.maxTextureSide = request.value("max_texture_side", options.maxTextureSide);
    options.maxTexturePixels = request.value("max_texture_pixels", options.maxTexturePixels);
    options.displayName = request.value("display", std::string());
    options.readRoot = request.at("root").get<std::string>();  // with or without Landlock
    const auto scene = loadScene(request.at("file").get<std::string>(), options);
    import::writeFrame(out, 'S', serializeScene(*scene));
  } catch (const Error& e) {
    import::writeFrame(out, 'E',
                       json{{"code", static_cast<int>(e.code())},
                            {"message", e.what()},
                            { "detail",
                              e.detail() }}
                           .dump(-1, ' ', false, json::error_handler_t::replace));
  } catch (const std::bad_alloc&) {
    import::writeFrame(out, 'E',
                       json{{"code", static_cast<int>(ErrorCode::kLimitExceeded)},
                            { "message",
                              "the import ran out of memory" }}
                           .dump());
  } catch (const std::exception& e) {
    import::writeFrame(out, 'E',
                       json{{"code", static_cast<int>(ErrorCode::kInvalidModel)},
                            { "message",
                              e.what() }}
                           .dump(-1, ' ', false, json::error_handler_t::replace));
  }
  _exit(0);
}

// Forks the child for one request, relays its answer, or says how it died.
void serve(const json& request) {
  int pipefd[2];
  if (pipe(pipefd) != 0) {
    import::writeFrame(1, 'C', json{{ "error", std::strerror(errno) }}.dump());
    return;
  }
  const pid_t child = fork();
  if (child == 0) {
    close(pipefd[0]);
    importInChild(request, pipefd[1]);
  }
  close(pipefd[1]);
  import::Frame answer;
  const import::ReadStatus read = child > 0
                                      ? import::readFrame(pipefd[0], answer, kForever, kMaxBlob)
                                      : import::ReadStatus::kClosed;
  close(pipefd[0]);
  int status = 0;
  if (child > 0)
    while (waitpid(child, &status, 0) < 0 && errno == EINTR) {
    }
  const bool clean = child > 0 && WIFEXITED(status) && WEXITSTATUS(status) == 0;
  if (read == import::ReadStatus::kOk && clean) {
    import::writeFrame(1, answer.kind, answer.payload);
    return;
  }
  json died = json::object();
  if (child > 0 && WIFSIGNALED(status)) died["signal"] = WTERMSIG(status);
  if (child > 0 && WIFEXITED(status)) died["exit"] = WEXITSTATUS(status);
  import::writeFrame(1, 'C', died.dump());
}

}  // namespace

int runImportWorker() {
  signal(SIGPIPE, SIG_IGN);
  for (;;) {
    import::Frame request;
    if (import::readFrame(0, request, kForever, 1 << 20) != import::ReadStatus::kOk) return 0;
    if (request.kind != 'Q') return 2;
    const json r = json::parse(request.payload, nullptr, false);
    if (r.is_discarded() || !r.is_object() || !r.contains("file") || !r.contains("root")) return 2;
    serve(r);
  }
}

}  // namespace atelier::engine
