// The cel style's name, description and parameter schema (GL-free: atelier_core).
#include "atelier/core/style_schema.hpp"

#include <string>
#include <vector>

namespace atelier {

StyleInfo celStyleInfo() {
  StyleInfo info{
      "cel",
      "Cel / toon",
      "Banded lighting with feathered edges, tinted shadows, stylised highlight, rim light "
      "and G-buffer outlines",
      {}};
  auto& p = info.params;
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
  p.push_back(
      enumParam("shading", "tint", {"darken", "tint"},
                "darken: colour x band; tint: shadows move towards shade_color instead of black"));
  p.push_back(
      colorParam("shade_color", {0.36f, 0.34f, 0.52f}, "Colour the shadows take (shading tint)"));
  p.push_back(numberParam("ambient", 0.0, 0, 1, "", "Ambient added to every band"));
  p.push_back(integerParam("texture_blur", 1, 0, 8, "texels",
                           "Box-blur radius applied to textures to strip detail"));
  p.push_back(
      enumParam("specular", "stylized", {"none", "phong", "phong_banded", "stylized"},
                "Highlight: none, Phong, Phong x band (thesis 2), or a hard-edged stylised spot"));
  p.push_back(numberParam("specular_scale", 0.8, 0, 2, "", "Highlight strength"));
  p.push_back(numberParam("specular_size", 0.35, 0, 1, "", "Stylised highlight size"));
  p.push_back(numberParam("specular_hardness", 0.8, 0, 1, "", "Stylised highlight edge hardness"));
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
  p.push_back(numberParam("facing_threshold", 0.25, -1, 1, "",
                          "facing outlines: faces with N.V below this are painted in line_color"));
  addLineParams(p, 2.5, "darker", {0.0f, 0.0f, 0.0f});
  // What each choice uses (cel_style.cpp): edge outlines draw lines; facing paints back-turning
  // faces in line_color and draws none; none draws nothing.
  const std::vector<std::string> edgeOutlines = {"band", "depth", "gbuffer"};
  activeWhen(p, {"band_edges"}, {{{"band_mode", {"floor", "threshold"}}}});
  activeWhen(p, {"shade_color"}, {{{"shading", {"tint"}}}});
  activeWhen(p, {"specular_scale"}, {{{"specular", {"phong", "phong_banded", "stylized"}}}});
  activeWhen(p, {"specular_size", "specular_hardness"}, {{{"specular", {"stylized"}}}});
  activeWhen(p, {"edge_method"}, {{{"outline", {"band", "depth"}}}});
  activeWhen(p, {"edge_threshold"}, {{{"outline", edgeOutlines}}});
  activeWhen(p, {"crease_angle"}, {{{"outline", {"gbuffer"}}}});
  activeWhen(p, {"facing_threshold"}, {{{"outline", {"facing"}}}});
  activeWhen(p,
             {"line_width", "line_min_width", "line_mode", "line_crease_weight",
              "line_depth_weight", "line_taper"},
             {{{"outline", edgeOutlines}}});
  activeWhen(p, {"line_darken"}, {{{"outline", edgeOutlines}, {"line_mode", {"darker"}}}});
  activeWhen(p, {"line_color"},
             {{{"outline", {"facing"}}}, {{"outline", edgeOutlines}, {"line_mode", {"color"}}}});
  groupParams(p, "Bands", {"bands", "band_edges", "band_feather"}, {"band_mode"});
  groupParams(p, "Colour", {"shading", "shade_color", "ambient"}, {"texture_blur"});
  groupParams(p, "Highlight", {"specular", "specular_scale"},
              {"specular_size", "specular_hardness"});
  groupParams(p, "Rim light", {"rim", "rim_color"}, {"rim_width"});
  groupParams(p, "Lines", {"outline"},
              {"edge_method", "edge_threshold", "crease_angle", "facing_threshold"});
  return info;
}

}  // namespace atelier
