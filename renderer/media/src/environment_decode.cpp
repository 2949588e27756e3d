// Environment decoding with stb_image: the header first (size and aspect), then the pixels,
// then a box filter down to the prefilter's working size.
#include "atelier/media/environment_decode.hpp"

#include <stb/stb_image.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstring>
#include <fstream>
#include <memory>
#include <vector>

#include "atelier/core/error.hpp"
#include "atelier/core/hdr_scan.hpp"

namespace atelier {

namespace {

[[noreturn]] void refuse(const std::string& name, const std::string& reason) {
  throw Error(ErrorCode::kInvalidArgument, name + ": " + reason);
}

std::string stbReason() {
  const char* reason = stbi_failure_reason();
  return reason ? reason : "unknown error";
}

std::string sizeText(int w, int h) {
  return std::to_string(w) + "x" + std::to_string(h);
}

// Averages factor x factor blocks of a w x h image (the last blocks clipped to the image).
// `texel(x, y, c)` reads the source as linear radiance.
template <typename Texel>
EnvironmentImage boxFilter(int w, int h, int factor, Texel texel) {
  EnvironmentImage out{(w + factor - 1) / factor, (h + factor - 1) / factor, {}};
  out.rgb.resize(static_cast<std::size_t>(out.width) * out.height * 3);
  for (int oy = 0; oy < out.height; ++oy)
    for (int ox = 0; ox < out.width; ++ox) {
      const int x1 = std::min(w, (ox + 1) * factor), y1 = std::min(h, (oy + 1) * factor);
      double sum[3] = {0.0, 0.0, 0.0};
      for (int y = oy * factor; y < y1; ++y)
        for (int x = ox * factor; x < x1; ++x)
          for (int c = 0; c < 3; ++c) sum[c] += sanitizeRadiance(texel(x, y, c));
      const double count = static_cast<double>(x1 - ox * factor) * (y1 - oy * factor);
      float* o = &out.rgb[(static_cast<std::size_t>(oy) * out.width + ox) * 3];
      for (int c = 0; c < 3; ++c) o[c] = sanitizeRadiance(static_cast<float>(sum[c] / count));
    }
  return out;
}

// The sRGB curve's inverse for each 8-bit value.
const float* srgbTable() {
  static const auto table = [] {
    std::array<float, 256> t{};
    for (int i = 0; i < 256; ++i) {
      const double s = i / 255.0;
      t[i] = static_cast<float>(s <= 0.04045 ? s / 12.92 : std::pow((s + 0.055) / 1.055, 2.4));
    }
    return t;
  }();
  return table.data();
}

}  // namespace

EnvironmentImage decodeEnvironment(std::span<const std::uint8_t> bytes, const std::string& name,
                                   std::size_t maxPixels) {
  if (bytes.size() > static_cast<std::size_t>(INT_MAX)) refuse(name, "file larger than 2 GB");
  const int size = static_cast<int>(bytes.size());
  int w = 0, h = 0, channels = 0;
  if (!stbi_info_from_memory(bytes.data(), size, &w, &h, &channels) || w <= 0 || h <= 0)
    refuse(name, "not a readable image (" + stbReason() + ")");
  if (static_cast<std::size_t>(w) * static_cast<std::size_t>(h) > maxPixels)
    refuse(name, sizeText(w, h) + " pixels is more than the " + std::to_string(maxPixels) +
                     " an environment may have");
  // 2:1 within 1%: |w - 2h| <= 2h / 100, in integers.
  if (std::abs(static_cast<long long>(w) - 2LL * h) * 100 > 2LL * h)
    refuse(name, sizeText(w, h) + " is not an equirectangular (2:1) image");

  // The integer factor that brings both sides within the working size.
  const int factor = std::max({1, (w + kMaxEnvironmentWidth - 1) / kMaxEnvironmentWidth,
                               (h + kMaxEnvironmentHeight - 1) / kMaxEnvironmentHeight});
  const std::size_t row = static_cast<std::size_t>(w) * 3;
  // The decoder reads the header again: the pixels must be those just checked.
  const auto checkSize = [&, infoW = w, infoH = h] {
    if (w != infoW || h != infoH) refuse(name, "decoded size differs from the header's");
  };
  if (hdrRunsTruncated(bytes)) refuse(name, "run-length data ends before the last pixel");
  if (stbi_is_hdr_from_memory(bytes.data(), size)) {
    std::unique_ptr<float, void (*)(void*)> data(
        stbi_loadf_from_memory(bytes.data(), size, &w, &h, &channels, 3), stbi_image_free);
    if (!data) refuse(name, "cannot decode (" + stbReason() + ")");
    checkSize();
    const float* p = data.get();
    return boxFilter(w, h, factor,
                     [p, row](int x, int y, int c) { return p[y * row + x * std::size_t{3} + c]; });
  }
  std::unique_ptr<stbi_uc, void (*)(void*)> data(
      stbi_load_from_memory(bytes.data(), size, &w, &h, &channels, 3), stbi_image_free);
  if (!data) refuse(name, "cannot decode (" + stbReason() + ")");
  checkSize();
  const stbi_uc* p = data.get();
  const float* linear = srgbTable();
  return boxFilter(w, h, factor, [p, row, linear](int x, int y, int c) {
    return linear[p[y * row + x * std::size_t{3} + c]];
  });
}

EnvironmentImage readEnvironmentFile(const std::filesystem::path& file, const std::string& name,
                                     std::size_t maxBytes) {
  std::ifstream in(file, std::ios::binary);
  if (!in) refuse(name, std::string("cannot be opened: ") + std::strerror(errno));
  std::vector<std::uint8_t> bytes;
  std::array<char, 1 << 16> chunk{};
  while (in) {
    in.read(chunk.data(), chunk.size());
    const auto got = static_cast<std::size_t>(in.gcount());
    if (bytes.size() + got > maxBytes)
      throw Error(ErrorCode::kLimitExceeded,
                  name + ": larger than " + std::to_string(maxBytes >> 20) + " MiB");
    bytes.insert(bytes.end(), chunk.data(), chunk.data() + got);
  }
  if (!in.eof()) refuse(name, "could not be read");
  return decodeEnvironment(bytes, name);
}

JobEnvironment readJobEnvironment(const std::filesystem::path& file, const std::string& jobName,
                                  const std::string& name, std::size_t maxBytes) {
  auto image = std::make_shared<EnvironmentImage>(readEnvironmentFile(file, name, maxBytes));
  const std::uint64_t key = environmentKey(*image);
  return {jobName, key, std::move(image)};
}

}  // namespace atelier
