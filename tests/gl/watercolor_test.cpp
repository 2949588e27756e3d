// Watercolor as a painter paints it, measured on generated spheres: the model's hue kept, the
// highlights left as paper, pigment pooling along a wash's edge, granulation in the paper's
// valleys, and grey surfaces painted rather than photographed. Each effect is measured against
// the same render with only that effect turned off.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numeric>

#include "atelier/core/scene.hpp"
#include "gl_test_environment.hpp"
#include "image_compare.hpp"
#include "test_paths.hpp"

namespace atelier::test {
namespace {

constexpr int kSize = 384;

std::shared_ptr<const Scene> sphereOf(glm::vec3 color) {
  Material m;
  m.baseColor = glm::vec4(color, 1.0f);
  return makeSphereScene(128, 256, m);
}

Image render(const Scene& scene, const std::string& style,
             const std::map<std::string, ParamInput>& params = {}, bool transparent = false) {
  RenderJob j;
  j.style = style;
  j.width = j.height = kSize;
  j.background.transparent = transparent;
  j.camera.fit = CameraSpec::Fit::kSphere;
  j.params = params;
  return sharedRenderer().render(scene, j).image;
}

void keep(const Image& img, const std::string& name) {
  writePng(img, outputDir("watercolor") / (name + ".png"));
}

// Hue in degrees and saturation (HSV) of a pixel.
std::pair<double, double> hueSat(const std::uint8_t* p) {
  const double r = p[0] / 255.0, g = p[1] / 255.0, b = p[2] / 255.0;
  const double hi = std::max({r, g, b}), lo = std::min({r, g, b}), d = hi - lo;
  if (d < 1e-6) return {0, 0};
  double h = hi == r ? std::fmod((g - b) / d, 6.0) : hi == g ? (b - r) / d + 2 : (r - g) / d + 4;
  h *= 60;
  if (h < 0) h += 360;
  return {h, d / hi};
}

// Pixels of the sphere (opaque in a transparent phong render) at least `inset` px from its
// silhouette, with their distance to the centre; the sphere is centred.
struct Px {
  int x, y;
  double radius;
};
std::vector<Px> spherePixels(const Image& mask, double& silhouette) {
  silhouette = 0;
  std::vector<Px> out;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x)
      if (mask.pixel(x, y)[3] > 127) {
        const double r = std::hypot(x + 0.5 - kSize / 2.0, y + 0.5 - kSize / 2.0);
        silhouette = std::max(silhouette, r);
        out.push_back({x, y, r});
      }
  return out;
}

TEST(Watercolor, KeepsTheModelsHueAndLeavesTheHighlightsAsPaper) {
  const auto scene = sphereOf({0.75f, 0.25f, 0.12f});  // a red-orange, linear
  const Image phong = render(*scene, "phong", {{"specular", 0.0}});
  const Image paint = render(*scene, "watercolor");
  keep(paint, "coloured");
  double sil = 0;
  const std::vector<Px> px = spherePixels(render(*scene, "phong", {}, true), sil);
  // Hue: over the lit, coloured pixels of both (the shadows take shade_color on purpose).
  double sx = 0, sy = 0, px_ = 0, py_ = 0;
  int n = 0;
  for (const Px& p : px) {
    const auto [hp, sp] = hueSat(phong.pixel(p.x, p.y));
    const auto [hw, sw] = hueSat(paint.pixel(p.x, p.y));
    if (luminance(phong.pixel(p.x, p.y)) < 110 || sp < 0.3 || sw < 0.3) continue;
    sx += std::cos(hw * M_PI / 180), sy += std::sin(hw * M_PI / 180);
    px_ += std::cos(hp * M_PI / 180), py_ += std::sin(hp * M_PI / 180);
    ++n;
  }
  ASSERT_GT(n, 5000);
  const double hueW = std::atan2(sy, sx) * 180 / M_PI, hueP = std::atan2(py_, px_) * 180 / M_PI;
  // A few degrees: the wash's dilution and the paper's warm colour shift it slightly.
  EXPECT_NEAR(hueW, hueP, 8.0) << "watercolor hue " << hueW << ", phong " << hueP;
  // Highlights: the lightest 1% of the phong lighting is bare paper in the watercolor (the
  // background's colour, within the paper's grain).
  std::vector<std::pair<double, const Px*>> byLight;
  for (const Px& p : px) byLight.emplace_back(luminance(phong.pixel(p.x, p.y)), &p);
  std::sort(byLight.rbegin(), byLight.rend());
  const std::uint8_t* bg = paint.pixel(4, 4);
  std::size_t paper = 0;
  const std::size_t top = byLight.size() / 100;
  for (std::size_t i = 0; i < top; ++i) {
    const std::uint8_t* q = paint.pixel(byLight[i].second->x, byLight[i].second->y);
    // Paper: its lightness (within the grain's 0.82-1 of the sheet) and no more colour than
    // the sheet itself (a thin tint of the wash at the soft border is allowed).
    paper +=
        std::abs(luminance(q) - luminance(bg)) < 20 && hueSat(q).second < hueSat(bg).second + 0.1;
  }
  EXPECT_GE(static_cast<double>(paper) / top, 0.7) << "the highlight is not paper";
}

TEST(Watercolor, PigmentPoolsAlongTheEdgeOfAWash) {
  const auto scene = sphereOf({0.3f, 0.45f, 0.7f});
  const Image with = render(*scene, "watercolor");
  const Image without = render(*scene, "watercolor", {{"edge_darkening", 0.0}});
  double sil = 0;
  const std::vector<Px> px = spherePixels(render(*scene, "phong", {}, true), sil);
  double ringWith = 0, ringWithout = 0, innerWith = 0, innerWithout = 0;
  int ring = 0, inner = 0;
  for (const Px& p : px) {
    const double depth = sil - p.radius;  // px inside the silhouette
    if (depth >= 1 && depth <= 4) {
      ringWith += luminance(with.pixel(p.x, p.y)),
          ringWithout += luminance(without.pixel(p.x, p.y));
      ++ring;
    } else if (depth >= 30) {
      innerWith += luminance(with.pixel(p.x, p.y)),
          innerWithout += luminance(without.pixel(p.x, p.y));
      ++inner;
    }
  }
  ASSERT_GT(ring, 1000);
  // The ring is measurably darker with the pooling, the inside of the wash hardly changes.
  EXPECT_LT(ringWith / ring, ringWithout / ring - 8) << "no darker ring along the edge";
  EXPECT_NEAR(innerWith / inner, innerWithout / inner, 3.0);
}

TEST(Watercolor, GranulationSettlesInThePapersValleys) {
  const auto scene = sphereOf({0.3f, 0.45f, 0.7f});
  // Everything that varies off but the paper: its height is the ratio of the sheet's grain.
  const std::map<std::string, ParamInput> flat = {
      {"turbulence", 0.0}, {"dispersion", 0.0}, {"wobble", 0.0},     {"bleed", 0.0},
      {"gaps", 0.0},       {"dry_brush", 0.0},  {"granulation", 0.0}};
  auto withGrain = flat;
  withGrain["granulation"] = 1.0;
  auto noPaper = flat;
  noPaper["paper"] = 0.0;
  const Image g0 = render(*scene, "watercolor", flat);
  const Image g1 = render(*scene, "watercolor", withGrain);
  const Image bare = render(*scene, "watercolor", noPaper);
  double sil = 0;
  const std::vector<Px> px = spherePixels(render(*scene, "phong", {}, true), sil);
  // Pixels binned by their unpapered brightness: granulation's darkening also depends on the
  // pigment's value (c^(1 + k(1 - paper))), so the paper's part is measured at one value.
  std::map<int, std::pair<std::vector<double>, std::vector<double>>> bins;
  double ms = 0;
  std::size_t count = 0;
  for (const Px& p : px) {
    if (sil - p.radius < 12) continue;
    const double b = luminance(bare.pixel(p.x, p.y)), a = luminance(g0.pixel(p.x, p.y));
    if (b < 20) continue;
    const double settled = (a - luminance(g1.pixel(p.x, p.y))) / std::max(a, 1.0);
    auto& [valley, darkening] = bins[static_cast<int>(b / 6)];
    valley.push_back(1.0 - a / b);  // low paper: the sheet darker
    darkening.push_back(settled);
    ms += settled;
    ++count;
  }
  ASSERT_GT(count, 10000u);
  ms /= count;
  double weighted = 0;
  std::size_t used = 0;
  for (const auto& [bin, vs] : bins) {
    const auto& [valley, darkening] = vs;
    if (valley.size() < 500) continue;
    const double mv = std::accumulate(valley.begin(), valley.end(), 0.0) / valley.size();
    const double md = std::accumulate(darkening.begin(), darkening.end(), 0.0) / darkening.size();
    double cov = 0, vv = 0, dd = 0;
    for (std::size_t i = 0; i < valley.size(); ++i) {
      cov += (valley[i] - mv) * (darkening[i] - md);
      vv += (valley[i] - mv) * (valley[i] - mv);
      dd += (darkening[i] - md) * (darkening[i] - md);
    }
    weighted += cov / std::sqrt(vv * dd) * valley.size();
    used += valley.size();
  }
  ASSERT_GT(used, 5000u);
  const double correlation = weighted / used;
  EXPECT_GT(ms, 0.01) << "granulation changed nothing";
  EXPECT_GT(correlation, 0.5) << "granulation is not where the paper is low";
}

TEST(Watercolor, GreySurfacesArePaintedNotPhotographed) {
  const auto scene = sphereOf({0.7f, 0.7f, 0.7f});
  const Image paint = render(*scene, "watercolor");
  const Image grey = render(*scene, "watercolor", {{"grey_palette", 0.0}});
  keep(paint, "grey");
  double sil = 0;
  const std::vector<Px> px = spherePixels(render(*scene, "phong", {}, true), sil);
  double sat = 0, satGrey = 0;
  for (const Px& p : px) {
    sat += hueSat(paint.pixel(p.x, p.y)).second;
    satGrey += hueSat(grey.pixel(p.x, p.y)).second;
  }
  // With the palette the wash has colour (raw sienna, shadows in shade_color); without it
  // only the paper's warmth and the shade colour tint the grey.
  EXPECT_GT(sat / px.size(), 0.2);
  EXPECT_GT(sat / px.size(), 1.5 * satGrey / px.size());
}

}  // namespace
}  // namespace atelier::test
