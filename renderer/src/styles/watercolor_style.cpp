// watercolor: soft bands, edge-preserving abstraction and the paint effects on paper; the
// thesis's F6 as the watercolor-thesis preset (square Kuwahara, effects off).
#include <algorithm>
#include <cmath>

#include "atelier/error.hpp"
#include "band_uniforms.hpp"
#include "style.hpp"

namespace atelier {

namespace {

class WatercolorStyle final : public Style {
 public:
  WatercolorStyle() {
    info_ = {"watercolor",
             "Watercolor",
             "Soft bands, generalized-Kuwahara abstraction, pigment turbulence and dispersion, "
             "edge darkening, bleeding, wobble, granulation and paper",
             {}};
    auto& p = info_.params;
    p.push_back(listParam("bands", {0.45, 0.75, 1.0}, 0, 1, 1, 8,
                          "Band values, darkest first; the darkest is a shade, not black"));
    p.push_back(listParam("band_edges", {0.3, 0.65}, 0, 1, 0, 7, "Edges between bands"));
    p.push_back(numberParam("band_feather", 0.12, 0, 0.5, "", "Softness of band transitions"));
    p.push_back(colorParam("shade_color", {0.45f, 0.42f, 0.7f}, "Hue the shadows take"));
    p.push_back(numberParam("shade_mix", 0.5, 0, 1, "", "How much shadows take shade_color"));
    p.push_back(integerParam("texture_blur", 2, 0, 8, "texels",
                             "Box-blur radius on textures (tiny detail cannot be painted)"));
    p.push_back(enumParam(
        "abstraction", "generalized", {"none", "kuwahara", "generalized"},
        "kuwahara: the thesis's square filter; generalized: 8 smooth sectors, no block artefacts"));
    p.push_back(numberParam("abstraction_radius", 6, 1, 16, "px",
                            "Abstraction radius at a 1080-pixel-high image"));
    p.push_back(numberParam("bleed", 0.6, 0, 1, "", "Colour bleeding across band borders"));
    p.push_back(numberParam("bleed_radius", 8, 1, 40, "px", "How far colours bleed (at 1080 px)"));
    p.push_back(
        numberParam("turbulence", 0.5, 0, 1, "", "Low-frequency pigment density variation"));
    p.push_back(
        numberParam("dispersion", 0.35, 0, 1, "", "High-frequency pigment density variation"));
    p.push_back(
        numberParam("edge_darkening", 1.2, 0, 2, "", "Pigment gathering at the edges of washes"));
    p.push_back(
        numberParam("wobble", 2.5, 0, 6, "px", "Distortion by the paper's gradient (at 1080 px)"));
    p.push_back(
        numberParam("granulation", 0.5, 0, 1, "", "Pigment settling into the paper's valleys"));
    p.push_back(numberParam("dilution", 0.25, 0, 0.9, "",
                            "Water in the wash: lighter, more transparent colour"));
    p.push_back(
        numberParam("paper", 0.7, 0, 1, "", "Strength of the paper texture over the whole image"));
    p.push_back(colorParam("paper_color", {0.98f, 0.96f, 0.9f},
                           "Paper colour (multiplies the background)"));
  }

  void render(StyleContext& c, const ParamSet& p) const override {
    const BandTable bands = bandTableFromParams("watercolor", p);
    const gl::ShaderSource shader("watercolor.frag", bandDefines(bands));
    const GBuffer g = c.drawScene(shader, kGColor, [&](const gl::Program& prog) {
      setBandUniforms(prog, bands);
      prog.set("uTextureBlur", p.integer("texture_blur"));
      prog.set("uShadeColor", srgbToLinear(p.color("shade_color")));
      prog.set("uShadeMix", p.number("shade_mix"));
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
    const int bleedRadius =
        std::max(1, static_cast<int>(std::lround(c.scaledPixels(p.number("bleed_radius"), 1.0))));
    const GLuint blurH =
        c.pass("blur_box.frag", {{"uInput", color}}, GL_RGBA8, [&](const gl::Program& prog) {
          prog.set("uDirection", glm::vec2(1, 0));
          prog.set("uRadius", bleedRadius);
        });
    const GLuint blurred =
        c.pass("blur_box.frag", {{"uInput", blurH}}, GL_RGBA8, [&](const gl::Program& prog) {
          prog.set("uDirection", glm::vec2(0, 1));
          prog.set("uRadius", bleedRadius);
        });
    c.present(c.pass("watercolor_pigment.frag", {{"uInput", color}, {"uBlurred", blurred}},
                     GL_RGBA8, [&](const gl::Program& prog) {
                       c.bindProcedural(prog);
                       prog.set("uPaperColor", p.color("paper_color"));
                       prog.set("uWobble", c.scaledPixels(p.number("wobble"), 0.0));
                       setNumbers(prog, p,
                                  {{"uBleed", "bleed"},
                                   {"uTurbulence", "turbulence"},
                                   {"uDispersion", "dispersion"},
                                   {"uEdgeDarkening", "edge_darkening"},
                                   {"uGranulation", "granulation"},
                                   {"uPaperStrength", "paper"},
                                   {"uDilution", "dilution"}});
                     }));
  }
};

}  // namespace

std::unique_ptr<Style> makeWatercolorStyle() {
  return std::make_unique<WatercolorStyle>();
}

}  // namespace atelier
