// Properties every driver must reproduce for the styles: band levels, greyscale pencil, paper
// grain, dark outlines, seeds and transparency.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "atelier/core/styles.hpp"
#include "atelier/media/png.hpp"
#include "gl_test_environment.hpp"
#include "image_compare.hpp"
#include "style.hpp"
#include "test_paths.hpp"

namespace atelier::test {
namespace {

// A finely tessellated, uniformly grey sphere (albedo 0.8, no specular, no texture).
const Scene& sphere() {
  static const std::shared_ptr<const Scene> scene = [] {
    Material grey;
    grey.specularColor = glm::vec3(0.0f);
    return makeSphereScene(96, 192, grey);
  }();
  return *scene;
}

RenderJob job(const std::string& style, int size, int samples = 4, bool transparent = false) {
  RenderJob j;
  j.style = style;
  j.width = j.height = size;
  j.samples = samples;
  j.background.transparent = transparent;
  return j;
}

Image renderSphere(const RenderJob& j) {
  return sharedRenderer().render(sphere(), j).image;
}

TEST(CelThesis3, UniformSphereShowsExactlyFourShadeLevels) {
  // One sample per pixel: no anti-aliased pixels; lines and band 0 are both black.
  const Image img = renderSphere(job("cel-thesis-3", 256, 1));
  std::map<int, size_t> histogram;
  size_t object = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const std::uint8_t* p = img.pixel(x, y);
      if (p[0] == 255 && p[1] == 255 && p[2] == 255) continue;  // background
      ++object;
      ++histogram[p[0]];
      ASSERT_EQ(p[0], p[1]);
      ASSERT_EQ(p[1], p[2]);
    }
  std::vector<int> levels;
  for (auto [value, count] : histogram)
    if (count > object / 200) levels.push_back(value);  // ignore stray pixels (<0.5%)
  ASSERT_EQ(levels.size(), 4u) << "levels found: " << ::testing::PrintToString(levels);
  EXPECT_EQ(levels[0], 0);  // band 0 (and the outline)
  // 0.8 x {0.35, 0.7, 1} in sRGB: 146, 197, 231 (+-2 for driver rounding).
  EXPECT_NEAR(levels[1], 146, 2);
  EXPECT_NEAR(levels[2], 197, 2);
  EXPECT_NEAR(levels[3], 231, 2);
}

TEST(Pencil, IsGreyscaleAndNeverBlack) {
  for (const std::string style : {"pencil", "pencil-thesis", "pencil-crosshatch"}) {
    const Image img = renderSphere(job(style, 192));
    int darkest = 255;
    for (size_t i = 0; i < img.rgba.size(); i += 4) {
      const int r = img.rgba[i], g = img.rgba[i + 1], b = img.rgba[i + 2];
      ASSERT_LE(std::abs(r - g), 1) << style;
      ASSERT_LE(std::abs(g - b), 1) << style;
      darkest = std::min(darkest, r);
    }
    EXPECT_GT(darkest, 25) << style << ": pencil reached black";
    EXPECT_LT(darkest, 140) << style << ": no dark graphite at all";
  }
}

double patchStdDev(const Image& img, int x0, int y0, int size) {
  double sum = 0, sq = 0;
  for (int y = y0; y < y0 + size; ++y)
    for (int x = x0; x < x0 + size; ++x) {
      const std::uint8_t* p = img.pixel(x, y);
      const double l = 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2];
      sum += l;
      sq += l * l;
    }
  const double n = size * size;
  return std::sqrt(std::max(0.0, sq / n - (sum / n) * (sum / n)));
}

TEST(Watercolor, NoPureBlackAndPaperGrainInFlatAreas) {
  for (const std::string style : {"watercolor", "watercolor-thesis"}) {
    const Image img = renderSphere(job(style, 192));
    for (size_t i = 0; i < img.rgba.size(); i += 4)
      ASSERT_GT(std::max({img.rgba[i], img.rgba[i + 1], img.rgba[i + 2]}), 8)
          << style << ": pure black";
    // The empty corner is flat paper: its grain must show (a plain render's corner is 0).
    EXPECT_GT(patchStdDev(img, 2, 2, 24), 1.0) << style;
  }
  EXPECT_LT(patchStdDev(renderSphere(job("phong", 192)), 2, 2, 24), 0.01);
}

TEST(Outlines, SilhouetteRingIsDarkerThanJustInside) {
  for (const std::string style : {"cel", "cel-comic", "gooch"}) {
    const Image img = renderSphere(job(style, 200, 4, true));
    // Distance (in pixels, up to 8) from each covered pixel to the nearest empty one.
    double ring = 0, inside = 0;
    int ringCount = 0, insideCount = 0;
    for (int y = 8; y < img.height - 8; ++y)
      for (int x = 8; x < img.width - 8; ++x) {
        if (img.pixel(x, y)[3] < 255) continue;
        double d = 99;
        for (int dy = -8; dy <= 8; ++dy)
          for (int dx = -8; dx <= 8; ++dx)
            if (img.pixel(x + dx, y + dy)[3] == 0) d = std::min(d, std::hypot(dx, dy));
        const std::uint8_t* p = img.pixel(x, y);
        const double l = 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2];
        if (d <= 1.5) ring += l, ++ringCount;
        if (d >= 5 && d <= 7) inside += l, ++insideCount;
      }
    ASSERT_GT(ringCount, 100) << style;
    ASSERT_GT(insideCount, 100) << style;
    EXPECT_LT(ring / ringCount, 0.6 * inside / insideCount) << style;
  }
}

// Lines never break into dashes, even on the web client's 224x168 previews: along every one
// of 720 rays from the sphere's centre, a line pixel at its silhouette is clearly darker (by
// `contrast`) than the surface 5 px inside. cel's lines are a darker shade of the region they
// border (0.35 of it), pencil's graphite is lighter on the lit side.
TEST(Lines, ASilhouetteStaysContinuousAt224x168) {
  for (const auto& [style, contrast] :
       {std::pair<std::string, double>{"cel", 0.7}, {"pencil", 0.85}}) {
    RenderJob j = job(style, 0);
    j.width = 224;
    j.height = 168;
    const Image img = renderSphere(j);
    j.background.transparent = true;
    const Image mask = renderSphere(j);
    // The darkest pixel within `reach` of the ray's point: a ray may slip between two line
    // pixels that touch only at a corner, and the line is continuous there.
    const auto lumAt = [&](double t, double th, int reach) {
      const int x0 = static_cast<int>(112 + t * std::cos(th)),
                y0 = static_cast<int>(84 + t * std::sin(th));
      double lowest = 255.0;
      for (int y = y0 - reach; y <= y0 + reach; ++y)
        for (int x = x0 - reach; x <= x0 + reach; ++x)
          if (x >= 0 && y >= 0 && x < 224 && y < 168) {
            const std::uint8_t* p = img.pixel(x, y);
            lowest = std::min(lowest, 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2]);
          }
      return lowest;
    };
    int gaps = 0;
    for (int a = 0; a < 720; ++a) {
      const double th = a * M_PI / 360;
      double r = 0;  // the silhouette: the last covered pixel along the ray
      for (double t = 0; t < 84; t += 0.25) {
        const int x = static_cast<int>(112 + t * std::cos(th)),
                  y = static_cast<int>(84 + t * std::sin(th));
        if (x < 0 || y < 0 || x >= 224 || y >= 168) break;
        if (mask.pixel(x, y)[3] > 127) r = t;
      }
      double darkest = 255;
      for (double t = r - 3; t <= r + 1.5; t += 0.25) darkest = std::min(darkest, lumAt(t, th, 1));
      const double inside = lumAt(r - 5, th, 0);
      if (darkest > contrast * inside) {
        ++gaps;
        ADD_FAILURE() << style << ": a gap at " << a / 2.0 << " degrees (darkest " << darkest
                      << ", inside " << inside << ")";
      }
    }
    EXPECT_EQ(gaps, 0) << style << ": rays that cross no line at the silhouette";
    if (gaps > 0) writePng(img, outputDir("lines") / (style + "-224x168.png"));  // to look at
  }
}

// Line weight varies: creases (the crate's cube edges) are drawn thinner than at full weight,
// so fewer pixels are line, and silhouettes keep theirs. Lines in a fixed colour, counted as
// the pixels that are nearly black.
TEST(Lines, CreasesAreLighterThanSilhouettes) {
  const auto linePixels = [](double creaseWeight, double depthWeight) {
    RenderJob j;
    j.style = "cel";
    j.width = 640;
    j.height = 480;
    j.params = {{"line_mode", std::string("color")},
                {"line_width", 8.0},  // 3.6 px here: well above the 1 px minimum
                {"line_crease_weight", creaseWeight},
                {"line_depth_weight", depthWeight}};
    const Image img = renderSample("crate.gltf", j).image;
    std::size_t n = 0;
    for (std::size_t i = 0; i < img.rgba.size(); i += 4)
      n += img.rgba[i] < 40 && img.rgba[i + 1] < 40 && img.rgba[i + 2] < 40;
    return n;
  };
  const std::size_t full = linePixels(1.0, 1.0), light = linePixels(0.3, 1.0);
  EXPECT_LT(light, full * 0.9) << "crease weight changed no line";
  // The silhouette alone (creases at the minimum weight) still has lines all round it.
  EXPECT_GT(light, full * 0.3);
}

TEST(Seeds, SameJobSameBytesDifferentSeedDifferentBytes) {
  for (const std::string style : {"pencil", "watercolor"}) {
    RenderJob j = job(style, 128);
    const auto a = encodePng(renderSphere(j));
    const auto b = encodePng(renderSphere(j));
    EXPECT_EQ(a, b) << style;
    j.seed = 2;
    EXPECT_NE(encodePng(renderSphere(j)), a) << style;
  }
}

TEST(Transparency, EveryStyleLeavesTheBackgroundEmpty) {
  for (const std::string& name : styleAndPresetNames()) {
    const Image img = renderSphere(job(name, 96, 4, true));
    EXPECT_EQ(img.pixel(1, 1)[3], 0) << name;
    // pbr-product's ground shadow lies under the model on purpose, transparent background or
    // not (a product shot keeps its shadow when composited): it must be there, and faint.
    if (name == "pbr-product")
      EXPECT_GT(img.pixel(94, 94)[3], 0) << name;
    else
      EXPECT_EQ(img.pixel(94, 94)[3], 0) << name;
    EXPECT_EQ(img.pixel(48, 48)[3], 255) << name;
  }
}

}  // namespace
}  // namespace atelier::test

namespace atelier::test {
namespace {

// The GL-free catalogue (atelier_core) and the GL styles (style_registry.cpp) list the same
// techniques: a style registered on one side only would be unknown or unrenderable.
TEST(StyleRegistry, EveryCatalogueStyleHasItsRendererAndNoOther) {
  ASSERT_EQ(registeredStyles().size(), styleCatalogue().size());
  for (const StyleInfo& info : styleCatalogue()) {
    const Style* style = findStyle(info.name);
    ASSERT_NE(style, nullptr) << info.name << " has no GL style";
    EXPECT_EQ(style->info().params.size(), info.params.size()) << info.name;
  }
}

}  // namespace
}  // namespace atelier::test
