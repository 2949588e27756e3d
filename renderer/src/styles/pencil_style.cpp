// pencil: hatching with tonal art maps and sketchy outlines on paper; the thesis's F5 as the
// pencil-thesis preset (shading thesis).
#include <cmath>

#include "outline_pass.hpp"
#include "style.hpp"

namespace atelier {

namespace {

class PencilStyle final : public Style {
 public:
  PencilStyle() {
    info_ = {"pencil",
             "Pencil sketch",
             "Hatching from a nested tonal art map (cross-hatched in the darks), sketchy "
             "multi-stroke outlines, paper grain; never pure black",
             {}};
    auto& p = info_.params;
    p.push_back(enumParam("shading", "hatching", {"hatching", "thesis"},
                          "hatching: tonal art map with continuous tone; thesis: stroke texture as "
                          "diffuse, dark strokes for black areas (F5)"));
    p.push_back(enumParam("stroke_space", "screen", {"screen", "surface"},
                          "Strokes fixed on the screen, or on the surface (follow the form)"));
    p.push_back(
        numberParam("stroke_angle", 45, -90, 90, "deg", "Hatching direction (screen strokes)"));
    p.push_back(numberParam("stroke_scale", 1.0, 0.25, 4, "", "Stroke length and spacing"));
    p.push_back(
        numberParam("contrast", 1.0, 0.2, 3, "", "Tone contrast: above 1 darkens the midtones"));
    p.push_back(
        numberParam("grain", 0.5, 0, 1, "", "How much the paper tooth breaks the graphite"));
    p.push_back(numberParam("tint", 0.0, 0, 1, "",
                            "0 greyscale graphite; 1 coloured pencils in the model's colours"));
    p.push_back(numberParam("darkest", 0.18, 0.05, 0.6, "",
                            "Darkest graphite value (pencil never reaches black)"));
    p.push_back(integerParam("outline_strokes", 3, 0, 4, "",
                             "Overlapping strokes per outline (0 = no outlines)"));
    p.push_back(numberParam("outline_wobble", 1.5, 0, 6, "px",
                            "How far outline strokes wander from the edge"));
    p.push_back(numberParam("outline_pressure", 0.55, 0, 1, "", "Darkness of one outline stroke"));
    p.push_back(numberParam("outline_width", 2.0, 0.5, 12, "px",
                            "Outline stroke width at a 1080-pixel-high image"));
    p.push_back(numberParam("crease_angle", 50, 1, 180, "deg",
                            "Normals turning by more than this draw a line"));
    p.push_back(numberParam("paper", 0.6, 0, 1, "", "How much the paper's grain shades the sheet"));
  }

  void render(StyleContext& c, const ParamSet& p) const override {
    const bool thesis = p.choice("shading") == "thesis";
    const gl::ShaderSource scene(
        "pencil.frag", {{"PENCIL_MODE", thesis ? 1 : 0},
                        {"PENCIL_SURFACE", p.choice("stroke_space") == "surface" ? 1 : 0}});
    const GBuffer g = c.drawScene(scene, kGColor | kGNormalDepth, [&](const gl::Program& prog) {
      c.bindProcedural(prog);
      prog.set("uStrokeAngle", p.number("stroke_angle") * M_PI / 180.0);
      setNumbers(prog, p,
                 {{"uStrokeScale", "stroke_scale"},
                  {"uContrast", "contrast"},
                  {"uGrain", "grain"},
                  {"uTint", "tint"},
                  {"uDarkest", "darkest"}});
    });
    EdgeSettings e;
    e.creaseDegrees = p.number("crease_angle");
    const GLuint edges = detectEdges(c, g, e);
    const gl::ShaderSource lines("pencil_lines.frag",
                                 {{"PENCIL_STROKES", p.integer("outline_strokes")},
                                  {"PENCIL_DARK_STROKES", thesis ? 1 : 0}});
    c.present(c.pass(lines, {{"uColor", g.color}, {"uEdges", edges}}, GL_RGBA8,
                     [&](const gl::Program& prog) {
                       c.bindProcedural(prog);
                       prog.set("uWidth", c.scaledPixels(p.number("outline_width"), 1.0));
                       prog.set("uWobble", c.scaledPixels(p.number("outline_wobble"), 0.0));
                       setNumbers(prog, p,
                                  {{"uPressure", "outline_pressure"},
                                   {"uGrain", "grain"},
                                   {"uDarkest", "darkest"},
                                   {"uPaperTone", "paper"}});
                     }));
  }
};

}  // namespace

std::unique_ptr<Style> makePencilStyle() {
  return std::make_unique<PencilStyle>();
}

}  // namespace atelier
