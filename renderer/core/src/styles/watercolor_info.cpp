// The watercolor style's name, description and parameter schema (GL-free: atelier_core).
#include "atelier/core/style_schema.hpp"

namespace atelier {

StyleInfo watercolorStyleInfo() {
  StyleInfo info{"watercolor",
                 "Watercolor",
                 "Soft bands, generalized-Kuwahara abstraction, pigment turbulence and dispersion, "
                 "edge darkening, bleeding, wobble, granulation and paper",
                 {}};
  auto& p = info.params;
  p.push_back(listParam("bands", {0.45, 0.75, 1.0}, 0, 1, 1, 8,
                        "Band values, darkest first; the darkest is a shade, not black"));
  p.push_back(listParam("band_edges", {0.3, 0.65}, 0, 1, 0, 7, "Edges between bands"));
  p.push_back(numberParam("band_feather", 0.12, 0, 0.5, "", "Softness of band transitions"));
  p.push_back(colorParam("shade_color", {0.45f, 0.42f, 0.7f}, "Hue the shadows take"));
  p.push_back(numberParam("shade_mix", 0.5, 0, 1, "", "How much shadows take shade_color"));
  p.push_back(numberParam("paper_light", 1.06, 0.5, 2, "",
                          "Lighting (ambient + N.L + highlight) from which the wash thins to "
                          "bare paper; 2: never"));
  p.push_back(colorParam("grey_pigment", {0.78f, 0.6f, 0.4f},
                         "The wash a grey, untextured surface is painted in (raw sienna)"));
  p.push_back(numberParam("grey_palette", 0.8, 0, 1, "",
                          "How much grey surfaces take grey_pigment (0: they stay grey)"));
  p.push_back(integerParam("texture_blur", 2, 0, 8, "texels",
                           "Box-blur radius on textures (tiny detail cannot be painted)"));
  p.push_back(enumParam(
      "abstraction", "generalized", {"none", "kuwahara", "generalized"},
      "kuwahara: the thesis's square filter; generalized: 8 smooth sectors, no block artefacts"));
  p.push_back(numberParam("abstraction_radius", 6, 1, 16, "px",
                          "Abstraction radius at a 1080-pixel-high image"));
  p.push_back(
      numberParam("bleed", 0.6, 0, 1, "", "Colour bleeding (wet-in-wet) across some band borders"));
  p.push_back(numberParam("bleed_radius", 8, 1, 40, "px", "How far colours bleed (at 1080 px)"));
  p.push_back(numberParam("turbulence", 0.5, 0, 1, "", "Low-frequency pigment density variation"));
  p.push_back(
      numberParam("dispersion", 0.25, 0, 1, "", "High-frequency pigment density variation"));
  p.push_back(numberParam("edge_darkening", 1.2, 0, 2, "",
                          "Pigment pooling along the boundary of each wash (strength)"));
  p.push_back(numberParam("edge_width", 8, 1, 24, "px",
                          "Width of the pooled pigment along a wash's boundary (at 1080 px)"));
  p.push_back(numberParam("gaps", 0.5, 0, 1, "",
                          "Threads of paper left, or darker overlaps, where two washes meet"));
  p.push_back(numberParam("dry_brush", 0.3, 0, 1, "",
                          "The brush skipping the paper's peaks near a wash's edge"));
  p.push_back(
      numberParam("wobble", 2.5, 0, 6, "px", "Distortion by the paper's gradient (at 1080 px)"));
  p.push_back(
      numberParam("granulation", 0.5, 0, 1, "", "Pigment settling into the paper's valleys"));
  p.push_back(numberParam("dilution", 0.25, 0, 0.9, "",
                          "Water in the wash: lighter, more transparent colour"));
  p.push_back(
      numberParam("paper", 0.7, 0, 1, "", "Strength of the paper texture over the whole image"));
  p.push_back(
      colorParam("paper_color", {0.98f, 0.96f, 0.9f}, "Paper colour (multiplies the background)"));
  groupParams(p, "Washes", {"bands", "shade_color", "shade_mix", "paper_light"},
              {"band_edges", "band_feather"});
  groupParams(p, "Pigment", {"grey_pigment", "dilution"},
              {"grey_palette", "texture_blur", "abstraction", "abstraction_radius"});
  groupParams(p, "Effects", {"edge_darkening", "granulation", "turbulence", "bleed", "wobble"},
              {"edge_width", "gaps", "dry_brush", "bleed_radius", "dispersion"});
  groupParams(p, "Paper", {"paper", "paper_color"});
  return info;
}

}  // namespace atelier
