#pragma once
// Golden-image comparison with a tolerance, and small image statistics for property tests.
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>

#include <glm/glm.hpp>

#include "atelier/core/image.hpp"

namespace atelier::test {

struct ImageDifference {
  int maxDelta = 0;         // largest per-channel difference, 0-255
  double meanDelta = 0;     // mean per-channel difference
  double fractionOver = 0;  // fraction of pixels with any channel differing by > 32
  bool sizeMismatch = false;
};

ImageDifference compareImages(const Image& a, const Image& b);

// Compares `actual` with tests/golden/<name>.png. On mismatch writes <name>.actual.png and
// <name>.diff.png under build/test-output/golden and returns a message; empty when it matches.
// With ATELIER_UPDATE_GOLDEN=1 in the environment, (re)writes the golden instead (review it by
// eye before committing).
std::string checkGolden(const Image& actual, const std::string& name);

// Rec. 709 luminance (0-255) of an RGBA pixel's colour, as the property tests measure tone.
double luminance(const std::uint8_t* rgba);
double luminanceAt(const Image& image, int x, int y);
// The 3x3 Sobel gradient of luminance at (x, y): x to the right, y down. (x, y) must be at
// least one pixel inside the image.
glm::dvec2 sobelAt(const Image& image, int x, int y);

Image readPng(const std::filesystem::path& file);
// A width x height image of one RGBA colour (a texture to swap in, a flat reference).
Image solidImage(int width, int height, std::array<std::uint8_t, 4> rgba);
void writePng(const Image& image, const std::filesystem::path& file);

}  // namespace atelier::test
