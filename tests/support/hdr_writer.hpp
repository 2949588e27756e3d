#pragma once
// Radiance .hdr files for tests: flat (uncompressed) RGBE pixels after the header.
#include <cstdint>
#include <string>
#include <vector>

namespace atelier::test {

// `rgbe` holds width x height x 4 bytes, row by row from the top.
inline std::vector<std::uint8_t> hdrFile(int width, int height,
                                         const std::vector<std::uint8_t>& rgbe) {
  const std::string header = "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y " + std::to_string(height) +
                             " +X " + std::to_string(width) + "\n";
  std::vector<std::uint8_t> bytes(header.begin(), header.end());
  bytes.insert(bytes.end(), rgbe.begin(), rgbe.end());
  return bytes;
}

// A width x height file of one colour: mantissas r, g, b with exponent byte e.
inline std::vector<std::uint8_t> uniformHdrFile(int width, int height, std::uint8_t r,
                                                std::uint8_t g, std::uint8_t b,
                                                std::uint8_t e = 129) {
  std::vector<std::uint8_t> rgbe;
  for (int i = 0; i < width * height; ++i) rgbe.insert(rgbe.end(), {r, g, b, e});
  return hdrFile(width, height, rgbe);
}

}  // namespace atelier::test
