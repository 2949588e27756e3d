#include "job_flags.hpp"

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "atelier/core/camera.hpp"
#include "atelier/core/error.hpp"
#include "atelier/core/param_json.hpp"
#include "atelier/core/render_passes.hpp"
#include "atelier/media/environment_decode.hpp"

namespace atelier::cli {

namespace {

// --params file.json first, then each --param key=value on top (as text, parsed by type).
std::map<std::string, ParamInput> collectParams(const JobFlags& o) {
  std::map<std::string, ParamInput> params;
  if (!o.paramsFile.empty()) {
    std::ifstream in(o.paramsFile);
    if (!in) throw Error(ErrorCode::kInvalidArgument, "cannot read --params file " + o.paramsFile);
    nlohmann::json j;
    try {
      in >> j;
    } catch (const nlohmann::json::exception& e) {
      throw Error(ErrorCode::kInvalidArgument,
                  o.paramsFile + ": not valid JSON (" + e.what() + ")");
    }
    params = paramInputsFromJson(j);
  }
  for (const std::string& kv : o.params) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos || eq == 0)
      throw Error(ErrorCode::kInvalidArgument, "--param must be key=value, got '" + kv + "'");
    params[kv.substr(0, eq)] = kv.substr(eq + 1);
  }
  return params;
}

}  // namespace

void addJobFlags(CLI::App* cmd, JobFlags& o, const std::string& fit, JobFlagScope scope) {
  const bool one = scope == JobFlagScope::kOneJob;
  o.fit = fit;
  if (one)
    cmd->add_option("--style", o.job.style, "Style or preset (atelier styles lists them)")
        ->capture_default_str();
  cmd->add_option("--param", o.params,
                  "Style parameter key=value (repeatable; atelier styles --json lists them)");
  cmd->add_option("--params", o.paramsFile, "JSON file of style parameters {\"name\": value}");
  cmd->add_option("--size", o.size, "Image size WIDTHxHEIGHT (max 8192 a side)")
      ->capture_default_str();
  CLI::Option* view =
      one ? cmd->add_option("--view", o.view,
                            "Named view: front, back, left, right, top, bottom, iso, iso-back")
          : nullptr;
  CLI::Option* azimuth = cmd->add_option("--azimuth", o.job.camera.azimuth,
                                         "Orbit azimuth, degrees (0 = front, +90 = right side)");
  CLI::Option* elevation = cmd->add_option("--elevation", o.job.camera.elevation,
                                           "Orbit elevation, degrees in [-90, 90]");
  for (CLI::Option* angle : {azimuth, elevation}) {
    angle->capture_default_str();
    if (view) angle->excludes(view);
  }
  cmd->add_option("--fit", o.fit,
                  "box: the model's projected extent fills the image up to --margin (stills); "
                  "sphere: its bounding sphere fits (the same scale from every side)")
      ->capture_default_str();
  cmd->add_option("--margin", o.job.camera.margin,
                  "With --fit box: margin on each side, fraction of the image in [0, 0.45]")
      ->capture_default_str();
  cmd->add_option("--distance", o.job.camera.distance,
                  "Distance: multiple of the framing distance (1 = model fits)")
      ->capture_default_str();
  cmd->add_flag("--absolute-distance", o.absoluteDistance, "--distance is in model units");
  cmd->add_option("--eye", o.eye, "Explicit eye position x,y,z (overrides the orbit)");
  cmd->add_option("--target", o.target, "Look-at target x,y,z (default: bounding-sphere centre)");
  cmd->add_option("--up", o.up, "Up vector x,y,z (default 0,1,0)");
  cmd->add_option("--fov", o.job.camera.fov, "Vertical field of view, degrees")
      ->capture_default_str();
  cmd->add_flag("--ortho", o.job.camera.orthographic, "Orthographic projection");
  cmd->add_option("--background", o.background, "'#rrggbb' or 'transparent'")
      ->capture_default_str();
  cmd->add_option("--samples", o.job.samples,
                  "MSAA samples per pixel (1 = off; clamped to the driver's maximum)")
      ->capture_default_str();
  cmd->add_option("--light-azimuth", o.job.light.azimuth,
                  "Key light, degrees left(-)/right(+) of the view direction")
      ->capture_default_str();
  cmd->add_option("--light-elevation", o.job.light.elevation,
                  "Key light, degrees above the view direction")
      ->capture_default_str();
  cmd->add_option("--light-intensity", o.job.light.intensity, "Key light intensity in [0, 10]")
      ->capture_default_str();
  cmd->add_option("--ambient", o.job.light.ambient, "Ambient light in [0, 1]")
      ->capture_default_str();
  cmd->add_option("--seed", o.job.seed, "Seed for procedural textures")->capture_default_str();
  cmd->add_option("--environment", o.environment,
                  "Environment for image-based lighting (pbr): an equirectangular .hdr, PNG or "
                  "JPEG, 2:1 (default: the style's built-in studio)");
  cmd->add_option("--up-axis", o.upAxis,
                  "The model's axis that points up: y, -y, z, -z, x, -x (STL and PLY files say "
                  "nothing; many are z). Turns the model, not the camera")
      ->capture_default_str();
  cmd->add_option("--passes", o.passes,
                  "Images beside the beauty, comma-separated: depth (16-bit), normal, mask, id, "
                  "material (PNG each: NAME.PASS.png, or {pass} in a batch template)");
}

JobEnvironment loadEnvironmentFile(const std::string& file) {
  return readJobEnvironment(file, std::filesystem::path(file).filename().string(),
                            "--environment " + file);
}

RenderJob jobFromFlags(const JobFlags& o) {
  RenderJob job = o.job;
  parseSize(o.size, job.width, job.height);
  job.background = parseBackground(o.background);
  job.camera.distanceIsAbsolute = o.absoluteDistance;
  if (o.fit != "box" && o.fit != "sphere")
    throw Error(ErrorCode::kInvalidArgument, "--fit must be box or sphere, got '" + o.fit + "'");
  job.camera.fit = o.fit == "box" ? CameraSpec::Fit::kBox : CameraSpec::Fit::kSphere;
  if (!o.view.empty()) {
    const NamedView v = namedView(o.view, "view");
    job.camera.azimuth = v.azimuth;
    job.camera.elevation = v.elevation;
  }
  if (!o.eye.empty()) job.camera.eye = parseVec3(o.eye);
  if (!o.target.empty()) job.camera.target = parseVec3(o.target);
  if (!o.up.empty()) job.camera.up = parseVec3(o.up);
  job.params = collectParams(o);
  if (!o.environment.empty()) job.environment = loadEnvironmentFile(o.environment);
  job.upAxis = upAxisNamed(o.upAxis, "up-axis");
  job.passes = passesNamed(o.passes, "passes");
  validateJob(job);
  return job;
}

}  // namespace atelier::cli
