#pragma once
// Camera description and the maths that turns it into view and projection matrices.
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "atelier/core/scene.hpp"

namespace atelier {

struct CameraSpec {
  // Orbit around `target` (default: the bounding-sphere centre). Azimuth 0 looks from +Z
  // towards -Z, positive azimuth turns the eye towards +X; elevation is above the horizon.
  double azimuth = 30.0;    // degrees
  double elevation = 20.0;  // degrees, clamped to (-89.9, 89.9)
  // Multiple of the framing distance (1 = bounding sphere just fits the view), or an absolute
  // distance in model units when distanceIsAbsolute.
  double distance = 1.0;
  bool distanceIsAbsolute = false;
  std::optional<glm::dvec3> target;
  // Explicit look-at; when `eye` is set, azimuth/elevation/distance are ignored.
  std::optional<glm::dvec3> eye;
  glm::dvec3 up{0.0, 1.0, 0.0};
  double fov = 35.0;  // vertical field of view, degrees, (1, 150)
  bool orthographic = false;
  // How distance 1 frames the model (orbits only): kBox brings the model's projected extent to
  // `margin` of the image edge on its tighter axis, centred, for this view; kSphere fits the
  // bounding sphere (the same scale from every side: turntables, interactive orbits).
  enum class Fit { kBox, kSphere };
  Fit fit = Fit::kBox;
  double margin = 0.05;  // of the image's width or height, each side, [0, 0.45]
};

// A named view: its orbit angles. Throws Error(kInvalidArgument, `field`) for an unknown name,
// listing the names.
struct NamedView {
  const char* name;
  double azimuth, elevation;
};
const std::vector<NamedView>& namedViews();  // front, back, left, right, top, bottom, iso, iso-back
NamedView namedView(const std::string& name, const std::string& field = "view");

struct LightSpec {
  // Key light direction relative to the camera: degrees to the left/right (azimuth) and
  // above/below (elevation) of the view direction, so every view is lit from the front.
  double azimuth = -35.0;
  double elevation = 40.0;
  double intensity = 1.0;
  double ambient = 0.15;
};

struct View {
  glm::dmat4 model{1.0};  // turns the scene before the view (the job's up axis)
  glm::dmat4 view{1.0};   // world to view: lights and environments are the world's
  glm::dmat4 projection{1.0};
  glm::dvec3 eye{0.0};
  glm::dvec3 lightDirView{0.0, 0.0, 1.0};  // unit vector towards the light, view space
  double nearPlane = 0.1;
  double farPlane = 100.0;
};

// Distance from the target at which a sphere of `radius` fits a view of vertical field of view
// `fovDeg` and aspect ratio width/height (the narrower side decides).
double framingDistance(double radius, double fovDeg, double aspect);

// The view of a scene turned by `model` (a rotation: upAxisRotation): with Fit::kBox (and no
// explicit eye), framed on the turned scene's vertices as seen from the orbit's direction,
// else as computeView(bounds) below on the turned bounds. Throws like it.
View computeView(const CameraSpec& camera, const LightSpec& light, const Scene& scene,
                 double aspect, const glm::dmat4& model = glm::dmat4(1.0));

// `bounds` turned by a rotation (exact for quarter turns: the box's corners are rotated and
// boxed again; the sphere's centre turns and its radius stays).
Bounds rotatedBounds(const Bounds& bounds, const glm::dmat4& rotation);

// Builds the view for a scene's bounds (the bounding sphere frames it, whatever `fit`). Throws
// Error(kInvalidArgument) for a non-finite or out-of-range parameter, a zero-length up vector, an
// eye equal to the target, or an up vector parallel to the view direction.
View computeView(const CameraSpec& camera, const LightSpec& light, const Bounds& bounds,
                 double aspect);

}  // namespace atelier
