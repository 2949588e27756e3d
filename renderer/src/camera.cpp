#include "atelier/camera.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include <glm/gtc/matrix_transform.hpp>

#include "atelier/error.hpp"

namespace atelier {

namespace {

[[noreturn]] void invalid(const std::string& what) {
  throw Error(ErrorCode::kInvalidArgument, what);
}

bool finite(const glm::dvec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// Unit vector from azimuth (about +Y, 0 = +Z) and elevation (above the XZ plane), degrees.
glm::dvec3 direction(double azimuthDeg, double elevationDeg) {
  const double az = glm::radians(azimuthDeg), el = glm::radians(elevationDeg);
  return {std::cos(el) * std::sin(az), std::sin(el), std::cos(el) * std::cos(az)};
}

}  // namespace

double framingDistance(double radius, double fovDeg, double aspect) {
  const double halfV = glm::radians(fovDeg) / 2.0;
  const double halfH = std::atan(std::tan(halfV) * aspect);
  return radius / std::sin(std::min(halfV, halfH));
}

View computeView(const CameraSpec& c, const LightSpec& light, const Bounds& bounds, double aspect) {
  if (!(c.fov > 1.0 && c.fov < 150.0)) invalid("fov must be in (1, 150) degrees");
  if (!std::isfinite(c.azimuth)) invalid("azimuth must be a finite number of degrees");
  if (!std::isfinite(c.elevation)) invalid("elevation must be a finite number of degrees");
  if (!(c.distance > 0.0) || !std::isfinite(c.distance)) invalid("distance must be > 0");
  if (!finite(c.up) || glm::length(c.up) < 1e-12) invalid("up must be a non-zero vector");
  if (c.target && !finite(*c.target)) invalid("target must be finite");
  if (c.eye && !finite(*c.eye)) invalid("eye must be finite");
  if (!(aspect > 0.0) || !std::isfinite(aspect)) invalid("aspect ratio must be > 0");

  // A zero radius (a single point) still gets a view of sensible size.
  const double radius = bounds.radius > 0.0 ? bounds.radius : 1.0;
  const glm::dvec3 target = c.target.value_or(bounds.center);
  const double fit = framingDistance(radius, c.fov, aspect);

  View v;
  glm::dvec3 up = glm::normalize(c.up);
  if (c.eye) {
    v.eye = *c.eye;
  } else {
    const double el = std::clamp(c.elevation, -89.9, 89.9);
    const double dist = c.distanceIsAbsolute ? c.distance : c.distance * fit;
    v.eye = target + direction(c.azimuth, el) * dist;
  }
  const glm::dvec3 forward = target - v.eye;
  const double dist = glm::length(forward);
  if (dist < 1e-12 * std::max(1.0, radius)) invalid("eye and target must differ");
  if (glm::length(glm::cross(forward / dist, up)) < 1e-6)
    invalid("up must not be parallel to the view direction");
  v.view = glm::lookAt(v.eye, target, up);

  // Depth range hugs the bounding sphere as seen from the eye, relative to the model's own
  // scale, so 1e-4 and 1e6 unit models get the same depth precision.
  const double centerDepth = glm::length(bounds.center - v.eye);
  v.farPlane = centerDepth + radius * 1.01;
  v.nearPlane = std::max(centerDepth - radius * 1.01, v.farPlane * 1e-4);

  if (c.orthographic) {
    // Same apparent size as the perspective framing at the same distance multiple.
    const double halfH =
        (c.distanceIsAbsolute || c.eye ? dist * std::tan(glm::radians(c.fov) / 2.0)
                                       : radius * c.distance / std::min(1.0, aspect));
    const double halfW = halfH * aspect;
    v.nearPlane = centerDepth - radius * 1.01;  // may be negative: fine for a parallel view
    v.projection = glm::ortho(-halfW, halfW, -halfH, halfH, v.nearPlane, v.farPlane);
  } else {
    v.projection = glm::perspective(glm::radians(c.fov), aspect, v.nearPlane, v.farPlane);
  }

  // Key light: turn the "towards the viewer" direction by the light's azimuth/elevation.
  if (!std::isfinite(light.azimuth) || !std::isfinite(light.elevation))
    invalid("light direction must be finite");
  v.lightDirView = glm::normalize(direction(light.azimuth, light.elevation));
  return v;
}

}  // namespace atelier
