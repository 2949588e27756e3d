// The pencil style's name, description and parameter schema (GL-free: atelier_core).
#include "atelier/core/style_schema.hpp"

namespace atelier {

StyleInfo pencilStyleInfo() {
  StyleInfo info{"pencil",
                 "Pencil sketch",
                 "Threshold hatching that follows the form and the light: paper in the lights, "
                 "strokes building tone, cross-hatching only in the darks; sketchy outlines, "
                 "paper grain; never pure black",
                 {}};
  auto& p = info.params;
  p.push_back(enumParam("shading", "hatching", {"hatching", "thesis"},
                        "hatching: tonal art map with continuous tone; thesis: stroke texture as "
                        "diffuse, dark strokes for black areas (F5)"));
  p.push_back(enumParam("stroke_space", "surface", {"surface", "screen"},
                        "surface: strokes follow the form (fixed on it as the camera moves); "
                        "screen: straight strokes at stroke_angle"));
  p.push_back(
      numberParam("stroke_angle", 45, -90, 90, "deg", "Hatching direction (screen strokes)"));
  p.push_back(numberParam("stroke_scale", 1.0, 0.25, 4, "", "Stroke length and spacing"));
  p.push_back(numberParam("paper_light", 0.85, 0.3, 1, "",
                          "Lighting (ambient + N.L) from which the surface is left as paper; up to "
                          "0.3 lower for near-white materials (their lit faces stay paper)"));
  p.push_back(numberParam("cross_from", 0.55, 0, 1, "",
                          "Darkness (0 paper .. 1 deepest shadow) where cross-hatching starts"));
  p.push_back(
      numberParam("contrast", 1.0, 0.2, 3, "", "Tone contrast: above 1 darkens the midtones"));
  p.push_back(numberParam("grain", 0.5, 0, 1, "", "How much the paper tooth breaks the graphite"));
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
  p.push_back(numberParam(
      "outline_taper", 0.7, 0, 1, "",
      "How much outline strokes fade toward their ends, as a lifted pencil (within 8 px)"));
  p.push_back(numberParam("outline_overshoot", 6, 0, 16, "px",
                          "How far outline strokes run on past where the outline ends, at a "
                          "1080-pixel-high image (a quick hand's overshoot; at most 8 px)"));
  p.push_back(numberParam("crease_angle", 50, 1, 180, "deg",
                          "Normals turning by more than this draw a line"));
  p.push_back(numberParam("paper", 0.6, 0, 1, "", "How much the paper's grain shades the sheet"));
  groupParams(p, "Tone", {"shading", "paper_light", "cross_from", "contrast"}, {"darkest"});
  groupParams(p, "Strokes", {"stroke_space", "stroke_scale"}, {"stroke_angle"});
  groupParams(
      p, "Outlines", {"outline_strokes", "outline_width"},
      {"outline_wobble", "outline_pressure", "outline_taper", "outline_overshoot", "crease_angle"});
  groupParams(p, "Paper", {"paper", "grain"}, {"tint"});
  return info;
}

}  // namespace atelier
