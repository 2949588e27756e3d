#include "atelier/core/camera.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "atelier/core/error.hpp"
#include "atelier/core/finite.hpp"

namespace atelier {

namespace {

[[noreturn]] void invalid(const std::string& what) {
  throw Error(ErrorCode::kInvalidArgument, what);
}

// Unit vector from azimuth (about +Y, 0 = +Z) and elevation (above the XZ plane), degrees.
glm::dvec3 direction(double azimuthDeg, double elevationDeg) {
  const double az = glm::radians(azimuthDeg), el = glm::radians(elevationDeg);
  return {std::cos(el) * std::sin(az), std::sin(el), std::cos(el) * std::cos(az)};
}

// The box fit of an orbit: the target (on the view axis through the drawn extent's centre, at
// the bounding-sphere centre's depth) and the eye distance at which every vertex projects
// inside the image less the margin, touching it on the tighter axis.
struct BoxFit {
  glm::dvec3 target;
  double distance;  // perspective: from the target; ortho: half the view's height
  bool found = false;
};

BoxFit fitBox(const CameraSpec& c, const Scene& scene, const Bounds& bounds,
              const glm::dmat4& model, double aspect) {
  BoxFit fit;
  const glm::dvec3 toEye = direction(c.azimuth, std::clamp(c.elevation, -89.9, 89.9));
  const glm::dvec3 right = glm::normalize(glm::cross(-toEye, glm::normalize(c.up)));
  const glm::dvec3 up = glm::cross(right, -toEye);
  const double fill = 1.0 - 2.0 * c.margin;
  const double tanV = std::tan(glm::radians(c.fov) / 2.0) * fill, tanH = tanV * aspect;
  const glm::dvec3 start = c.target.value_or(bounds.center);
  const double radius = bounds.radius > 0.0 ? bounds.radius : 1.0;
  // Every vertex once, in view axes relative to the first target: (right, up, towards the
  // eye). Moving the target in the view plane by (sx, sy) subtracts it from x and y.
  // Only vertices that triangles use: the rest is never drawn.
  std::vector<std::vector<bool>> used(scene.meshes.size());
  for (std::size_t m = 0; m < scene.meshes.size(); ++m) {
    used[m].assign(scene.meshes[m].vertices.size(), false);
    for (const std::uint32_t i : scene.meshes[m].indices) used[m][i] = true;
  }
  std::vector<glm::vec3> points;
  for (const Instance& inst : scene.instances) {
    const Mesh& mesh = scene.meshes[inst.mesh];
    const glm::dmat4 transform = model * inst.transform;
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
      if (!used[inst.mesh][i]) continue;
      const glm::dvec3 p =
          glm::dvec3(transform * glm::dvec4(glm::dvec3(mesh.vertices[i].position), 1.0)) - start;
      points.emplace_back(glm::dot(p, right), glm::dot(p, up), glm::dot(p, toEye));
    }
  }
  if (points.empty()) return fit;
  double sx = 0, sy = 0;  // the target's shift in the view plane
  if (c.orthographic) {
    double lo[2] = {HUGE_VAL, HUGE_VAL}, hi[2] = {-HUGE_VAL, -HUGE_VAL};
    for (const glm::vec3& p : points) {
      lo[0] = std::min(lo[0], double(p.x)), hi[0] = std::max(hi[0], double(p.x));
      lo[1] = std::min(lo[1], double(p.y)), hi[1] = std::max(hi[1], double(p.y));
    }
    if (!c.target) sx = (lo[0] + hi[0]) / 2, sy = (lo[1] + hi[1]) / 2;
    const double halfW = std::max(hi[0] - sx, sx - lo[0]), halfH = std::max(hi[1] - sy, sy - lo[1]);
    fit.distance = std::max({halfW / (aspect * fill), halfH / fill, radius * 1e-6});
  } else {
    // Perspective: the distance at which every vertex fits, then a shift that centres the
    // projected extent; repeated, as each changes the other (a few rounds converge to well
    // under a pixel). The last step is always a fit, so every vertex stays inside.
    for (int round = 0; round < 12; ++round) {
      double need = -HUGE_VAL;
      for (const glm::vec3& p : points)
        need = std::max(need, p.z + std::max(std::abs(p.x - sx) / tanH, std::abs(p.y - sy) / tanV));
      fit.distance = std::max(need, radius * 1e-3);
      if (c.target || round == 11) break;  // a given target stays
      // The extremes of the projected extent and their depths: the shift that centres them
      // is exact for these two points (a near point moves more on screen than a far one).
      double lo[2] = {HUGE_VAL, HUGE_VAL}, hi[2] = {-HUGE_VAL, -HUGE_VAL};
      double loDepth[2] = {1, 1}, hiDepth[2] = {1, 1};
      for (const glm::vec3& p : points) {
        const double depth = fit.distance - p.z;  // > 0 for every vertex at this distance
        const double u[2] = {(p.x - sx) / depth, (p.y - sy) / depth};
        for (int a = 0; a < 2; ++a) {
          if (u[a] < lo[a]) lo[a] = u[a], loDepth[a] = depth;
          if (u[a] > hi[a]) hi[a] = u[a], hiDepth[a] = depth;
        }
      }
      const double dx = (lo[0] + hi[0]) / (1 / loDepth[0] + 1 / hiDepth[0]);
      const double dy = (lo[1] + hi[1]) / (1 / loDepth[1] + 1 / hiDepth[1]);
      sx += dx, sy += dy;
      if (std::abs(dx) + std::abs(dy) < 1e-4 * fit.distance * tanV) {
        need = -HUGE_VAL;  // centred: one more fit for this shift
        for (const glm::vec3& p : points)
          need =
              std::max(need, p.z + std::max(std::abs(p.x - sx) / tanH, std::abs(p.y - sy) / tanV));
        fit.distance = std::max(need, radius * 1e-3);
        break;
      }
    }
  }
  fit.target = start + right * sx + up * sy;
  fit.found = true;
  return fit;
}

}  // namespace

const std::vector<NamedView>& namedViews() {
  // Azimuth 0 looks at the model's front (+Z, glTF's convention); iso is the classic
  // isometric direction (35.26 degrees = atan(1/sqrt(2)) above the horizon).
  static const std::vector<NamedView> views = {
      {"front", 0, 0},  {"back", 180, 0},     {"left", -90, 0},    {"right", 90, 0},
      {"top", 0, 89.9}, {"bottom", 0, -89.9}, {"iso", 45, 35.264}, {"iso-back", 225, 35.264}};
  return views;
}

NamedView namedView(const std::string& name, const std::string& field) {
  std::string names;
  for (const NamedView& v : namedViews()) {
    if (name == v.name) return v;
    names += (names.empty() ? "" : ", ") + std::string(v.name);
  }
  throw Error(ErrorCode::kInvalidArgument, "unknown view '" + name + "' (" + names + ")", field);
}

Bounds rotatedBounds(const Bounds& b, const glm::dmat4& rotation) {
  Bounds out = b;
  out.center = glm::dvec3(rotation * glm::dvec4(b.center, 1.0));
  out.min = glm::dvec3(HUGE_VAL);
  out.max = glm::dvec3(-HUGE_VAL);
  for (int corner = 0; corner < 8; ++corner) {
    const glm::dvec3 p(corner & 1 ? b.max.x : b.min.x, corner & 2 ? b.max.y : b.min.y,
                       corner & 4 ? b.max.z : b.min.z);
    const glm::dvec3 q(rotation * glm::dvec4(p, 1.0));
    out.min = glm::min(out.min, q);
    out.max = glm::max(out.max, q);
  }
  return out;
}

namespace {

View framedView(const CameraSpec& c, const LightSpec& light, const Scene& scene, double aspect,
                const glm::dmat4& model) {
  const Bounds bounds = rotatedBounds(scene.bounds, model);
  if (c.fit != CameraSpec::Fit::kBox || c.eye || c.distanceIsAbsolute)
    return computeView(c, light, bounds, aspect);
  if (!(c.margin >= 0.0 && c.margin <= 0.45)) invalid("margin must be in [0, 0.45]");
  if (!(c.fov > 1.0 && c.fov < 150.0)) invalid("fov must be in (1, 150) degrees");
  if (!std::isfinite(c.azimuth) || !std::isfinite(c.elevation))
    invalid("azimuth and elevation must be finite numbers of degrees");
  if (!finite(c.up) || glm::length(c.up) < 1e-12) invalid("up must be a non-zero vector");
  if (!(aspect > 0.0) || !std::isfinite(aspect)) invalid("aspect ratio must be > 0");
  if (glm::length(glm::cross(direction(c.azimuth, std::clamp(c.elevation, -89.9, 89.9)),
                             glm::normalize(c.up))) < 1e-6)
    invalid("up must not be parallel to the view direction");
  const BoxFit fit = fitBox(c, scene, bounds, model, aspect);
  if (!fit.found) return computeView(c, light, bounds, aspect);
  CameraSpec fitted = c;
  fitted.target = fit.target;
  fitted.distanceIsAbsolute = true;
  // Ortho: computeView takes the view's half height as distance x tan(fov / 2).
  fitted.distance =
      c.distance *
      (c.orthographic ? fit.distance / std::tan(glm::radians(c.fov) / 2.0) : fit.distance);
  return computeView(fitted, light, bounds, aspect);
}

}  // namespace

View computeView(const CameraSpec& c, const LightSpec& light, const Scene& scene, double aspect,
                 const glm::dmat4& model) {
  View v = framedView(c, light, scene, aspect, model);
  v.model = model;
  return v;
}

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
