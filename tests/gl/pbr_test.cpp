// The pbr style's physics: energy in a uniform environment, roughness, metals, Fresnel.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "atelier/core/scene.hpp"
#include "gl_test_environment.hpp"
#include "image_compare.hpp"

namespace atelier::test {
namespace {

std::shared_ptr<const Scene> sphere(const Material& m) {
  return makeSphereScene(64, 128, m);
}

// A head-on orthographic view of the unit sphere, no key light and no ambient fill: only the
// environment lights it; no tone mapping, no exposure change, so pixel values are radiance.
RenderJob pbrJob(const std::string& environment, int size = 96) {
  RenderJob j;
  j.style = "pbr";
  j.width = j.height = size;
  j.samples = 1;
  j.background.transparent = true;
  j.camera.azimuth = 0;
  j.camera.elevation = 0;
  j.camera.orthographic = true;
  j.light.intensity = 0;
  j.light.ambient = 0;
  j.params["environment"] = environment;
  j.params["environment_intensity"] = 1.0;
  j.params["exposure"] = 0.0;
  j.params["tone_mapping"] = std::string("none");
  return j;
}

// Pixels of the sphere's disc within `fromR`..`toR` of its radius (the image centre is the
// sphere's centre in this view).
std::vector<const std::uint8_t*> ring(const Image& img, double fromR, double toR) {
  std::vector<const std::uint8_t*> out;
  double radius = 0;  // the disc's radius in pixels: the widest covered row
  for (int x = 0; x < img.width; ++x)
    if (img.pixel(x, img.height / 2)[3] == 255)
      radius = std::max(radius, std::abs(x + 0.5 - img.width / 2.0));
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const double r = std::hypot(x + 0.5 - img.width / 2.0, y + 0.5 - img.height / 2.0) / radius;
      if (r >= fromR && r < toR && img.pixel(x, y)[3] == 255) out.push_back(img.pixel(x, y));
    }
  return out;
}

// White furnace: a grey, fully rough dielectric in a uniform white environment reflects the
// same everywhere, the centre as the rim: energy neither lost nor gained at grazing angles
// (the multiple-scattering term). A few levels of spread: the Fresnel of a 4% dielectric
// still shifts the diffuse/specular split, ~0.52 to ~0.55 in linear, 5 sRGB levels.
TEST(Pbr, WhiteFurnaceGreyRoughDielectricIsUniform) {
  Material grey;
  grey.baseColor = glm::vec4(0.5f, 0.5f, 0.5f, 1.0f);
  grey.roughness = 1.0f;
  const Image img = sharedRenderer().render(*sphere(grey), pbrJob("white")).image;
  double lo = 255, hi = 0;
  for (const std::uint8_t* p : ring(img, 0.0, 0.9)) {
    lo = std::min(lo, luminance(p));
    hi = std::max(hi, luminance(p));
  }
  EXPECT_LT(hi - lo, 7.0) << "from " << lo << " to " << hi;
  EXPECT_GT(lo, 170.0);  // 0.5 linear is 188 sRGB: the light is kept, not lost
}

// A white furnace with a white metal: every direction reflects all of the white, so the
// sphere is white everywhere (within 4 levels), rough or smooth.
TEST(Pbr, WhiteFurnaceWhiteMetalReflectsEverything) {
  for (float roughness : {0.1f, 0.5f, 1.0f}) {
    Material metal;
    metal.baseColor = glm::vec4(1.0f);
    metal.metallic = 1.0f;
    metal.roughness = roughness;
    const Image img = sharedRenderer().render(*sphere(metal), pbrJob("white")).image;
    for (const std::uint8_t* p : ring(img, 0.0, 0.9))
      ASSERT_GT(luminance(p), 250.0) << "roughness " << roughness;
  }
}

// The key light's highlight on a dielectric widens as roughness grows: the area above half
// the peak grows monotonically over a sweep.
TEST(Pbr, HighlightWidensWithRoughness) {
  double previous = 0;
  for (float roughness : {0.15f, 0.3f, 0.5f, 0.7f}) {
    Material m;
    m.baseColor = glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);  // black: only the highlight shows
    m.roughness = roughness;
    RenderJob j = pbrJob("white");
    j.params["environment_intensity"] = 0.0;
    j.light.intensity = 3.0;
    j.light.azimuth = 0;
    j.light.elevation = 0;
    const Image img = sharedRenderer().render(*sphere(m), j).image;
    const auto disc = ring(img, 0.0, 1.0);
    double peak = 0;
    for (const std::uint8_t* p : disc) peak = std::max(peak, luminance(p));
    double area = 0;
    for (const std::uint8_t* p : disc) area += luminance(p) > peak / 2 ? 1 : 0;
    EXPECT_GT(area, previous * 1.2) << "roughness " << roughness;  // 20%: clearly wider
    previous = area;
  }
}

// A smooth metal takes the environment's colour times its own: gold in white is gold, a
// white metal in the studio is as grey/white as the studio (no tint of its own).
TEST(Pbr, MetalReflectsTheEnvironmentInItsColour) {
  Material gold;
  gold.baseColor = glm::vec4(1.0f, 0.78f, 0.34f, 1.0f);
  gold.metallic = 1.0f;
  gold.roughness = 0.2f;
  const Image img = sharedRenderer().render(*sphere(gold), pbrJob("white")).image;
  const std::uint8_t* c = img.pixel(img.width / 2, img.height / 2);
  EXPECT_GT(c[0], c[1] + 10);
  EXPECT_GT(c[1], c[2] + 30);
  Material chrome = gold;
  chrome.baseColor = glm::vec4(1.0f);
  const Image studio = sharedRenderer().render(*sphere(chrome), pbrJob("studio")).image;
  double spread = 0;
  for (const std::uint8_t* p : ring(studio, 0.0, 0.8))
    spread = std::max({spread, std::abs(p[0] - p[1] + 0.0), std::abs(p[1] - p[2] + 0.0)});
  EXPECT_LT(spread, 12.0) << "the studio is neutral grey: a white metal stays untinted";
}

// Fresnel: a black smooth dielectric in a uniform environment reflects ~4% head on and far
// more at grazing angles, so its rim is clearly brighter than its centre.
TEST(Pbr, FresnelBrightensGrazingAngles) {
  Material black;
  black.baseColor = glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
  black.roughness = 0.1f;
  const Image img = sharedRenderer().render(*sphere(black), pbrJob("white")).image;
  double centre = 0, rim = 0;
  const auto inner = ring(img, 0.0, 0.3), outer = ring(img, 0.9, 0.97);
  for (const std::uint8_t* p : inner) centre += luminance(p) / inner.size();
  for (const std::uint8_t* p : outer) rim += luminance(p) / outer.size();
  EXPECT_GT(rim, centre + 40) << "centre " << centre << " rim " << rim;
}

}  // namespace
}  // namespace atelier::test
