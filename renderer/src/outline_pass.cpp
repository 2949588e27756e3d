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
                GL_R8, [&](const gl::Program& p) {  // one channel: a quarter of the memory
                  p.set("uThreshold", e.threshold);
                  p.set("uCreaseCos", std::cos(e.creaseDegrees * M_PI / 180.0));
                });
}

GLuint drawLines(StyleContext& c, GLuint color, GLuint edgeMask, const LineSettings& l) {
  // Taps farther than this have zero weight (see outline.frag).
  const int reach = std::max(0, static_cast<int>(std::ceil(0.5 * l.widthPx - 0.5)));
  const gl::ShaderSource shader(
      "outline.frag", {{"OUTLINE_REACH", reach}, {"OUTLINE_DARKER", l.darkerShade ? 1 : 0}});
  return c.pass(shader, {{"uColor", color}, {"uEdges", edgeMask}}, GL_RGBA8,
                [&](const gl::Program& p) {
                  p.set("uWidth", l.widthPx);
                  p.set("uLineColor", l.color);
                  p.set("uDarken", l.darken);
                  p.set("uOpacity", l.opacity);
                });
}

void addLineParams(std::vector<ParamSpec>& params, double width, const std::string& mode,
                   glm::vec3 color) {
  params.push_back(numberParam(
      "line_width", width, 0, 24, "px",
      "Line width in pixels at a 1080-pixel-high image; scales with the output height"));
  params.push_back(numberParam("line_min_width", 1.0, 0.5, 8, "px",
                               "Lines are never thinner than this, however small the image"));
  params.push_back(
      enumParam("line_mode", mode, {"color", "darker"},
                "color: lines in line_color; darker: a darker shade of the region they border"));
  params.push_back(colorParam("line_color", color, "Line colour (line_mode color)"));
  params.push_back(
      numberParam("line_darken", 0.35, 0, 1, "",
                  "Brightness of the darker shade relative to the region (line_mode darker)"));
}

LineSettings lineSettings(const StyleContext& c, const ParamSet& p) {
  LineSettings l;
  l.widthPx = c.scaledPixels(p.number("line_width"), p.number("line_min_width"));
  l.color = p.color("line_color");
  l.darkerShade = p.choice("line_mode") == "darker";
  l.darken = p.number("line_darken");
  return l;
}

}  // namespace atelier
