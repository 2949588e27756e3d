// The JSON body of POST /api/v1/render and /api/v1/sheet to a job (and its canonical form).
#include <cstdint>

#include "render_request_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  atelier::http::Request req;
  req.method = "POST";
  req.body.assign(reinterpret_cast<const char*>(data), size);
  for (const bool sheet : {false, true}) atelier::fuzz::parseAndCheck(req, sheet);
  return 0;
}
