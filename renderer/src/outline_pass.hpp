#pragma once
// The shared line library: edge detection over the G-buffer and line drawing over a colour.
#include "style.hpp"

namespace atelier {

enum class EdgeSource { kBand = 0, kDepth = 1, kGBuffer = 2 };
enum class EdgeMethod { kOpposite = 0, kMinMax = 1 };

struct EdgeSettings {
  EdgeSource source = EdgeSource::kGBuffer;
  EdgeMethod method = EdgeMethod::kOpposite;  // kBand / kDepth only
  double threshold = 0.05;
  double creaseDegrees = 40;  // kGBuffer only
  bool hard = false;
};

struct LineSettings {
  double widthPx = 2;  // at the output size
  glm::vec3 color{0.0f};
  bool darkerShade = false;
  double darken = 0.35;
  double opacity = 1.0;
};

// Edge mask (r channel) from the G-buffer (needs color, normalDepth and surface).
GLuint detectEdges(StyleContext& context, const GBuffer& g, const EdgeSettings& edges);
// `color` with lines drawn along `edgeMask`.
GLuint drawLines(StyleContext& context, GLuint color, GLuint edgeMask, const LineSettings& lines);

// Declares the common line parameters (line_width, line_min_width, line_color, line_mode,
// line_darken) into `params` and reads them back into LineSettings for a frame.
void addLineParams(std::vector<ParamSpec>& params, double width, const std::string& mode,
                   glm::vec3 color);
LineSettings lineSettings(const StyleContext& context, const ParamSet& params);

}  // namespace atelier
