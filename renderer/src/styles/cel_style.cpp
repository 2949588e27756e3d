// cel: toon shading with a band table and lines. The thesis's three cel variants are presets
// of it (styles/cel-thesis-*.json); the defaults are the improved look.
#include "atelier/error.hpp"
#include "band_uniforms.hpp"
#include "outline_pass.hpp"
#include "style.hpp"

namespace atelier {

namespace {

class CelStyle final : public Style {
 public:
  CelStyle() {
    info_ = {"cel",
             "Cel / toon",
             "Banded lighting with feathered edges, tinted shadows, stylised highlight, rim light "
             "and G-buffer outlines",
             {}};
    auto& p = info_.params;
    p.push_back(listParam("bands", {0.35, 0.7, 1.0}, 0, 1, 1, 8,
                          "Band values, darkest first (light intensity they map to)"));
    p.push_back(
        listParam("band_edges", {0.18, 0.55}, 0, 1, 0, 7,
                  "Edges between bands, ascending (one fewer than bands; unused by nearest)"));
    p.push_back(enumParam("band_mode", "floor", {"floor", "threshold", "nearest"},
                          "floor: the band whose edge the intensity reaches (>=); threshold: "
                          "strictly above (>); nearest: the nearest band value"));
    p.push_back(numberParam("band_feather", 0.04, 0, 0.5, "",
                            "Width of the soft transition at each band edge (0 = hard)"));
    p.push_back(enumParam(
        "shading", "tint", {"darken", "tint"},
        "darken: colour x band; tint: shadows move towards shade_color instead of black"));
    p.push_back(
        colorParam("shade_color", {0.36f, 0.34f, 0.52f}, "Colour the shadows take (shading tint)"));
    p.push_back(numberParam("ambient", 0.0, 0, 1, "", "Ambient added to every band"));
    p.push_back(integerParam("texture_blur", 1, 0, 8, "texels",
                             "Box-blur radius applied to textures to strip detail"));
    p.push_back(enumParam(
        "specular", "stylized", {"none", "phong", "phong_banded", "stylized"},
        "Highlight: none, Phong, Phong x band (thesis 2), or a hard-edged stylised spot"));
    p.push_back(numberParam("specular_scale", 0.8, 0, 2, "", "Highlight strength"));
    p.push_back(numberParam("specular_size", 0.35, 0, 1, "", "Stylised highlight size"));
    p.push_back(
        numberParam("specular_hardness", 0.8, 0, 1, "", "Stylised highlight edge hardness"));
    p.push_back(numberParam("rim", 0.25, 0, 1, "", "Rim light strength"));
    p.push_back(numberParam("rim_width", 0.3, 0, 1, "",
                            "Rim light width (fraction of the silhouette-facing range)"));
    p.push_back(colorParam("rim_color", {1.0f, 1.0f, 1.0f}, "Rim light colour"));
    p.push_back(
        enumParam("outline", "gbuffer", {"none", "facing", "band", "depth", "gbuffer"},
                  "Lines: none; facing (darken back-turning faces, thesis 1); band (edges of the "
                  "banded diffuse, thesis 2); depth (thesis 3); gbuffer (depth + normals + ids)"));
    p.push_back(enumParam("edge_method", "opposite", {"opposite", "minmax"},
                          "Edge detector for band/depth outlines: opposite-pixel difference or "
                          "min/max of the 3x3 neighbourhood"));
    p.push_back(numberParam("edge_threshold", 0.12, 0.001, 2, "",
                            "Edge threshold: band-value difference (band), depth step in bounding "
                            "radii (depth), relative depth step (gbuffer)"));
    p.push_back(
        numberParam("crease_angle", 45, 1, 180, "deg",
                    "gbuffer outlines: normals turning by more than this draw a crease line"));
    p.push_back(
        numberParam("facing_threshold", 0.25, -1, 1, "",
                    "facing outlines: faces with N.V below this are painted in line_color"));
    addLineParams(p, 2.5, "darker", {0.0f, 0.0f, 0.0f});
  }

  void render(StyleContext& c, const ParamSet& p) const override {
    const BandTable bands = bandTableFromParams("cel", p);
    const std::string outline = p.choice("outline");
    const std::string spec = p.choice("specular");
    const unsigned outputs = (outline == "none" || outline == "facing") ? kGColor
                             : outline == "band"                        ? kGColor | kGSurface
                                                                        : kGColor | kGNormalDepth;
    gl::ShaderSource shader("cel.frag", bandDefines(bands));
    shader.defines.insert(shader.defines.end(),
                          {{"CEL_TINT", p.choice("shading") == "tint" ? 1 : 0},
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
};

}  // namespace

std::unique_ptr<Style> makeCelStyle() {
  return std::make_unique<CelStyle>();
}

}  // namespace atelier
