// Pencil as an artist draws it, measured on generated shapes: tone follows the light (paper in
// the lights, dense in the darks, monotonic in between), cross-hatching only in the darks, and
// strokes that follow the form of a cylinder. The lighting of each pixel comes from a phong
// render of the same view (no specular): its luminance rises with N.L.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

#include "atelier/core/scene.hpp"
#include "gl_test_environment.hpp"
#include "image_compare.hpp"
#include "test_paths.hpp"

namespace atelier::test {
namespace {

constexpr int kSize = 384;

std::shared_ptr<const Scene> greySphere() {
  Material grey;
  grey.specularColor = glm::vec3(0.0f);
  return makeSphereScene(128, 256, grey);
}

// An open cylinder of radius 0.5 and length 2 along `axis` (x or y), smooth normals.
std::shared_ptr<const Scene> cylinder(char axis) {
  Mesh mesh;
  const int segments = 256, rows = 32;
  for (int r = 0; r <= rows; ++r)
    for (int s = 0; s <= segments; ++s) {
      const double phi = 2 * M_PI * s / segments, along = -1.0 + 2.0 * r / rows;
      glm::vec3 n(std::cos(phi), 0.0f, std::sin(phi)), p = n * 0.5f;
      p.y = static_cast<float>(along);
      if (axis == 'x') {
        n = glm::vec3(0.0f, n.x, n.z);
        p = glm::vec3(p.y, p.x, p.z);
      }
      mesh.vertices.push_back({p, n, {0.0f, 0.0f}, glm::vec4(1.0f)});
    }
  for (int r = 0; r < rows; ++r)
    for (int s = 0; s < segments; ++s) {
      const auto at = [&](int rr, int ss) {
        return static_cast<std::uint32_t>(rr * (segments + 1) + ss);
      };
      mesh.indices.insert(mesh.indices.end(), {at(r, s), at(r + 1, s), at(r + 1, s + 1), at(r, s),
                                               at(r + 1, s + 1), at(r, s + 1)});
    }
  Material grey;
  grey.specularColor = glm::vec3(0.0f);
  const glm::dvec3 half = axis == 'x' ? glm::dvec3(1.0, 0.5, 0.5) : glm::dvec3(0.5, 1.0, 0.5);
  return makeMeshScene("cylinder", std::move(mesh), grey,
                       {-half, half, glm::dvec3(0.0), std::sqrt(1.25)});
}

RenderJob job(const std::string& style, bool transparent = false) {
  RenderJob j;
  j.style = style;
  j.width = j.height = kSize;
  j.background.transparent = transparent;
  j.camera.fit = CameraSpec::Fit::kSphere;
  if (style == "pencil") j.params["outline_strokes"] = 0.0;  // tone only
  if (style == "phong") j.params["specular"] = 0.0;
  return j;
}

// Kept to be looked at: build/test-output/pencil_tone/NAME.png.
Image kept(Image img, const std::string& name) {
  writePng(img, outputDir("pencil_tone") / (name + ".png"));
  return img;
}

// The model's pixels (opaque in a transparent render, away from the silhouette's 2 px) with
// their lighting (phong luminance) and pencil luminance, lightest first.
struct Toned {
  int x, y;
  double light, pencil;
};
std::vector<Toned> toned(const Scene& scene, const Image& pencil) {
  const Image mask = sharedRenderer().render(scene, job("phong", true)).image;
  const Image phong = sharedRenderer().render(scene, job("phong")).image;
  std::vector<Toned> out;
  for (int y = 2; y < kSize - 2; ++y)
    for (int x = 2; x < kSize - 2; ++x) {
      bool inside = true;
      for (int d = -2; d <= 2 && inside; ++d)
        inside = mask.pixel(x + d, y)[3] == 255 && mask.pixel(x, y + d)[3] == 255;
      if (inside) out.push_back({x, y, luminanceAt(phong, x, y), luminanceAt(pencil, x, y)});
    }
  std::sort(out.begin(), out.end(),
            [](const Toned& a, const Toned& b) { return a.light > b.light; });
  return out;
}

// Dominant orientations of the strokes among `pixels`: a histogram of gradient angles (mod 180,
// weighted by squared magnitude, 10-degree bins) of the pencil image. Returns the bins' weights.
std::array<double, 18> orientations(const Image& img, const std::vector<Toned>& pixels) {
  std::array<double, 18> bins{};
  for (const Toned& t : pixels) {
    const glm::dvec2 g = sobelAt(img, t.x, t.y);
    double angle = std::atan2(g.y, g.x) * 180 / M_PI;
    if (angle < 0) angle += 180;
    bins[static_cast<std::size_t>(angle / 10) % 18] += glm::dot(g, g);
  }
  return bins;
}

// The two strongest peaks (local maxima of the circular histogram): their angles and weights.
struct Peaks {
  double first = 0, second = 0;  // degrees
  double firstWeight = 0, secondWeight = 0;
};
Peaks peaks(const std::array<double, 18>& raw) {
  std::array<double, 18> h{};
  for (int i = 0; i < 18; ++i)  // smoothed over neighbours: a peak may straddle two bins
    h[i] = 0.25 * raw[(i + 17) % 18] + 0.5 * raw[i] + 0.25 * raw[(i + 1) % 18];
  std::vector<std::pair<double, int>> maxima;
  for (int i = 0; i < 18; ++i)
    if (h[i] >= h[(i + 17) % 18] && h[i] > h[(i + 1) % 18]) maxima.emplace_back(h[i], i);
  std::sort(maxima.rbegin(), maxima.rend());
  Peaks p;
  if (!maxima.empty()) p = {maxima[0].second * 10.0 + 5, 0, maxima[0].first, 0};
  if (maxima.size() > 1) {
    p.second = maxima[1].second * 10.0 + 5;
    p.secondWeight = maxima[1].first;
  }
  return p;
}

double angularDistance(double a, double b) {
  const double d = std::fmod(std::abs(a - b), 180.0);
  return std::min(d, 180.0 - d);
}

TEST(PencilTone, PaperInTheLightsDenseInTheDarksMonotonicBetween) {
  const auto scene = greySphere();
  const Image pencil = kept(sharedRenderer().render(*scene, job("pencil")).image, "sphere");
  const std::vector<Toned> px = toned(*scene, pencil);
  ASSERT_GT(px.size(), 20000u);
  const std::size_t fifth = px.size() / 5;
  // Paper: no graphite on it, only the sheet's grain (its darkest is 0.88 of white: 224).
  std::size_t paper = 0;
  for (std::size_t i = 0; i < fifth; ++i) paper += px[i].pencil >= 222;
  const double paperFraction = static_cast<double>(paper) / fifth;
  EXPECT_GE(paperFraction, 0.8) << "the lightest fifth should be left as paper";
  const auto mean = [&](std::size_t from, std::size_t to) {
    double s = 0;
    for (std::size_t i = from; i < to; ++i) s += px[i].pencil;
    return s / (to - from);
  };
  const double lightest = mean(0, fifth), darkest = mean(px.size() - fifth, px.size());
  // Clearly darker: more than a third of the way from paper to the darkest graphite (46).
  EXPECT_LT(darkest, lightest - 60) << "lightest fifth " << lightest << ", darkest " << darkest;
  // Monotonic across deciles of the lighting (2 levels of slack for the strokes' randomness).
  double previous = 256;
  for (int d = 0; d < 10; ++d) {
    const double m = mean(px.size() * d / 10, px.size() * (d + 1) / 10);
    EXPECT_LE(m, previous + 2) << "decile " << d << " is lighter than the one before";
    previous = m;
  }
}

TEST(PencilTone, CrossHatchingOnlyInTheDarks) {
  const auto scene = greySphere();
  const Image pencil = sharedRenderer().render(*scene, job("pencil")).image;
  const std::vector<Toned> px = toned(*scene, pencil);
  const std::size_t n = px.size();
  // The darkest fifth: two stroke directions at a clear angle.
  const Peaks dark = peaks(orientations(pencil, {px.end() - n / 5, px.end()}));
  EXPECT_GT(dark.secondWeight, 0.3 * dark.firstWeight)
      << "one stroke direction in the darks (peaks at " << dark.first << " and " << dark.second
      << ")";
  EXPECT_GE(angularDistance(dark.first, dark.second), 40.0);
  // Light to middle tones (the second and third fifths, where there are strokes): one
  // direction.
  const Peaks light = peaks(orientations(pencil, {px.begin() + n / 5, px.begin() + 3 * n / 5}));
  EXPECT_LT(light.secondWeight, 0.3 * light.firstWeight)
      << "crossing strokes in the lights (peaks at " << light.first << " and " << light.second
      << ")";
}

TEST(PencilTone, StrokesFollowACylindersForm) {
  for (const char axis : {'y', 'x'}) {
    const auto scene = cylinder(axis);
    const Image pencil =
        kept(sharedRenderer().render(*scene, job("pencil")).image, std::string("cylinder-") + axis);
    std::vector<Toned> px = toned(*scene, pencil);
    // Where there are strokes but not yet many crossing ones: the third and fourth fifths
    // from the light (the lighter ones are mostly paper, whose grain has no direction), in
    // four bands along the axis; each band's dominant direction must be the same, along the
    // axis or across it.
    px = {px.begin() + 2 * px.size() / 5, px.begin() + 4 * px.size() / 5};
    std::vector<double> directions;
    for (int band = 0; band < 4; ++band) {
      std::vector<Toned> in;
      for (const Toned& t : px) {
        // The middle 70% of the image along the axis: the ends show the open rims.
        const int along = (axis == 'y' ? t.y : t.x) - kSize * 15 / 100;
        if (along >= 0 && along * 4 / (kSize * 70 / 100) == band) in.push_back(t);
      }
      if (in.size() < 500) continue;
      directions.push_back(peaks(orientations(pencil, in)).first);
    }
    ASSERT_GE(directions.size(), 3u) << axis;
    const std::string all = ::testing::PrintToString(directions);
    const double axisAngle = axis == 'y' ? 90.0 : 0.0;  // the axis's direction on screen
    for (double gradient : directions) {
      const double stroke = std::fmod(gradient + 90.0, 180.0);  // strokes run across gradients
      const double off =
          std::min(angularDistance(stroke, axisAngle), angularDistance(stroke, axisAngle + 90.0));
      EXPECT_LE(off, 15.0) << "cylinder along " << axis << ": strokes at " << stroke
                           << " degrees, neither along nor across the axis";
      EXPECT_LE(angularDistance(gradient, directions[0]), 15.0)
          << "cylinder along " << axis << ": the strokes turn from band to band (gradients " << all
          << ")";
    }
  }
}

}  // namespace
}  // namespace atelier::test
