// Golden images: each render is compared with tests/golden/<name>.png (reviewed by eye).
#include <gtest/gtest.h>

#include "atelier/core/styles.hpp"
#include "gl_test_environment.hpp"
#include "image_compare.hpp"

namespace atelier::test {
namespace {

struct GoldenCase {
  std::string name;
  std::string model;
  RenderJob job;
};

// Test names and failure messages show the case's name, not its bytes.
void PrintTo(const GoldenCase& c, std::ostream* os) {
  *os << c.name;
}

RenderJob job(int w, int h, double azimuth, double elevation) {
  RenderJob j;
  j.width = w;
  j.height = h;
  j.camera.azimuth = azimuth;
  j.camera.elevation = elevation;
  // The reviewed images were framed on the bounding sphere; the box fit has its own tests.
  j.camera.fit = CameraSpec::Fit::kSphere;
  return j;
}

std::vector<GoldenCase> cases() {
  std::vector<GoldenCase> c;
  c.push_back({"phong_knot", "knot.obj", job(320, 240, 30, 20)});
  c.push_back({"phong_gear", "gear.obj", job(320, 240, 35, 25)});
  c.push_back({"phong_crate", "crate.gltf", job(320, 240, 30, 20)});
  GoldenCase ortho{"phong_gear_ortho_side", "gear.obj", job(240, 320, 90, 10)};
  ortho.job.camera.orthographic = true;
  c.push_back(ortho);
  GoldenCase transparent{"phong_knot_transparent", "knot.obj", job(256, 256, -40, 50)};
  transparent.job.background.transparent = true;
  transparent.job.light.azimuth = 30;
  c.push_back(transparent);
  return c;
}

class Golden : public ::testing::TestWithParam<GoldenCase> {};

TEST_P(Golden, MatchesReviewedImage) {
  const GoldenCase& g = GetParam();
  const RenderResult r = renderSample(g.model, g.job);
  const std::string problem = checkGolden(r.image, g.name);
  EXPECT_TRUE(problem.empty()) << problem;
}

INSTANTIATE_TEST_SUITE_P(Phong, Golden, ::testing::ValuesIn(cases()),
                         [](const auto& info) { return info.param.name; });

// Every style and preset on an untextured organic model and a textured hard one.
std::vector<GoldenCase> styleCases() {
  std::vector<GoldenCase> c;
  for (const std::string& name : styleAndPresetNames())
    for (const char* model : {"knot.obj", "crate.gltf"}) {
      GoldenCase g{
          "style_" + name + "_" + std::string(model).substr(0, std::string(model).find('.')), model,
          job(192, 144, 30, 20)};
      g.job.style = name;
      for (char& ch : g.name)
        if (ch == '-') ch = '_';
      c.push_back(g);
    }
  return c;
}

INSTANTIATE_TEST_SUITE_P(Styles, Golden, ::testing::ValuesIn(styleCases()),
                         [](const auto& info) { return info.param.name; });

}  // namespace
}  // namespace atelier::test
