#pragma once
// RenderJob: the single plain-value description of one render, shared by the CLI, the server
// and the tests.
#include <cstdint>
#include <map>
#include <memory>
#include <string>

#include <glm/glm.hpp>

#include "atelier/core/camera.hpp"
#include "atelier/core/style_params.hpp"
#include "atelier/core/up_axis.hpp"

namespace atelier {

struct Background {
  bool transparent = false;
  glm::vec3 color{1.0f, 1.0f, 1.0f};  // sRGB 0-1, used when not transparent
};

struct EnvironmentImage;  // environment.hpp

// An environment image for image-based lighting (the pbr style), decoded by whoever made the
// job (the CLI's --environment, the server's environment=). No image: the style's built-in one.
struct JobEnvironment {
  std::string name;       // for messages and caches' reports
  std::uint64_t key = 0;  // environmentKey(*image): prefiltered maps are cached by it
  std::shared_ptr<const EnvironmentImage> image;
};

struct RenderJob {
  std::string model;            // what to render: a file path (CLI) or a model id (server)
  std::string style = "phong";  // a style or a preset name (atelier styles)
  std::map<std::string, ParamInput> params;  // overrides of the style's parameters
  int width = 800;
  int height = 600;
  CameraSpec camera;
  LightSpec light;
  Background background;
  int samples = 4;  // MSAA samples per pixel; 1 = off; clamped to the driver's GL_MAX_SAMPLES
  std::uint64_t seed = 1;
  JobEnvironment environment;
  UpAxis upAxis = UpAxis::kY;  // the model's axis that points up (up_axis.hpp)
  unsigned passes = 0;         // images made beside the beauty: RenderPass bits
};

// Hard limits a job must respect whatever the driver allows.
inline constexpr int kMaxImageSide = 8192;
inline constexpr int kMaxSamples = 16;

// Checks every field of a job (sizes, samples, camera and light ranges, finiteness).
// Throws Error(kInvalidArgument) naming the field and its allowed range.
void validateJob(const RenderJob& job);

// Parses "WxH" (e.g. "800x600"). Throws Error(kInvalidArgument) on malformed text or a side
// outside 1..kMaxImageSide.
void parseSize(const std::string& text, int& width, int& height);

// Parses "#rrggbb", "#rgb" or "transparent". Throws Error(kInvalidArgument) otherwise.
Background parseBackground(const std::string& text);

// Parses "x,y,z" into a vector. Throws Error(kInvalidArgument) on malformed or non-finite text.
glm::dvec3 parseVec3(const std::string& text);

}  // namespace atelier
