// The request handler as a whole: request bytes in, response bytes out, no socket. The same
// parser, checks and routes as `atelier serve` over the bundled samples, with a render
// service that answers at once instead of GL workers.
#include <cstdint>
#include <string>

#include "atelier/api/api_server.hpp"
#include "exchange.hpp"
#include "instant_renders.hpp"

namespace {

atelier::server::ApiServer& api() {
  static atelier::server::ApiServer* server = [] {
    atelier::server::ServerOptions o;
    o.models = ATELIER_SOURCE_DIR "/samples";
    o.quiet = true;
    o.isolateImports = false;  // /proc/self/exe is this test, not atelier-bin
    o.timeoutMs = 2000;
    return new atelier::server::ApiServer(o, std::make_unique<atelier::test::InstantRenders>());
  }();
  return *server;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  atelier::http::ServerLimits limits;
  (void)atelier::http::exchange(bytes, api(), limits);
  return 0;
}
