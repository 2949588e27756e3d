#include "outline_pass.hpp"

#include <algorithm>
#include <cmath>

namespace atelier {

GLuint detectEdges(StyleContext& c, const GBuffer& g, const EdgeSettings& e) {
  const gl::ShaderSource shader("edges.frag", {{"EDGE_SOURCE", static_cast<int>(e.source)},
                                               {"EDGE_METHOD", static_cast<int>(e.method)},
                                               {"EDGE_HARD", e.hard ? 1 : 0}});
  return c.pass(shader,
                {{"uColor", g.color}, {"uNormalDepth", g.normalDepth}, {"uSurface", g.surface}},
                GL_RG8, [&](const gl::Program& p) {  // strength and kind: half the memory of RGBA
                  p.set("uThreshold", e.threshold);
                  p.set("uCreaseCos", std::cos(e.creaseDegrees * M_PI / 180.0));
                });
}

GLuint findLineEnds(StyleContext& c, GLuint edgeMask, const LineEndSettings& s) {
  // Each pixel looks for ends in its 2x2 nearest cells: every end within half a cell.
  constexpr int kCell = 16, kReach = kCell / 2;
  const GLuint ends =
      c.pass(gl::ShaderSource("line_ends.frag", {}), {{"uEdges", edgeMask}}, GL_RGBA8);
  const GLuint cells = c.pass(
      gl::ShaderSource("line_end_cells.frag", {{"CELL", kCell}}), {{"uEnds", ends}}, GL_RGBA16F,
      [&](const gl::Program& p) { p.set("uFullSize", glm::vec2(c.width(), c.height())); }, kCell);
  return c.pass(gl::ShaderSource("line_runon.frag", {{"CELL", kCell}}),
                {{"uEnds", ends}, {"uCells", cells}}, s.widthTaper ? GL_RGBA8 : GL_RG8,
                [&](const gl::Program& p) {
                  p.set("uTaperLength", std::clamp(s.taperLengthPx, 1.0, double{kReach}));
                  p.set("uFade", s.fade);
                  p.set("uRunOn", std::clamp(s.runOnPx, 0.0, double{kReach}));
                });
}

double taperLength(double widthPx) {
  return std::clamp(4.0 * widthPx, 4.0, 8.0);
}

GLuint drawLines(StyleContext& c, GLuint color, GLuint edgeMask, const LineSettings& l) {
  // Taps farther than this have zero weight (see outline.frag).
  const int reach = std::max(0, static_cast<int>(std::ceil(0.5 * l.widthPx - 0.5)));
  const bool taper = l.taper > 0;
  if (taper)
    edgeMask =
        findLineEnds(c, edgeMask, {.taperLengthPx = taperLength(l.widthPx), .widthTaper = true});
  const gl::ShaderSource shader("outline.frag", {{"OUTLINE_REACH", reach},
                                                 {"OUTLINE_DARKER", l.darkerShade ? 1 : 0},
                                                 {"OUTLINE_TAPER", taper ? 1 : 0}});
  return c.pass(shader, {{"uColor", color}, {"uEdges", edgeMask}}, GL_RGBA8,
                [&](const gl::Program& p) {
                  p.set("uWidth", l.widthPx);
                  p.set("uLineColor", l.color);
                  p.set("uDarken", l.darken);
                  p.set("uOpacity", l.opacity);
                  p.set("uMinWidth", l.minWidthPx);
                  p.set("uCreaseWeight", l.creaseWeight);
                  p.set("uDepthWeight", l.depthWeight);
                  p.set("uTaper", l.taper);
                });
}

LineSettings lineSettings(const StyleContext& c, const ParamSet& p) {
  LineSettings l;
  l.widthPx = c.scaledPixels(p.number("line_width"), p.number("line_min_width"));
  l.minWidthPx = std::min(l.widthPx, p.number("line_min_width"));
  l.creaseWeight = p.number("line_crease_weight");
  l.depthWeight = p.number("line_depth_weight");
  l.taper = p.number("line_taper");
  l.color = p.color("line_color");
  l.darkerShade = p.choice("line_mode") == "darker";
  l.darken = p.number("line_darken");
  return l;
}

}  // namespace atelier
