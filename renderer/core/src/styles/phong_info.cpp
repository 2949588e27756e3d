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
  groupParams(info.params, "Shading", {"specular", "texture"});
  return info;
}

}  // namespace atelier
