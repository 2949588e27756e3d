// The phong style's name, description and parameter schema (GL-free: atelier_core).
#include "atelier/core/style_schema.hpp"

namespace atelier {

StyleInfo phongStyleInfo() {
  StyleInfo info{"phong",
                 "Phong",
                 "Ambient + Lambert diffuse + Phong specular (the thesis's F1 reference look)",
                 {}};
  info.params.push_back(
      numberParam("specular", 1.0, 0, 4, "", "Multiplies the material's specular colour"));
  info.params.push_back(boolParam("texture", true, "Use the model's base-colour textures"));
  // 0.45: on white, the line's pixels are ~140 of 255, a thin grey rim: enough to find a white
  // model's lit top face, faint enough not to read as a drawn outline (cel's job).
  info.params.push_back(numberParam("outline", 0.45, 0, 1, "",
                                    "Opacity of a one-pixel line around the silhouette, so that a "
                                    "model the background's colour stays visible; 0: none"));
  groupParams(info.params, "Shading", {"specular", "texture"});
  groupParams(info.params, "Lines", {"outline"});
  return info;
}

}  // namespace atelier
