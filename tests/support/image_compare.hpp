#pragma once
// Golden-image comparison with a tolerance, and small image statistics for property tests.
#include <filesystem>
#include <string>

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

Image readPng(const std::filesystem::path& file);
void writePng(const Image& image, const std::filesystem::path& file);

}  // namespace atelier::test
