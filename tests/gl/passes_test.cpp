// Passes (AOVs) line up with the beauty and say what they claim: depth grows away from the
// camera, a sphere's normal faces the camera at its centre, the mask is the beauty's own
// coverage, ids tell instances apart and material ids materials; the beauty is unchanged.
#include <gtest/gtest.h>

#include <set>

#include <glm/gtc/matrix_transform.hpp>

#include "atelier/core/pass_images.hpp"
#include "atelier/core/scene.hpp"
#include "gl_test_environment.hpp"

namespace atelier::test {
namespace {

constexpr int kSize = 96;

RenderJob sphereJob(unsigned passes) {
  RenderJob j;
  j.width = j.height = kSize;
  j.camera.azimuth = j.camera.elevation = 0;
  j.background.transparent = true;
  j.params["outline"] = 0.0;
  j.passes = passes;
  return j;
}

const PassImage& passOf(const RenderResult& r, RenderPass pass) {
  for (const PassImage& p : r.passes)
    if (p.pass == pass) return p;
  throw std::runtime_error(std::string("no ") + passName(pass) + " pass");
}

int depthAt(const PassImage& p, int x, int y) {
  const std::size_t i = (static_cast<std::size_t>(y) * p.width + x) * 2;
  return p.data[i] << 8 | p.data[i + 1];
}

TEST(Passes, DepthNormalAndMaskOfASphere) {
  const auto sphere = makeSphereScene(48, 96);
  const RenderResult r = sharedRenderer().render(*sphere, sphereJob(kAllPasses));
  ASSERT_EQ(r.passes.size(), 5u);
  const PassImage& depth = passOf(r, kPassDepth);
  EXPECT_EQ(depth.bitDepth, 16);
  EXPECT_EQ(depth.channels, 1);
  const int c = kSize / 2;
  // The centre is the nearest point; towards the rim the sphere curves away.
  EXPECT_LT(depthAt(depth, c, c), 2000);
  EXPECT_GT(depthAt(depth, c + kSize / 4, c), depthAt(depth, c, c) + 2000);
  EXPECT_EQ(depthAt(depth, 0, 0), 0) << "no surface: 0";
  const PassImage& normal = passOf(r, kPassNormal);
  const std::uint8_t* n = &normal.data[(static_cast<std::size_t>(c) * kSize + c) * 3];
  EXPECT_NEAR(n[0], 128, 6);
  EXPECT_NEAR(n[1], 128, 6);
  EXPECT_GT(n[2], 250) << "facing the camera: +z";
  const std::uint8_t* right = &normal.data[(static_cast<std::size_t>(c) * kSize + c + 30) * 3];
  // 30 px right of the centre of a ~43 px sphere: n.x about 0.6 in perspective (128 is 0).
  EXPECT_GT(right[0], 180) << "the right side faces +x";
  const std::uint8_t* top = &normal.data[(static_cast<std::size_t>(c - 30) * kSize + c) * 3];
  EXPECT_GT(top[1], 180) << "the top faces +y (rows run top first)";
  for (int k = 0; k < 3; ++k) EXPECT_EQ(normal.data[k], 0) << "no surface: black";
  // The mask is the beauty's alpha, pixel for pixel.
  const PassImage& mask = passOf(r, kPassMask);
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x)
      ASSERT_EQ(mask.data[static_cast<std::size_t>(y) * kSize + x], r.image.pixel(x, y)[3])
          << x << "," << y;
  bool nearFar = false;
  for (const auto& [key, value] : depth.text) nearFar |= key == "atelier:near";
  EXPECT_TRUE(nearFar);
}

TEST(Passes, TheBeautyIsTheSameWithOrWithoutThem) {
  const auto sphere = makeSphereScene(24, 48);
  for (const char* style : {"phong", "cel", "gooch"}) {
    RenderJob plain = sphereJob(0), with = sphereJob(kAllPasses);
    plain.style = with.style = style;
    plain.params = with.params = {};
    EXPECT_EQ(sharedRenderer().render(*sphere, plain).image.rgba,
              sharedRenderer().render(*sphere, with).image.rgba)
        << style;
  }
}

// Two instances of one sphere side by side in two materials' worth of scene: two ids, one
// material (both instances share the mesh and so its material).
TEST(Passes, IdsTellInstancesApart) {
  auto scene = std::make_shared<Scene>(*makeSphereScene(24, 48));
  Instance left = scene->instances.front(), right = left;
  left.transform = glm::translate(glm::dmat4(1.0), glm::dvec3(-1.2, 0, 0));
  right.transform = glm::translate(glm::dmat4(1.0), glm::dvec3(1.2, 0, 0));
  scene->instances = {left, right};
  scene->bounds = Bounds{{-2.2, -1, -1}, {2.2, 1, 1}, {0, 0, 0}, 2.2};
  RenderJob j = sphereJob(kPassId | kPassMaterial);
  j.width = 160;
  const RenderResult r = sharedRenderer().render(*scene, j);
  std::set<int> ids, materials;
  const PassImage& id = passOf(r, kPassId);
  const PassImage& material = passOf(r, kPassMaterial);
  // Palette images: the index is the value, the palette its colour.
  ASSERT_EQ(id.channels, 1);
  ASSERT_EQ(id.palette.size(), 256u);
  EXPECT_EQ(id.palette[2], idColour(2));
  ASSERT_EQ(id.data.size(), material.data.size());
  for (std::size_t i = 0; i < id.data.size(); ++i) {
    ids.insert(id.data[i]);
    materials.insert(material.data[i]);
  }
  EXPECT_EQ(ids, (std::set<int>{0, 1, 2}));
  EXPECT_EQ(materials, (std::set<int>{0, 1}));
  // The left half is instance 0's value, the right instance 1's.
  EXPECT_EQ(id.data[static_cast<std::size_t>(kSize / 2) * 160 + 40], 1);
  EXPECT_EQ(id.data[static_cast<std::size_t>(kSize / 2) * 160 + 120], 2);
  std::string legend;
  for (const auto& [key, value] : id.text)
    if (key == "atelier:legend") legend = value;
  EXPECT_NE(legend.find("\"instances\":[1]"), std::string::npos) << legend;
}

}  // namespace
}  // namespace atelier::test
