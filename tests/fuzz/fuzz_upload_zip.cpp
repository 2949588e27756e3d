// An uploaded .zip: libarchive's zip reader behind unpackZip's limits and path checks, and
// the choice of the model to render. Every path that comes out must be safe to join to a
// folder.
#include <cstdint>
#include <string>

#include "atelier/core/error.hpp"
#include "upload_bundle.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view zip(reinterpret_cast<const char*>(data), size);
  try {
    const auto files = atelier::server::unpackZip(zip, {.maxFiles = 64, .maxBytes = 4u << 20});
    std::size_t total = 0;
    for (const auto& f : files) {
      total += f.bytes.size();
      if (f.path.empty() || f.path[0] == '/' || f.path.find("..") == 0 ||
          f.path.find("/../") != std::string::npos || f.path.find('\\') != std::string::npos)
        __builtin_trap();  // a path that could leave the upload's folder
    }
    if (files.size() > 64 || total > (4u << 20)) __builtin_trap();  // past the limits
    atelier::server::mainModelIndex(files, "");
  } catch (const atelier::Error&) {
  }
  return 0;
}
