// The gooch style's name, description and parameter schema (GL-free: atelier_core).
#include "atelier/core/style_schema.hpp"

namespace atelier {

StyleInfo goochStyleInfo() {
  StyleInfo info{
      "gooch",
      "Gooch technical illustration",
      "Cool-to-warm tone shading (Gooch et al. 1998) with black silhouette and crease lines",
      {}};
  auto& p = info.params;
  p.push_back(colorParam("cool", {0.0f, 0.0f, 0.55f},
                         "Cool colour for surfaces facing away from the light (k_blue)"));
  p.push_back(colorParam("warm", {0.45f, 0.45f, 0.0f},
                         "Warm colour for surfaces facing the light (k_yellow)"));
  p.push_back(numberParam("alpha", 0.25, 0, 1, "", "Share of the surface colour in the cool tone"));
  p.push_back(numberParam("beta", 0.55, 0, 1, "", "Share of the surface colour in the warm tone"));
  p.push_back(numberParam("highlight", 0.6, 0, 1, "", "White highlight strength"));
  p.push_back(numberParam("crease_angle", 50, 1, 180, "deg",
                          "Normals turning by more than this draw a crease line"));
  addLineParams(p, 2.0, "color", {0.0f, 0.0f, 0.0f});
  groupParams(p, "Shading", {"cool", "warm", "alpha", "beta", "highlight"});
  groupParams(p, "Lines", {}, {"crease_angle"});
  return info;
}

}  // namespace atelier
