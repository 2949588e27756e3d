#include "material_suite.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <numeric>
#include <sstream>

#include "atelier/import/scene_import.hpp"
#include "gl_test_environment.hpp"
#include "image_compare.hpp"
#include "test_paths.hpp"

namespace atelier::test {

namespace fs = std::filesystem;

const std::vector<std::string>& materialStyles() {
  static const std::vector<std::string> styles = {"phong", "cel", "pbr"};
  return styles;
}

RenderJob MaterialTest::job() const {
  RenderJob j;
  j.style = style();
  j.width = j.height = 96;
  j.samples = 1;  // no edge blending: pixels are the surface's own colour
  j.camera.orthographic = true;
  j.camera.azimuth = 0;
  j.camera.elevation = 0;
  j.light.azimuth = 40;
  j.light.elevation = 30;
  return j;
}

RenderJob MaterialTest::ambientOnlyJob(double ambient) const {
  RenderJob j = job();
  j.light.intensity = 0;
  j.light.ambient = ambient;
  if (style() == "cel") j.params["ambient"] = ambient;
  return j;
}

Image MaterialTest::render(const GltfBuilder& file, const std::string& name,
                           const RenderJob& j) const {
  const fs::path path = file.write(processOutputDir("materials") / (name + ".gltf"));
  const auto scene = loadScene(path);
  Image image = sharedRenderer().render(*scene, j).image;
  sharedRenderer().forget(scene->id);
  if (const char* dump = std::getenv("ATELIER_MATERIAL_DUMP"); dump && *dump) {
    fs::create_directories(dump);
    writePng(image, fs::path(dump) / (name + "-" + style() + ".png"));
    fs::copy_file(path, fs::path(dump) / (name + ".gltf"), fs::copy_options::overwrite_existing);
  }
  return image;
}

namespace {

// A w x h image whose pixel (x, y) is colour(x, y).
template <typename Colour>
Image paintedImage(int w, int h, Colour colour) {
  Image image(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const glm::u8vec4 c = colour(x, y);
      std::copy(&c[0], &c[0] + 4, image.pixel(x, y));
    }
  return image;
}

}  // namespace

Image solidImage(glm::u8vec4 rgba, int w, int h) {
  return paintedImage(w, h, [&](int, int) { return rgba; });
}

Image halvesImage(glm::u8vec4 left, glm::u8vec4 right, int size) {
  return paintedImage(size, size, [&](int x, int) { return x < size / 2 ? left : right; });
}

Image topBottomImage(glm::u8vec4 top, glm::u8vec4 bottom, int size) {
  return paintedImage(size, size, [&](int, int y) { return y < size / 2 ? top : bottom; });
}

Image checkerImage(glm::u8vec4 a, glm::u8vec4 b, int n, int cell) {
  return paintedImage(n * cell, n * cell,
                      [&](int x, int y) { return (x / cell + y / cell) % 2 ? b : a; });
}

Image stripesImage(glm::u8vec4 a, glm::u8vec4 b, int n, int cell, bool horizontal) {
  return paintedImage(horizontal ? cell : n * cell, horizontal ? n * cell : cell,
                      [&](int x, int y) { return ((horizontal ? y : x) / cell) % 2 ? b : a; });
}

nlohmann::json dielectric(glm::vec4 baseColor, const nlohmann::json& extra) {
  nlohmann::json m = {{"pbrMetallicRoughness",
                       {{"baseColorFactor", {baseColor.r, baseColor.g, baseColor.b, baseColor.a}},
                        {"metallicFactor", 0.0},
                        {"roughnessFactor", 1.0}}}};
  m.merge_patch(extra);
  return m;
}

Region quadPart(const Image& image, double u0, double v0, double u1, double v1) {
  const auto px = [](double f, int side) {
    return static_cast<int>(std::lround((0.05 + 0.9 * f) * side));
  };
  return {px(u0, image.width), px(v0, image.height), px(u1, image.width), px(v1, image.height)};
}

glm::dvec3 meanRgb(const Image& image, const Region& r) {
  glm::dvec3 sum(0.0);
  for (int y = r.y0; y < r.y1; ++y)
    for (int x = r.x0; x < r.x1; ++x) {
      const std::uint8_t* p = image.pixel(x, y);
      sum += glm::dvec3(p[0], p[1], p[2]);
    }
  return sum / double(std::max(1, (r.x1 - r.x0) * (r.y1 - r.y0)));
}

double meanAlpha(const Image& image, const Region& r) {
  double sum = 0;
  for (int y = r.y0; y < r.y1; ++y)
    for (int x = r.x0; x < r.x1; ++x) sum += image.pixel(x, y)[3];
  return sum / std::max(1, (r.x1 - r.x0) * (r.y1 - r.y0));
}

double fractionOf(const Image& image, const Region& r,
                  const std::function<bool(const std::uint8_t*)>& test) {
  int hits = 0;
  for (int y = r.y0; y < r.y1; ++y)
    for (int x = r.x0; x < r.x1; ++x) hits += test(image.pixel(x, y));
  return double(hits) / std::max(1, (r.x1 - r.x0) * (r.y1 - r.y0));
}

double luminance(const glm::dvec3& c) {
  return 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b;
}

std::vector<double> columnLuminance(const Image& image, const Region& r) {
  std::vector<double> columns;
  for (int x = r.x0; x < r.x1; ++x)
    columns.push_back(luminance(meanRgb(image, {x, r.y0, x + 1, r.y1})));
  return columns;
}

std::vector<double> rowLuminance(const Image& image, const Region& r) {
  std::vector<double> rows;
  for (int y = r.y0; y < r.y1; ++y)
    rows.push_back(luminance(meanRgb(image, {r.x0, y, r.x1, y + 1})));
  return rows;
}

double standardDeviation(const std::vector<double>& v) {
  const double mean = std::accumulate(v.begin(), v.end(), 0.0) / std::max<size_t>(1, v.size());
  double sum = 0;
  for (double x : v) sum += (x - mean) * (x - mean);
  return std::sqrt(sum / std::max<size_t>(1, v.size()));
}

double correlation(const std::vector<double>& a, const std::vector<double>& b) {
  const size_t n = std::min(a.size(), b.size());
  const double ma = std::accumulate(a.begin(), a.begin() + n, 0.0) / n;
  const double mb = std::accumulate(b.begin(), b.begin() + n, 0.0) / n;
  double ab = 0, aa = 0, bb = 0;
  for (size_t i = 0; i < n; ++i) {
    ab += (a[i] - ma) * (b[i] - mb);
    aa += (a[i] - ma) * (a[i] - ma);
    bb += (b[i] - mb) * (b[i] - mb);
  }
  return aa > 0 && bb > 0 ? ab / std::sqrt(aa * bb) : 0.0;  // flat profiles: no correlation
}

double maxChannelDifference(const glm::dvec3& a, const glm::dvec3& b) {
  const glm::dvec3 d = glm::abs(a - b);
  return std::max({d.r, d.g, d.b});
}

// A lit primary is > 90 in its channel; 50 levels of margin keeps shading tints (cel's shadow
// colour) and a dielectric's white reflection from counting.
bool isRed(const std::uint8_t* p) {
  return p[0] > 90 && p[0] > p[1] + 50 && p[0] > p[2] + 50;
}
bool isBlue(const std::uint8_t* p) {
  return p[2] > 90 && p[2] > p[0] + 50 && p[2] > p[1] + 50;
}

std::string show(const glm::dvec3& c) {
  std::ostringstream s;
  s.precision(4);
  s << "(" << c.r << ", " << c.g << ", " << c.b << ")";
  return s.str();
}

}  // namespace atelier::test
