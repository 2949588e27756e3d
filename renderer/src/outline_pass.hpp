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
  // Weight (a fraction of widthPx, never under minWidthPx): silhouettes against the background
  // or far surfaces 1; contours over nearby surfaces down to depthWeight as their depth step
  // shrinks; creases and material boundaries creaseWeight.
  double minWidthPx = 1;
  double creaseWeight = 1;
  double depthWeight = 1;
  // Lines thin toward their ends by this share of their width (never under minWidthPx), over
  // taperLength(widthPx) pixels; 0 draws them at full width to the end.
  double taper = 0;
};

// Edge mask from the G-buffer (needs color, normalDepth and surface): r the strength, g the
// kind (0 a crease or material boundary; 0.5-1 a depth edge, 1 for the largest depth steps).
GLuint detectEdges(StyleContext& context, const GBuffer& g, const EdgeSettings& edges);
// The edge mask with where its lines end (line_ends.frag): r, g as the mask; b the taper, 1
// along a line and 0 at its ends over `taperLengthPx`; a the end's outward direction. Each of
// `overshootPx` passes extends every line one pixel past its ends (line_extend.frag).
GLuint findLineEnds(StyleContext& context, GLuint edgeMask, double taperLengthPx, int overshootPx);
// How far from its end a line of `widthPx` starts to taper: four widths, 4-32 pixels.
double taperLength(double widthPx);

// `color` with lines drawn along `edgeMask`.
GLuint drawLines(StyleContext& context, GLuint color, GLuint edgeMask, const LineSettings& lines);

// The common line parameters (style_schema.hpp's addLineParams) read back for a frame.
LineSettings lineSettings(const StyleContext& context, const ParamSet& params);

}  // namespace atelier
