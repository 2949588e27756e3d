#include "atelier/core/gl_info.hpp"

#include <array>

namespace atelier {

bool isSoftwareRenderer(const std::string& renderer) {
  // Mesa's names ("llvmpipe (LLVM 15.0.6, 256 bits)", "softpipe", "Software Rasterizer"),
  // Google's SwiftShader; matched as words a GPU's name never holds.
  constexpr std::array<const char*, 5> kSoftware = {"llvmpipe", "softpipe", "Software Rasterizer",
                                                    "SwiftShader", "swrast"};
  for (const char* name : kSoftware)
    if (renderer.find(name) != std::string::npos) return true;
  return false;
}

}  // namespace atelier
