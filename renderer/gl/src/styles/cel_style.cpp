// cel: toon shading with a band table and lines. The thesis's three cel variants are presets
// of it (styles/cel-thesis-*.json); the defaults are the improved look.
#include "atelier/core/error.hpp"
#include "band_uniforms.hpp"
#include "outline_pass.hpp"
#include "style.hpp"

namespace atelier {

void renderCel(StyleContext& c, const ParamSet& p) {
  const BandTable bands = bandTableFromParams("cel", p);
  const std::string outline = p.choice("outline");
  const std::string spec = p.choice("specular");
  const unsigned outputs = (outline == "none" || outline == "facing") ? kGColor
                           : outline == "band"                        ? kGColor | kGSurface
                                                                      : kGColor | kGNormalDepth;
  gl::ShaderSource shader("cel.frag", bandDefines(bands));
  shader.defines.insert(shader.defines.end(), {{"CEL_TINT", p.choice("shading") == "tint" ? 1 : 0},
                                               {"CEL_SPECULAR", spec == "none"           ? 0
                                                                : spec == "phong"        ? 1
                                                                : spec == "phong_banded" ? 2
                                                                                         : 3},
                                               {"CEL_RIM", p.number("rim") > 0 ? 1 : 0},
                                               {"CEL_FACING", outline == "facing" ? 1 : 0}});
  const GBuffer g = c.drawScene(shader, outputs, [&](const gl::Program& prog) {
    setBandUniforms(prog, bands);
    prog.set("uTextureBlur", p.integer("texture_blur"));
    prog.set("uCelAmbient", p.number("ambient"));
    prog.set("uShadeColor", srgbToLinear(p.color("shade_color")));
    setNumbers(prog, p,
               {{"uSpecularScale", "specular_scale"},
                {"uSpecularSize", "specular_size"},
                {"uSpecularHardness", "specular_hardness"},
                {"uRim", "rim"},
                {"uRimWidth", "rim_width"}});
    prog.set("uRimColor", srgbToLinear(p.color("rim_color")));
    prog.set("uFacingThreshold", p.number("facing_threshold"));
    prog.set("uFacingColor", srgbToLinear(p.color("line_color")));
  });
  if (outputs == kGColor) {
    c.present(g.color);
    return;
  }
  EdgeSettings e;
  e.source = outline == "band"    ? EdgeSource::kBand
             : outline == "depth" ? EdgeSource::kDepth
                                  : EdgeSource::kGBuffer;
  e.method = p.choice("edge_method") == "minmax" ? EdgeMethod::kMinMax : EdgeMethod::kOpposite;
  e.threshold = p.number("edge_threshold");
  e.creaseDegrees = p.number("crease_angle");
  e.hard = e.source != EdgeSource::kGBuffer;  // the thesis's detectors threshold hard
  c.present(drawLines(c, g.color, detectEdges(c, g, e), lineSettings(c, p)));
}

}  // namespace atelier
