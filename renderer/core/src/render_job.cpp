#include "atelier/core/render_job.hpp"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "atelier/core/colour.hpp"
#include "atelier/core/error.hpp"

namespace atelier {

namespace {

[[noreturn]] void invalid(const std::string& what, const std::string& field = {}) {
  throw Error(ErrorCode::kInvalidArgument, what, field);
}

// Parses a whole string as a decimal integer; false on any junk.
bool parseInt(const std::string& s, long& out) {
  if (s.empty() || !(std::isdigit(static_cast<unsigned char>(s[0])) || s[0] == '-')) return false;
  char* end = nullptr;
  errno = 0;
  out = std::strtol(s.c_str(), &end, 10);
  return errno == 0 && *end == '\0';
}

// `field` is the job document's name for it ("light.intensity", "camera.fov").
void checkRange(const char* name, const char* field, double v, double lo, double hi) {
  if (!std::isfinite(v) || v < lo || v > hi)
    invalid(std::string(name) + " must be in [" + numberText(lo) + ", " + numberText(hi) +
                "], got " + numberText(v),
            field);
}

}  // namespace

void validateJob(const RenderJob& job) {
  const std::string maxSide = std::to_string(kMaxImageSide);
  if (job.width < 1 || job.width > kMaxImageSide)
    invalid("width must be in [1, " + maxSide + "], got " + std::to_string(job.width), "width");
  if (job.height < 1 || job.height > kMaxImageSide)
    invalid("height must be in [1, " + maxSide + "], got " + std::to_string(job.height), "height");
  if (job.samples < 1 || job.samples > kMaxSamples)
    invalid("samples must be in [1, " + std::to_string(kMaxSamples) + "], got " +
                std::to_string(job.samples),
            "samples");
  checkRange("light intensity", "light.intensity", job.light.intensity, 0.0, 10.0);
  checkRange("light ambient", "light.ambient", job.light.ambient, 0.0, 1.0);
  checkRange("light azimuth", "light.azimuth", job.light.azimuth, -180.0, 180.0);
  checkRange("light elevation", "light.elevation", job.light.elevation, -90.0, 90.0);
  checkRange("fov", "camera.fov", job.camera.fov, 1.0, 150.0);
  checkRange("elevation", "camera.elevation", job.camera.elevation, -90.0, 90.0);
  checkRange("azimuth", "camera.azimuth", job.camera.azimuth, -3600.0, 3600.0);
  checkRange("margin", "camera.margin", job.camera.margin, 0.0, 0.45);
  if (!(job.camera.distance > 0.0) || !std::isfinite(job.camera.distance))
    invalid("distance must be a finite number > 0", "camera.distance");
}

void parseSize(const std::string& text, int& width, int& height) {
  const auto x = text.find_first_of("xX");
  long w = 0, h = 0;
  if (x == std::string::npos || !parseInt(text.substr(0, x), w) || !parseInt(text.substr(x + 1), h))
    invalid("size must be WIDTHxHEIGHT (e.g. 800x600), got '" + text + "'");
  if (w < 1 || h < 1 || w > kMaxImageSide || h > kMaxImageSide)
    invalid("size sides must be in [1, " + std::to_string(kMaxImageSide) + "], got '" + text + "'");
  width = static_cast<int>(w);
  height = static_cast<int>(h);
}

Background parseBackground(const std::string& text) {
  Background bg;
  if (text == "transparent" || text == "none") {
    bg.transparent = true;
    return bg;
  }
  const std::optional<glm::vec3> colour = parseHexColour(text);
  if (!colour) invalid("background must be '#rrggbb', '#rgb' or 'transparent', got '" + text + "'");
  bg.color = *colour;
  return bg;
}

glm::dvec3 parseVec3(const std::string& text) {
  glm::dvec3 v;
  const char* p = text.c_str();
  for (int i = 0; i < 3; ++i) {
    char* end = nullptr;
    v[i] = std::strtod(p, &end);
    if (end == p || !std::isfinite(v[i])) invalid("expected x,y,z numbers, got '" + text + "'");
    p = end;
    if (i < 2) {
      if (*p != ',') invalid("expected x,y,z numbers, got '" + text + "'");
      ++p;
    }
  }
  if (*p != '\0') invalid("expected x,y,z numbers, got '" + text + "'");
  return v;
}

}  // namespace atelier
