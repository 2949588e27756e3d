// pencil: hatching with tonal art maps and sketchy outlines on paper; the thesis's F5 as the
// pencil-thesis preset (shading thesis).
#include <cmath>

#include "outline_pass.hpp"
#include "style.hpp"

namespace atelier {

void renderPencil(StyleContext& c, const ParamSet& p) {
  const bool thesis = p.choice("shading") == "thesis";
  const gl::ShaderSource scene("pencil.frag",
                               {{"PENCIL_MODE", thesis ? 1 : 0},
                                {"PENCIL_SURFACE", p.choice("stroke_space") == "surface" ? 1 : 0}});
  const GBuffer g = c.drawScene(scene, kGColor | kGNormalDepth, [&](const gl::Program& prog) {
    c.bindProcedural(prog);
    prog.set("uStrokeAngle", p.number("stroke_angle") * M_PI / 180.0);
    const glm::dvec3 extent = c.scene().bounds.max - c.scene().bounds.min;
    prog.set("uFallbackAxis", extent.z <= extent.x ? glm::vec3(0, 0, 1) : glm::vec3(1, 0, 0));
    setNumbers(prog, p,
               {{"uStrokeScale", "stroke_scale"},
                {"uPaperLight", "paper_light"},
                {"uCrossFrom", "cross_from"},
                {"uContrast", "contrast"},
                {"uGrain", "grain"},
                {"uTint", "tint"},
                {"uDarkest", "darkest"}});
  });
  EdgeSettings e;
  e.creaseDegrees = p.number("crease_angle");
  const double width = c.scaledPixels(p.number("outline_width"), 1.0);
  // Strokes fade toward the outline's ends and run on past them (both up to 16 px).
  const double runOn = c.scaledPixels(p.number("outline_overshoot"), 0.0);
  const double fade = p.number("outline_taper");
  const GLuint mask = detectEdges(c, g, e);
  const GLuint edges =
      runOn > 0 || fade > 0
          ? findLineEnds(c, mask,
                         {.taperLengthPx = taperLength(width), .fade = fade, .runOnPx = runOn})
          : mask;
  const gl::ShaderSource lines(
      "pencil_lines.frag",
      {{"PENCIL_STROKES", p.integer("outline_strokes")}, {"PENCIL_DARK_STROKES", thesis ? 1 : 0}});
  c.present(c.pass(lines, {{"uColor", g.color}, {"uEdges", edges}}, GL_RGBA8,
                   [&](const gl::Program& prog) {
                     c.bindProcedural(prog);
                     prog.set("uWidth", width);
                     prog.set("uWobble", c.scaledPixels(p.number("outline_wobble"), 0.0));
                     setNumbers(prog, p,
                                {{"uPressure", "outline_pressure"},
                                 {"uGrain", "grain"},
                                 {"uDarkest", "darkest"},
                                 {"uPaperTone", "paper"}});
                   }));
}

}  // namespace atelier
