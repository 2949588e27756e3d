#include <gtest/gtest.h>

#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

#include "atelier/core/camera.hpp"
#include "atelier/core/error.hpp"
#include "atelier/core/up_axis.hpp"

namespace atelier {
namespace {

Bounds sphereBounds(glm::dvec3 center, double radius) {
  Bounds b;
  b.center = center;
  b.radius = radius;
  b.min = center - glm::dvec3(radius);
  b.max = center + glm::dvec3(radius);
  return b;
}

// Largest |x| or |y| in NDC over points sampled on the bounding sphere's silhouette-ish surface.
double maxNdcExtent(const View& v, const Bounds& b, bool* allInside) {
  double extent = 0;
  *allInside = true;
  for (int i = 0; i < 64; ++i)
    for (int j = 0; j <= 32; ++j) {
      const double theta = 2 * M_PI * i / 64, phi = M_PI * j / 32;
      const glm::dvec3 p =
          b.center + b.radius * glm::dvec3(std::sin(phi) * std::cos(theta), std::cos(phi),
                                           std::sin(phi) * std::sin(theta));
      const glm::dvec4 clip = v.projection * v.view * glm::dvec4(p, 1.0);
      const glm::dvec3 ndc = glm::dvec3(clip) / clip.w;
      extent = std::max({extent, std::abs(ndc.x), std::abs(ndc.y)});
      if (std::abs(ndc.x) > 1.0 + 1e-9 || std::abs(ndc.y) > 1.0 + 1e-9 || ndc.z < -1 - 1e-9 ||
          ndc.z > 1 + 1e-9)
        *allInside = false;
    }
  return extent;
}

TEST(Camera, FramingDistanceFitsSphereInNarrowerSide) {
  EXPECT_NEAR(framingDistance(1.0, 90.0, 1.0), 1.0 / std::sin(M_PI / 4), 1e-12);
  // Portrait: the horizontal field of view is the narrower one and decides.
  const double halfH = std::atan(std::tan(M_PI / 4) * 0.5);
  EXPECT_NEAR(framingDistance(2.0, 90.0, 0.5), 2.0 / std::sin(halfH), 1e-12);
}

class CameraScale : public ::testing::TestWithParam<double> {};

TEST_P(CameraScale, BoundingSphereFitsTheViewAtAnyScale) {
  const double scale = GetParam();
  const Bounds b = sphereBounds(glm::dvec3(3.0, -2.0, 5.0) * scale, 1.7 * scale);
  for (double aspect : {0.5, 1.0, 16.0 / 9.0})
    for (bool ortho : {false, true}) {
      CameraSpec c;
      c.orthographic = ortho;
      const View v = computeView(c, LightSpec{}, b, aspect);
      bool inside = false;
      const double extent = maxNdcExtent(v, b, &inside);
      EXPECT_TRUE(inside) << "scale " << scale << " aspect " << aspect << " ortho " << ortho;
      EXPECT_GT(extent, 0.85) << "framing too loose at scale " << scale << " aspect " << aspect;
      EXPECT_GT(v.nearPlane, ortho ? -1e300 : 0.0);
      EXPECT_LT(v.nearPlane, v.farPlane);
    }
}

INSTANTIATE_TEST_SUITE_P(Scales, CameraScale, ::testing::Values(1e-4, 1e-2, 1.0, 1e3, 1e6));

TEST(Camera, OrbitAnglesPlaceTheEye) {
  const Bounds b = sphereBounds({0, 0, 0}, 1.0);
  CameraSpec c;
  c.azimuth = 0;
  c.elevation = 0;
  c.distance = 10;
  c.distanceIsAbsolute = true;
  View v = computeView(c, LightSpec{}, b, 1.0);
  EXPECT_NEAR(v.eye.x, 0, 1e-9);
  EXPECT_NEAR(v.eye.y, 0, 1e-9);
  EXPECT_NEAR(v.eye.z, 10, 1e-9);
  c.azimuth = 90;
  v = computeView(c, LightSpec{}, b, 1.0);
  EXPECT_NEAR(v.eye.x, 10, 1e-9);
  EXPECT_NEAR(v.eye.z, 0, 1e-9);
  c.azimuth = 0;
  c.elevation = 90;  // clamped just short of the pole so "up" stays usable
  v = computeView(c, LightSpec{}, b, 1.0);
  EXPECT_GT(v.eye.y, 9.99);
  EXPECT_TRUE(std::isfinite(v.view[0][0]));
}

TEST(Camera, DistanceMultipleScalesFramingDistance) {
  const Bounds b = sphereBounds({1, 2, 3}, 2.0);
  CameraSpec c;
  c.distance = 2.0;
  const View v = computeView(c, LightSpec{}, b, 1.0);
  EXPECT_NEAR(glm::length(v.eye - b.center), 2.0 * framingDistance(2.0, c.fov, 1.0), 1e-9);
}

TEST(Camera, ExplicitEyeTargetUp) {
  const Bounds b = sphereBounds({0, 0, 0}, 1.0);
  CameraSpec c;
  c.eye = glm::dvec3(0, 0, -5);
  c.target = glm::dvec3(0, 0, 0);
  c.up = glm::dvec3(0, 0, 1) + glm::dvec3(0, 1, 0);
  const View v = computeView(c, LightSpec{}, b, 1.0);
  const glm::dvec4 origin = v.view * glm::dvec4(0, 0, 0, 1);
  EXPECT_NEAR(origin.x, 0, 1e-9);
  EXPECT_NEAR(origin.y, 0, 1e-9);
  EXPECT_NEAR(origin.z, -5, 1e-9);  // straight ahead of the eye
}

TEST(Camera, RejectsInvalidParameters) {
  const Bounds b = sphereBounds({0, 0, 0}, 1.0);
  const auto expectInvalid = [&](CameraSpec c, const char* what) {
    try {
      computeView(c, LightSpec{}, b, 1.0);
      ADD_FAILURE() << "accepted " << what;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::kInvalidArgument) << what;
    }
  };
  CameraSpec c;
  c.fov = 0.5;
  expectInvalid(c, "fov 0.5");
  c = {};
  c.fov = 179;
  expectInvalid(c, "fov 179");
  c = {};
  c.distance = 0;
  expectInvalid(c, "distance 0");
  c = {};
  c.azimuth = NAN;
  expectInvalid(c, "NaN azimuth");
  c = {};
  c.eye = glm::dvec3(0);
  c.target = glm::dvec3(0);
  expectInvalid(c, "eye == target");
  c = {};
  c.eye = glm::dvec3(0, 5, 0);
  c.target = glm::dvec3(0);
  expectInvalid(c, "up parallel to view");
  c = {};
  c.up = glm::dvec3(0);
  expectInvalid(c, "zero up");
}

TEST(Camera, KeyLightIsRelativeToTheCamera) {
  const Bounds b = sphereBounds({0, 0, 0}, 1.0);
  LightSpec l;
  l.azimuth = 0;
  l.elevation = 0;
  const View front = computeView(CameraSpec{}, l, b, 1.0);
  EXPECT_NEAR(front.lightDirView.z, 1.0, 1e-12);  // straight from the viewer
  l.azimuth = -35;
  l.elevation = 40;
  CameraSpec other;
  other.azimuth = 200;
  const View v = computeView(other, l, b, 1.0);
  EXPECT_LT(v.lightDirView.x, 0);  // from the left
  EXPECT_GT(v.lightDirView.y, 0);  // from above
  EXPECT_GT(v.lightDirView.z, 0);  // in front, whatever the orbit
}

// Named views look from where they say: front from +Z (glTF's front), right from +X, top from
// +Y, iso from the front-right above.
TEST(NamedViews, LookFromWhereTheySay) {
  Bounds b;
  b.center = {1, 2, 3};
  b.radius = 1;
  const auto eyeOf = [&](const char* name) {
    CameraSpec c;
    c.azimuth = namedView(name).azimuth;
    c.elevation = namedView(name).elevation;
    return computeView(c, LightSpec{}, b, 1.0).eye - b.center;
  };
  const glm::dvec3 front = eyeOf("front"), right = eyeOf("right"), top = eyeOf("top"),
                   iso = eyeOf("iso"), back = eyeOf("back"), left = eyeOf("left");
  EXPECT_GT(front.z, 0.99 * glm::length(front));
  EXPECT_LT(back.z, -0.99 * glm::length(back));
  EXPECT_GT(right.x, 0.99 * glm::length(right));
  EXPECT_LT(left.x, -0.99 * glm::length(left));
  EXPECT_GT(top.y, 0.99 * glm::length(top));
  EXPECT_GT(iso.x, 0);
  EXPECT_GT(iso.z, 0);
  EXPECT_NEAR(iso.x, iso.z, 1e-9);
  EXPECT_NEAR(iso.y / glm::length(iso), 1 / std::sqrt(3.0), 1e-4);  // the isometric diagonal
  EXPECT_EQ(namedViews().size(), 8u);
  try {
    namedView("diagonal");
    ADD_FAILURE() << "an unknown view was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("iso-back"), std::string::npos) << "names the views";
  }
}

// The box fit on a flat, wide scene: centred on its extent (not the bounding-sphere centre)
// and closer than the sphere fit, which leaves room for any view.
TEST(BoxFit, FramesTheExtentNotTheSphere) {
  auto scene = std::make_shared<Scene>();
  Mesh mesh;
  for (const glm::vec3 p :
       {glm::vec3(-2, 0, 0), glm::vec3(2, 0, 0), glm::vec3(2, 0.5f, 0), glm::vec3(-2, 0.5f, 0)})
    mesh.vertices.push_back(Vertex{p, {}, {}, {}});
  mesh.indices = {0, 1, 2, 0, 2, 3};
  scene->meshes.push_back(mesh);
  scene->instances.push_back(Instance{});
  scene->materials.push_back(Material{});
  scene->bounds.center = {0, 0.25, 0};
  scene->bounds.radius = 2.02;
  CameraSpec c;
  c.azimuth = 0;
  c.elevation = 0;
  c.margin = 0.1;
  const View box = computeView(c, LightSpec{}, *scene, 2.0);
  c.fit = CameraSpec::Fit::kSphere;
  const View sphere = computeView(c, LightSpec{}, *scene, 2.0);
  EXPECT_LT(glm::length(box.eye - glm::dvec3(0, 0.25, 0)),
            0.8 * glm::length(sphere.eye - glm::dvec3(0, 0.25, 0)));
  // The quad's corners land at the margin on x (the tighter axis at aspect 2): +-0.8 in NDC.
  const glm::dmat4 m = box.projection * box.view;
  for (const glm::dvec3 corner : {glm::dvec3(-2, 0, 0), glm::dvec3(2, 0.5, 0)}) {
    const glm::dvec4 clip = m * glm::dvec4(corner, 1);
    EXPECT_NEAR(std::abs(clip.x / clip.w), 0.8, 1e-6);
    EXPECT_LE(std::abs(clip.y / clip.w), 0.8 + 1e-9);
  }
}

TEST(UpAxis, EachNamedAxisIsTurnedToPlusYByAProperRotation) {
  const std::pair<const char*, glm::dvec3> axes[] = {
      {"y", {0, 1, 0}}, {"-y", {0, -1, 0}}, {"z", {0, 0, 1}}, {"-z", {0, 0, -1}},
      {"x", {1, 0, 0}}, {"-X", {-1, 0, 0}}, {"+z", {0, 0, 1}}};
  for (const auto& [name, axis] : axes) {
    const glm::dmat4 r = upAxisRotation(upAxisNamed(name));
    const glm::dvec3 up(r * glm::dvec4(axis, 0.0));
    EXPECT_NEAR(glm::length(up - glm::dvec3(0, 1, 0)), 0.0, 1e-12) << name;
    EXPECT_NEAR(glm::determinant(glm::dmat3(r)), 1.0, 1e-12) << name << ": not a mirror";
  }
  // A Z-up model's front (-Y, Blender's) faces the front view (+Z).
  const glm::dmat4 z = upAxisRotation(UpAxis::kZ);
  EXPECT_NEAR(glm::length(glm::dvec3(z * glm::dvec4(0, -1, 0, 0)) - glm::dvec3(0, 0, 1)), 0, 1e-12);
  EXPECT_STREQ(upAxisName(upAxisNamed("-Z")), "-z");
  try {
    upAxisNamed("up");
    ADD_FAILURE() << "accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.field(), "up_axis");
    EXPECT_NE(std::string(e.what()).find("y, -y, z, -z, x, -x"), std::string::npos);
  }
}

TEST(UpAxis, TurnedBoundsAreTheTurnedBox) {
  Bounds b{{-1, 0, 2}, {3, 1, 10}, {1, 0.5, 6}, 5.0};
  const Bounds t = rotatedBounds(b, upAxisRotation(UpAxis::kZ));  // (x, y, z) -> (x, z, -y)
  EXPECT_EQ(t.min, glm::dvec3(-1, 2, -1));
  EXPECT_EQ(t.max, glm::dvec3(3, 10, 0));
  EXPECT_EQ(t.center, glm::dvec3(1, 6, -0.5));
  EXPECT_EQ(t.radius, 5.0);
}

}  // namespace
}  // namespace atelier
