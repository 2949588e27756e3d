// watercolor: soft bands, edge-preserving abstraction and the paint effects on paper; the
// thesis's F6 as the watercolor-thesis preset (square Kuwahara, effects off).
#include <algorithm>
#include <cmath>

#include "atelier/core/error.hpp"
#include "band_uniforms.hpp"
#include "style.hpp"

namespace atelier {

void renderWatercolor(StyleContext& c, const ParamSet& p) {
  const BandTable bands = bandTableFromParams("watercolor", p);
  const gl::ShaderSource shader("watercolor.frag", bandDefines(bands));
  const GBuffer g = c.drawScene(shader, kGColor, [&](const gl::Program& prog) {
    setBandUniforms(prog, bands);
    prog.set("uTextureBlur", p.integer("texture_blur"));
    prog.set("uShadeColor", srgbToLinear(p.color("shade_color")));
    prog.set("uShadeMix", p.number("shade_mix"));
    prog.set("uPaperLight", p.number("paper_light"));
    prog.set("uGreyPigment", srgbToLinear(p.color("grey_pigment")));
    prog.set("uGreyPalette", p.number("grey_palette"));
  });
  GLuint color = g.color;
  const std::string abstraction = p.choice("abstraction");
  const int radius =
      static_cast<int>(std::lround(c.scaledPixels(p.number("abstraction_radius"), 1.0)));
  if (abstraction == "kuwahara") {
    color = c.pass("kuwahara_square.frag", {{"uInput", color}}, GL_RGBA8,
                   [&](const gl::Program& prog) { prog.set("uRadius", radius); });
  } else if (abstraction == "generalized") {
    color = c.pass("kuwahara_generalized.frag", {{"uInput", color}}, GL_RGBA8,
                   [&](const gl::Program& prog) {
                     prog.set("uRadius", radius);
                     // Past 4 px the window is sampled on a sparse grid: 2048-pixel images
                     // went from 529 taps per pixel (10.6 s) to at most 81.
                     prog.set("uStep", std::max(1, (radius + 3) / 4));
                     prog.set("uSharpness", 8.0);
                   });
  }
  // A separable box blur of the abstracted colour over `param` px (at 1080 lines).
  const auto blurred = [&](const char* param) {
    const int radius =
        std::max(1, static_cast<int>(std::lround(c.scaledPixels(p.number(param), 1.0))));
    const GLuint h =
        c.pass("blur_box.frag", {{"uInput", color}}, GL_RGBA8, [&](const gl::Program& prog) {
          prog.set("uDirection", glm::vec2(1, 0));
          prog.set("uRadius", radius);
        });
    return c.pass("blur_box.frag", {{"uInput", h}}, GL_RGBA8, [&](const gl::Program& prog) {
      prog.set("uDirection", glm::vec2(0, 1));
      prog.set("uRadius", radius);
    });
  };
  const GLuint bleedBlur = blurred("bleed_radius");
  // The edge effects' own blur (two more passes) only when one of them is on or it differs.
  const bool edges =
      p.number("edge_darkening") > 0 || p.number("gaps") > 0 || p.number("dry_brush") > 0;
  const GLuint edgeBlur = edges && p.number("edge_width") != p.number("bleed_radius")
                              ? blurred("edge_width")
                              : bleedBlur;
  c.present(c.pass("watercolor_pigment.frag",
                   {{"uInput", color}, {"uBlurred", bleedBlur}, {"uEdgeBlur", edgeBlur}}, GL_RGBA8,
                   [&](const gl::Program& prog) {
                     c.bindProcedural(prog);
                     prog.set("uPaperColor", p.color("paper_color"));
                     prog.set("uPoolColor", p.color("shade_color"));
                     prog.set("uWobble", c.scaledPixels(p.number("wobble"), 0.0));
                     setNumbers(prog, p,
                                {{"uBleed", "bleed"},
                                 {"uTurbulence", "turbulence"},
                                 {"uDispersion", "dispersion"},
                                 {"uEdgeDarkening", "edge_darkening"},
                                 {"uGranulation", "granulation"},
                                 {"uPaperStrength", "paper"},
                                 {"uDilution", "dilution"},
                                 {"uGaps", "gaps"},
                                 {"uDryBrush", "dry_brush"}});
                   }));
}

}  // namespace atelier
