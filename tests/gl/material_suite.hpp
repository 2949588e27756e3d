#pragma once
// Shared by the material suite (material_*_test.cpp): generated glTF scenes rendered head-on,
// and the statistics their properties are stated in. Every test runs per style (the
// parameter); ATELIER_MATERIAL_DUMP=<dir> writes each render (.png) and its file (.gltf) there.
#include <gtest/gtest.h>

#include <functional>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include "atelier/core/image.hpp"
#include "atelier/core/render_job.hpp"
#include "gltf_writer.hpp"

namespace atelier::test {

// The styles every material property must hold in ("pbr" is the physically based one).
const std::vector<std::string>& materialStyles();

class MaterialTest : public ::testing::TestWithParam<std::string> {
 protected:
  const std::string& style() const { return GetParam(); }
  // 96x96, one sample, orthographic and head-on (azimuth 0, elevation 0, box fit with a 5%
  // margin: a unit quad at z = 0 covers the central 90% of the image), key light 40 degrees
  // right and 30 up from the view (off the mirror direction, so no highlight covers a flat
  // quad).
  RenderJob job() const;
  // Ambient light only, at `ambient` (cel's own "ambient" parameter too: cel takes no ambient
  // from the job).
  RenderJob ambientOnlyJob(double ambient) const;
  // Writes `file` as <name>.gltf in a per-process folder, imports and renders it with `j`.
  Image render(const GltfBuilder& file, const std::string& name, const RenderJob& j) const;
};

// INSTANTIATE for a MaterialTest suite over materialStyles(), named by style.
#define ATELIER_MATERIAL_STYLES(Suite)                      \
  INSTANTIATE_TEST_SUITE_P(                                 \
      Styles, Suite, ::testing::ValuesIn(materialStyles()), \
      [](const ::testing::TestParamInfo<std::string>& info) { return info.param; })

// Images for textures: `w` x `h` of one colour; left/right or top/bottom halves; an n x n
// checker of `a` and `b` (a at the top-left) in cells of `cell` texels; n stripes alternating
// `a` (leftmost or topmost) and `b`, `cell` texels wide, vertical or horizontal.
Image solidImage(glm::u8vec4 rgba, int w = 4, int h = 4);
Image halvesImage(glm::u8vec4 left, glm::u8vec4 right, int size = 16);
Image topBottomImage(glm::u8vec4 top, glm::u8vec4 bottom, int size = 16);
Image checkerImage(glm::u8vec4 a, glm::u8vec4 b, int n = 8, int cell = 8);
Image stripesImage(glm::u8vec4 a, glm::u8vec4 b, int n = 8, int cell = 8, bool horizontal = false);

// A pbrMetallicRoughness material: a dielectric (metallic 0, roughness 1) of `baseColor`
// unless `extra` says otherwise; `extra` is merged in (glTF defaults metallic to 1, which
// would make every test surface a metal).
nlohmann::json dielectric(glm::vec4 baseColor,
                          const nlohmann::json& extra = nlohmann::json::object());

// A part of the quad, in its UV fractions (0,0 top-left .. 1,1 bottom-right), as image pixels
// [x0, x1) x [y0, y1), for a quad covering the central 90% of the image.
struct Region {
  int x0, y0, x1, y1;
};
Region quadPart(const Image& image, double u0, double v0, double u1, double v1);
inline Region quadCentre(const Image& image) {
  return quadPart(image, 0.35, 0.35, 0.65, 0.65);
}

glm::dvec3 meanRgb(const Image& image, const Region& r);
double meanAlpha(const Image& image, const Region& r);
inline glm::dvec3 centreOf(const Image& image) {
  return meanRgb(image, quadCentre(image));
}
// The fraction of the region's pixels for which `test(rgba)` holds.
double fractionOf(const Image& image, const Region& r,
                  const std::function<bool(const std::uint8_t*)>& test);
// Mean luminance (sRGB levels, Rec. 709 weights) of each column of the region, left to right.
std::vector<double> columnLuminance(const Image& image, const Region& r);
// The same per row, top to bottom.
std::vector<double> rowLuminance(const Image& image, const Region& r);
double luminance(const glm::dvec3& c);
double standardDeviation(const std::vector<double>& values);
double correlation(const std::vector<double>& a, const std::vector<double>& b);
// The largest per-channel difference between two colours.
double maxChannelDifference(const glm::dvec3& a, const glm::dvec3& b);

// Clearly red / blue lit surfaces (sRGB levels): the named channel well above both
// others.
bool isRed(const std::uint8_t* p);
bool isBlue(const std::uint8_t* p);

// Text for failure messages: "(r, g, b)".
std::string show(const glm::dvec3& c);

}  // namespace atelier::test
