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
struct LineEndSettings {
  double taperLengthPx = 8;  // how far from an end a line starts to taper (at most 8)
  double fade = 0;           // share of its strength a line loses at its end
  double runOnPx = 0;        // how far a line runs on past its end (at most 8)
  bool widthTaper = false;   // keep b, the taper, for a line pass that narrows by it
};

// The edge mask with its lines' ends worked in (line_ends, line_end_cells, line_runon.frag):
// r the strength (faded by `fade` toward each end, with run-ons past the ends), g the kind, and
// with widthTaper b the taper, 1 along a line and 0 at its end (else RG8: half the reads). A
// closed outline has no ends. One end per 16x16 block is kept (the outermost); others in the
// same block get neither taper nor run-on.
GLuint findLineEnds(StyleContext& context, GLuint edgeMask, const LineEndSettings& settings);
// How far from its end a line of `widthPx` starts to taper: four widths, 4-8 pixels.
double taperLength(double widthPx);

// `color` with lines drawn along `edgeMask`.
GLuint drawLines(StyleContext& context, GLuint color, GLuint edgeMask, const LineSettings& lines);

// The common line parameters (style_schema.hpp's addLineParams) read back for a frame.
LineSettings lineSettings(const StyleContext& context, const ParamSet& params);

}  // namespace atelier
