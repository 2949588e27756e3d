#include "image_compare.hpp"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <sstream>
#include <vector>

#include "atelier/media/png.hpp"
#include "test_paths.hpp"

namespace atelier::test {

// Tolerances for golden images. The same Mesa/LLVM build reproduces the goldens exactly; other
// drivers (a newer llvmpipe, an NVIDIA GPU) differ in rasterisation rules, MSAA sample
// positions and float precision, which moves edge pixels a step and shading by a level or two.
// A real regression (wrong framing, lighting, texture, missing geometry) changes far more than
// 1.5% of pixels or shifts the mean by more than 2 levels.
constexpr double kMaxMeanDelta = 2.0;
constexpr double kMaxFractionOver = 0.015;

Image readPng(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), {});
  return decodeImage(bytes);
}

void writePng(const Image& image, const std::filesystem::path& file) {
  writeFileAtomic(file, encodePng(image, {9, true}));
}

ImageDifference compareImages(const Image& a, const Image& b) {
  ImageDifference d;
  if (a.width != b.width || a.height != b.height) {
    d.sizeMismatch = true;
    return d;
  }
  double sum = 0;
  size_t over = 0;
  const size_t pixels = static_cast<size_t>(a.width) * a.height;
  for (size_t i = 0; i < pixels; ++i) {
    int pixelMax = 0;
    for (int c = 0; c < 4; ++c) {
      const int delta = std::abs(a.rgba[i * 4 + c] - b.rgba[i * 4 + c]);
      pixelMax = std::max(pixelMax, delta);
      sum += delta;
    }
    d.maxDelta = std::max(d.maxDelta, pixelMax);
    over += pixelMax > 32;
  }
  d.meanDelta = sum / (pixels * 4.0);
  d.fractionOver = static_cast<double>(over) / pixels;
  return d;
}

std::string checkGolden(const Image& actual, const std::string& name) {
  const std::filesystem::path golden = goldenDir() / (name + ".png");
  const char* update = std::getenv("ATELIER_UPDATE_GOLDEN");
  if (update && std::string(update) == "1") {
    std::filesystem::create_directories(goldenDir());
    writePng(actual, golden);
    return "";
  }
  if (!std::filesystem::exists(golden))
    return "golden " + golden.string() +
           " is missing (run with ATELIER_UPDATE_GOLDEN=1, then review it)";
  const Image expected = readPng(golden);
  const ImageDifference d = compareImages(actual, expected);
  if (!d.sizeMismatch && d.meanDelta <= kMaxMeanDelta && d.fractionOver <= kMaxFractionOver)
    return "";
  const std::filesystem::path out = outputDir("golden");
  writePng(actual, out / (name + ".actual.png"));
  if (!d.sizeMismatch) {
    Image diff(actual.width, actual.height);
    for (size_t i = 0; i < actual.rgba.size(); i += 4) {
      int m = 0;
      for (int c = 0; c < 4; ++c)
        m = std::max(m, std::abs(actual.rgba[i + c] - expected.rgba[i + c]));
      diff.rgba[i] = static_cast<std::uint8_t>(std::min(255, m * 4));
      diff.rgba[i + 3] = 255;
    }
    writePng(diff, out / (name + ".diff.png"));
  }
  std::ostringstream msg;
  msg << "image differs from " << golden.string();
  if (d.sizeMismatch)
    msg << ": size " << actual.width << "x" << actual.height << " vs " << expected.width << "x"
        << expected.height;
  else
    msg << ": mean delta " << d.meanDelta << " (max " << kMaxMeanDelta << "), "
        << d.fractionOver * 100 << "% pixels over 32 (max " << kMaxFractionOver * 100
        << "%), max delta " << d.maxDelta;
  msg << "; actual and diff in " << out.string();
  return msg.str();
}

double luminance(const std::uint8_t* rgba) {
  return 0.2126 * rgba[0] + 0.7152 * rgba[1] + 0.0722 * rgba[2];
}

double luminanceAt(const Image& image, int x, int y) {
  return luminance(image.pixel(x, y));
}

glm::dvec2 sobelAt(const Image& image, int x, int y) {
  const auto l = [&](int dx, int dy) { return luminanceAt(image, x + dx, y + dy); };
  return {(l(1, -1) + 2 * l(1, 0) + l(1, 1)) - (l(-1, -1) + 2 * l(-1, 0) + l(-1, 1)),
          (l(-1, 1) + 2 * l(0, 1) + l(1, 1)) - (l(-1, -1) + 2 * l(0, -1) + l(1, -1))};
}

Image solidImage(int width, int height, std::array<std::uint8_t, 4> rgba) {
  Image img(width, height);
  for (std::size_t i = 0; i < img.rgba.size(); i += 4)
    std::copy(rgba.begin(), rgba.end(), img.rgba.begin() + static_cast<std::ptrdiff_t>(i));
  return img;
}

}  // namespace atelier::test
