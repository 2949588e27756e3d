#include "atelier/core/job_json.hpp"

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <vector>

#include "atelier/core/camera.hpp"
#include "atelier/core/error.hpp"
#include "atelier/core/param_json.hpp"
#include "atelier/core/render_passes.hpp"
#include "atelier/core/styles.hpp"

namespace atelier {

using nlohmann::json;

namespace {

[[noreturn]] void bad(const std::string& field, const std::string& what) {
  throw Error(ErrorCode::kInvalidArgument, field + " " + what, field);
}

double number(const json& j, const std::string& field) {
  if (!j.is_number()) bad(field, "must be a number");
  return j.get<double>();
}

int integer(const json& j, const std::string& field) {
  if (!j.is_number_integer() &&
      !(j.is_number() && j.get<double>() == static_cast<long long>(j.get<double>())))
    bad(field, "must be an integer");
  const double v = j.get<double>();
  if (v < -2147483648.0 || v > 2147483647.0) bad(field, "is out of range");
  return static_cast<int>(v);
}

glm::dvec3 vec3(const json& j, const std::string& field) {
  if (!j.is_array() || j.size() != 3) bad(field, "must be [x, y, z]");
  return {number(j[0], field), number(j[1], field), number(j[2], field)};
}

void checkKeys(const json& obj, const std::string& where,
               std::initializer_list<const char*> known) {
  for (const auto& [k, v] : obj.items()) {
    bool ok = false;
    for (const char* name : known) ok |= k == name;
    if (!ok) {
      std::string list;
      for (const char* name : known) list += (list.empty() ? "" : ", ") + std::string(name);
      bad(where + k, "is not a job field (known: " + list + ")");
    }
  }
}

// model-viewer's camera-orbit: "THETA PHI RADIUS" (each may be "auto" or left off): theta the
// azimuth and phi the angle from straight above, in deg or rad; radius a percentage of the
// framing distance or metres (model units).
void applyOrbit(const std::string& text, CameraSpec& camera) {
  const std::string field = "camera.orbit";
  std::istringstream in(text);
  std::vector<std::string> parts;
  for (std::string part; in >> part;) parts.push_back(part);
  if (parts.empty() || parts.size() > 3)
    bad(field, "must be \"THETA PHI RADIUS\" (camera-orbit, e.g. \"30deg 75deg 105%\")");
  const auto value = [&](const std::string& part, std::initializer_list<const char*> units,
                         std::string& unit) {
    for (const char* u : units) {
      const std::string suffix(u);
      if (part.size() > suffix.size() &&
          part.compare(part.size() - suffix.size(), suffix.size(), suffix) == 0) {
        const std::string number = part.substr(0, part.size() - suffix.size());
        char* end = nullptr;
        const double v = std::strtod(number.c_str(), &end);
        if (end == number.c_str() || *end != '\0' || !std::isfinite(v))
          bad(field, "has a malformed number '" + part + "'");
        unit = suffix;
        return v;
      }
    }
    bad(field, "'" + part + "' needs a unit (" + std::string(*units.begin()) + ", ...)");
  };
  std::string unit;
  if (!parts.empty() && parts[0] != "auto") {
    const double v = value(parts[0], {"deg", "rad"}, unit);
    camera.azimuth = unit == "rad" ? v * 180.0 / M_PI : v;
  }
  if (parts.size() > 1 && parts[1] != "auto") {
    const double v = value(parts[1], {"deg", "rad"}, unit);
    camera.elevation = 90.0 - (unit == "rad" ? v * 180.0 / M_PI : v);
  }
  if (parts.size() > 2 && parts[2] != "auto") {
    const double v = value(parts[2], {"%", "m"}, unit);
    camera.distance = unit == "%" ? v / 100.0 : v;
    camera.distanceIsAbsolute = unit == "m";
  }
}

json vecJson(const glm::dvec3& v) {
  return json::array({v.x, v.y, v.z});
}

}  // namespace

RenderJob jobFromJson(const json& d) {
  if (!d.is_object()) throw Error(ErrorCode::kInvalidArgument, "the job must be a JSON object");
  checkKeys(d, "",
            {"model", "style", "params", "camera", "light", "width", "height", "background",
             "samples", "seed", "environment", "up_axis", "passes"});
  RenderJob job;
  if (!d.contains("model") || !d["model"].is_string() || d["model"].get<std::string>().empty())
    bad("model", "is required: a model id from GET /api/v1/models");
  job.model = d["model"].get<std::string>();
  if (d.contains("style")) {
    if (!d["style"].is_string()) bad("style", "must be a style or preset name");
    job.style = d["style"].get<std::string>();
  }
  if (d.contains("params")) {
    if (!d["params"].is_object()) bad("params", "must be an object {\"name\": value}");
    for (const auto& [k, v] : d["params"].items()) {
      try {
        job.params[k] = paramInputFromJson(k, v);
      } catch (const Error& e) {
        throw Error(e.code(), e.what(), "params." + k);
      }
    }
  }
  if (d.contains("camera")) {
    const json& c = d["camera"];
    if (!c.is_object()) bad("camera", "must be an object");
    checkKeys(c, "camera.",
              {"azimuth", "elevation", "distance", "absolute_distance", "fov", "ortho", "fit",
               "margin", "view", "orbit", "eye", "target", "up"});
    if (c.contains("azimuth")) job.camera.azimuth = number(c["azimuth"], "camera.azimuth");
    if (c.contains("elevation")) job.camera.elevation = number(c["elevation"], "camera.elevation");
    if (c.contains("distance")) job.camera.distance = number(c["distance"], "camera.distance");
    if (c.contains("absolute_distance")) {
      if (!c["absolute_distance"].is_boolean())
        bad("camera.absolute_distance", "must be true or false");
      job.camera.distanceIsAbsolute = c["absolute_distance"].get<bool>();
    }
    if (c.contains("fov")) job.camera.fov = number(c["fov"], "camera.fov");
    if (c.contains("fit")) {
      const std::string fit = c["fit"].is_string() ? c["fit"].get<std::string>() : "";
      if (fit != "box" && fit != "sphere") bad("camera.fit", "must be \"box\" or \"sphere\"");
      job.camera.fit = fit == "box" ? CameraSpec::Fit::kBox : CameraSpec::Fit::kSphere;
    }
    if (c.contains("margin")) job.camera.margin = number(c["margin"], "camera.margin");
    // A named view or a camera-orbit sets the angles: together with them they would conflict.
    const int angleSources = c.contains("view") + c.contains("orbit") +
                             (c.contains("azimuth") || c.contains("elevation"));
    if (angleSources > 1)
      bad(c.contains("view") ? "camera.view" : "camera.orbit",
          "cannot be combined with azimuth/elevation, view or orbit");
    if (c.contains("view")) {
      if (!c["view"].is_string()) bad("camera.view", "must be a view name");
      const NamedView v = namedView(c["view"].get<std::string>(), "camera.view");
      job.camera.azimuth = v.azimuth;
      job.camera.elevation = v.elevation;
    }
    if (c.contains("orbit")) {
      if (!c["orbit"].is_string()) bad("camera.orbit", "must be a camera-orbit string");
      applyOrbit(c["orbit"].get<std::string>(), job.camera);
    }
    if (c.contains("ortho")) {
      if (!c["ortho"].is_boolean()) bad("camera.ortho", "must be true or false");
      job.camera.orthographic = c["ortho"].get<bool>();
    }
    if (c.contains("eye")) job.camera.eye = vec3(c["eye"], "camera.eye");
    if (c.contains("target")) job.camera.target = vec3(c["target"], "camera.target");
    if (c.contains("up")) job.camera.up = vec3(c["up"], "camera.up");
  }
  if (d.contains("light")) {
    const json& l = d["light"];
    if (!l.is_object()) bad("light", "must be an object");
    checkKeys(l, "light.", {"azimuth", "elevation", "intensity", "ambient"});
    if (l.contains("azimuth")) job.light.azimuth = number(l["azimuth"], "light.azimuth");
    if (l.contains("elevation")) job.light.elevation = number(l["elevation"], "light.elevation");
    if (l.contains("intensity")) job.light.intensity = number(l["intensity"], "light.intensity");
    if (l.contains("ambient")) job.light.ambient = number(l["ambient"], "light.ambient");
  }
  if (d.contains("width")) job.width = integer(d["width"], "width");
  if (d.contains("height")) job.height = integer(d["height"], "height");
  if (d.contains("samples")) job.samples = integer(d["samples"], "samples");
  if (d.contains("seed")) {
    if (!d["seed"].is_number_integer() || d["seed"].get<long long>() < 0)
      bad("seed", "must be an integer >= 0");
    job.seed = d["seed"].get<std::uint64_t>();
  }
  if (d.contains("background")) {
    if (!d["background"].is_string()) bad("background", "must be \"#rrggbb\" or \"transparent\"");
    try {
      job.background = parseBackground(d["background"].get<std::string>());
    } catch (const Error& e) {
      throw Error(e.code(), e.what(), "background");
    }
  }
  if (d.contains("environment")) {
    const json& e = d["environment"];
    if (!e.is_string() || e.get<std::string>().empty() || e.get<std::string>().size() > 1024)
      bad("environment", "must be the name of an environment image file (.hdr, .png, .jpg)");
    job.environment.name = e.get<std::string>();
  }
  if (d.contains("up_axis")) {
    if (!d["up_axis"].is_string()) bad("up_axis", "must be one of y, -y, z, -z, x, -x");
    job.upAxis = upAxisNamed(d["up_axis"].get<std::string>(), "up_axis");
  }
  if (d.contains("passes")) {
    const json& p = d["passes"];
    std::string list;
    if (p.is_string()) {
      list = p.get<std::string>();
    } else if (p.is_array()) {
      for (const json& name : p) {
        if (!name.is_string())
          bad("passes", "must be pass names (depth, normal, mask, id, material)");
        list += (list.empty() ? "" : ",") + name.get<std::string>();
      }
    } else {
      bad("passes", "must be a list of pass names (depth, normal, mask, id, material)");
    }
    job.passes = passesNamed(list, "passes");
  }
  validateJob(job);  // its errors name the field
  return job;
}

json canonicalJob(const RenderJob& job) {
  const ResolvedStyle style = resolveStyle(job.style, job.params);
  json params = json::object();
  for (const auto& [k, v] : style.params.values) params[k] = paramValueToJson(v);
  const CameraSpec& c = job.camera;
  json camera = {{"azimuth", c.azimuth},
                 {"elevation", c.elevation},
                 {"distance", c.distance},
                 {"absolute_distance", c.distanceIsAbsolute},
                 {"fov", c.fov},
                 {"ortho", c.orthographic},
                 {"fit", c.fit == CameraSpec::Fit::kBox ? "box" : "sphere"},
                 {"margin", c.margin},
                 {"up", vecJson(c.up)}};
  if (c.eye) camera["eye"] = vecJson(*c.eye);
  if (c.target) camera["target"] = vecJson(*c.target);
  const Background& bg = job.background;
  json doc = {
      {"model", job.model},
      {"style", style.style},
      {"params", params},
      {"camera", camera},
      {"light",
       {{"azimuth", job.light.azimuth},
        {"elevation", job.light.elevation},
        {"intensity", job.light.intensity},
        {"ambient", job.light.ambient}}},
      {"width", job.width},
      {"height", job.height},
      {"background", bg.transparent ? json("transparent") : paramValueToJson(ParamValue(bg.color))},
      {"samples", job.samples},
      {"seed", job.seed}};
  if (!job.environment.name.empty()) doc["environment"] = job.environment.name;
  // Only when turned: every Y-up job keeps the key (and ETag) it had before up_axis existed.
  if (job.upAxis != UpAxis::kY) doc["up_axis"] = upAxisName(job.upAxis);
  if (job.passes) {
    json names = json::array();
    for (const RenderPass p : passesOf(job.passes)) names.push_back(passName(p));
    doc["passes"] = names;
  }
  return doc;
}

}  // namespace atelier
