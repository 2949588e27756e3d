// Environment decoding (stb_image's Radiance, PNG and JPEG readers) of uploaded bytes, then a
// small prefilter of whatever decodes: any bytes, including headers that declare huge images
// (refused before allocation), and any radiance, including RGBE's huge exponents.
#include <cmath>
#include <cstdint>

#include "atelier/core/environment.hpp"
#include "atelier/core/error.hpp"
#include "atelier/media/environment_decode.hpp"

// stb_image compiled here, instrumented: Debian's libstb.so is not, and the executable's
// definitions take the place of the shared library's for decodeEnvironment's calls.
#define STB_IMAGE_IMPLEMENTATION
#include <stb/stb_image.h>

namespace {

bool valid(const atelier::EnvironmentImage& image, int maxWidth) {
  if (image.width < 1 || image.width > maxWidth || image.height < 1 ||
      image.rgb.size() != static_cast<std::size_t>(image.width) * image.height * 3)
    return false;
  for (float value : image.rgb)
    if (!(value >= 0.0f && value <= atelier::kMaxRadiance)) return false;  // NaN too
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // Room for sources past 1024 x 512 (the box filter's path; an RLE .hdr declares one in a few
  // bytes), small enough that a decode stays within milliseconds.
  constexpr std::size_t kMaxPixels = 2100 * 1050;
  try {
    const atelier::EnvironmentImage image =
        atelier::decodeEnvironment({data, size}, "fuzz.hdr", kMaxPixels);
    if (!valid(image, atelier::kMaxEnvironmentWidth)) __builtin_trap();
    const atelier::PrefilteredEnvironment env = atelier::prefilterEnvironment(image, 16, 3, 8);
    if (!valid(env.irradiance, 8) || env.specular.size() != 3) __builtin_trap();
    for (const atelier::EnvironmentImage& level : env.specular)
      if (!valid(level, 16)) __builtin_trap();
  } catch (const atelier::Error& e) {
    if (e.code() != atelier::ErrorCode::kInvalidArgument) __builtin_trap();
  }
  return 0;
}
