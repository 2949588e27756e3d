// Line ends, measured on a generated ridge whose crease fades out in the middle of the image:
// pencil strokes run on past where the crease ends (overshoot) and thin toward it (taper).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "atelier/core/scene.hpp"
#include "gl_test_environment.hpp"
#include "image_compare.hpp"
#include "test_paths.hpp"

namespace atelier::test {
namespace {

constexpr int kWidth = 480, kHeight = 360;

// A roof along x over z in [-0.5, 0.5]: y = s(x) (0.5 - |z|), the slope s falling from 1 at
// x = -1 to 0 at x = 1, each side its own vertices (a crease along z = 0). The sides meet at
// 90 degrees at the left and flat at the right: past about x = 0.07 the fold is under
// pencil's 50 degree crease angle, so the crease line ends there.
std::shared_ptr<const Scene> fadingRidge() {
  Mesh mesh;
  const int columns = 128;
  for (int side = 0; side < 2; ++side) {
    const float sign = side ? 1.0f : -1.0f;
    const auto base = static_cast<std::uint32_t>(mesh.vertices.size());
    for (int i = 0; i <= columns; ++i) {
      const float x = -1.0f + 2.0f * i / columns, s = (1.0f - x) / 2.0f;
      for (const float z : {0.0f, 0.5f}) {
        const glm::vec3 p(x, s * (0.5f - z), sign * z);
        // Normal of y = s(x) (0.5 - |z|): (-s'(x) (0.5 - |z|), 1, s sign).
        const glm::vec3 n = glm::normalize(glm::vec3(0.5f * (0.5f - z), 1.0f, s * sign));
        mesh.vertices.push_back({p, n, {0.0f, 0.0f}, glm::vec4(1.0f)});
      }
    }
    for (int i = 0; i < columns; ++i) {
      const std::uint32_t a = base + 2 * i, b = a + 1, c = a + 2, d = a + 3;
      if (side)
        mesh.indices.insert(mesh.indices.end(), {a, b, d, a, d, c});
      else
        mesh.indices.insert(mesh.indices.end(), {a, d, b, a, c, d});
    }
  }
  Material grey;
  grey.specularColor = glm::vec3(0.0f);
  return makeMeshScene("fading-ridge", std::move(mesh), grey,
                       {glm::dvec3(-1, 0, -0.5), glm::dvec3(1, 0.5, 0.5), glm::dvec3(0, 0.25, 0),
                        std::sqrt(1.0 + 0.0625 + 0.25)});
}

// The roof seen from above and in front, the crease across the middle, lit all over.
RenderJob ridgeJob(const std::string& style) {
  RenderJob j;
  j.style = style;
  j.width = kWidth;
  j.height = kHeight;
  j.camera.azimuth = 0;
  j.camera.elevation = 70;
  j.light.ambient = 1.0;
  return j;
}

// The render of `job`, kept to be looked at: build/test-output/line_ends/NAME.png.
Image kept(const RenderJob& job, const std::string& name) {
  Image img = sharedRenderer().render(*fadingRidge(), job).image;
  writePng(img, outputDir("line_ends") / (name + ".png"));
  return img;
}

// Pencil's lines only: one straight stroke, no hatching (lit all over: paper everywhere), no
// grain.
Image lines(double overshoot, double taper, const std::string& name) {
  RenderJob j = ridgeJob("pencil");
  j.params = {{"outline_strokes", 1.0},
              {"outline_wobble", 0.0},
              {"outline_pressure", 1.0},
              {"outline_width", 6.0},
              {"paper_light", 0.3},
              {"paper", 0.0},
              {"grain", 0.0},
              {"outline_overshoot", overshoot},
              {"outline_taper", taper}};
  return kept(j, name);
}

// The crease's ink in the middle band of rows (the roof's outline is far above and below):
// per column, how much darker than the surface (the band's median) summed over the band.
std::vector<double> creaseInk(const Image& img) {
  const int top = kHeight / 2 - 30, bottom = kHeight / 2 + 30;
  std::vector<double> values;
  for (int y = top; y < bottom; ++y)
    for (int x = 0; x < kWidth; ++x) values.push_back(luminanceAt(img, x, y));
  std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
  const double surface = values[values.size() / 2];
  std::vector<double> columns(kWidth, 0.0);
  for (int y = top; y < bottom; ++y)
    for (int x = 0; x < kWidth; ++x) columns[x] += std::max(0.0, surface - luminanceAt(img, x, y));
  return columns;
}

// The last column (from the left) whose band holds visible ink (a sixth of the line's ~370
// per column in full), before the roof's right outline (the last 60 columns).
double inkBetween(const std::vector<double>& columns, int from, int to) {
  double sum = 0;
  for (int x = from; x < to; ++x) sum += columns[x];
  return sum;
}

int lineEnd(const std::vector<double>& columns) {
  int end = -1;
  for (int x = 60; x < kWidth - 60; ++x)
    if (columns[x] > 60.0) end = x;
  return end;
}

TEST(LineEnds, PencilStrokesRunOnPastTheEndOfACrease) {
  const auto plain = creaseInk(lines(0, 0, "plain"));
  const auto over = creaseInk(lines(16, 0, "overshoot"));  // 16 px at 1080 rows: 5 px here
  const int plainEnd = lineEnd(plain), overEnd = lineEnd(over);
  ASSERT_GT(plainEnd, kWidth / 4) << "no crease line found in the middle band";
  ASSERT_LT(plainEnd, kWidth - 100) << "the crease does not end inside the roof";
  EXPECT_GE(overEnd - plainEnd, 3) << "the stroke does not run on past the crease's end";
  EXPECT_LE(overEnd - plainEnd, 9) << "it runs on farther than asked (5 px)";
  // Elsewhere the line is as it was: the run-on adds ink only near the end.
  EXPECT_NEAR(inkBetween(over, 80, plainEnd - 20) / inkBetween(plain, 80, plainEnd - 20), 1.0,
              0.05);
}

TEST(LineEnds, ALongRunOnOnALargeImageStaysWithinTheFramesPassTextures) {
  // The longest run-on on a large image: a frame has at most 8 pass textures (a first version
  // used one per pixel of run-on and failed here).
  RenderJob j;
  j.style = "pencil";
  j.width = 1536;
  j.height = 1152;
  j.params = {{"outline_overshoot", 16.0}};
  EXPECT_NO_THROW(sharedRenderer().render(*fadingRidge(), j));
}

TEST(LineEnds, PencilStrokesThinTowardTheirEnds) {
  const auto full = creaseInk(lines(0, 0, "full-width"));
  const auto tapered = creaseInk(lines(0, 1, "tapered"));
  const int end = lineEnd(full);
  ASSERT_GT(end, kWidth / 4);
  // Ink of the last 6 columns against 6 columns well back along the line (the taper starts four
  // widths, ~8 px here, from the end).
  const double fullTip = inkBetween(full, end - 6, end);
  const double fullBody = inkBetween(full, end - 46, end - 40);
  const double taperTip = inkBetween(tapered, end - 6, end);
  const double taperBody = inkBetween(tapered, end - 46, end - 40);
  EXPECT_NEAR(taperBody / fullBody, 1.0, 0.1) << "the taper thinned the line far from its end";
  EXPECT_LT(taperTip / taperBody, 0.8 * fullTip / fullBody) << "the tip is not thinner";
}

TEST(LineEnds, CelLinesTaperWhenAsked) {
  const auto render = [](double taper, const std::string& name) {
    RenderJob j = ridgeJob("cel");
    // Flat white (one band, no highlight or rim): only the lines are ink.
    j.params = {{"bands", std::vector<double>{1.0}},
                {"band_edges", std::vector<double>{}},
                {"specular", std::string("none")},
                {"rim", 0.0},
                {"line_mode", std::string("color")},
                {"line_width", 6.0},
                {"crease_angle", 50.0},
                {"line_crease_weight", 1.0},
                {"line_taper", taper}};
    return creaseInk(kept(j, name));
  };
  const auto full = render(0, "cel-full"), tapered = render(1, "cel-tapered");
  const int end = lineEnd(full);
  ASSERT_GT(end, kWidth / 4);
  ASSERT_LT(end, kWidth - 100);
  EXPECT_NEAR(inkBetween(tapered, end - 46, end - 40) / inkBetween(full, end - 46, end - 40), 1.0,
              0.1);
  EXPECT_LT(inkBetween(tapered, end - 6, end), 0.8 * inkBetween(full, end - 6, end))
      << "the tip is not thinner";
}

}  // namespace
}  // namespace atelier::test
