// phong: the thesis's F1, the reference look.
#include "style.hpp"

namespace atelier {

namespace {

class PhongStyle final : public Style {
 public:
  PhongStyle() {
    info_ = {"phong",
             "Phong",
             "Ambient + Lambert diffuse + Phong specular (the thesis's F1 reference look)",
             {}};
    info_.params.push_back(
        numberParam("specular", 1.0, 0, 4, "", "Multiplies the material's specular colour"));
    info_.params.push_back(boolParam("texture", true, "Use the model's base-colour textures"));
  }

  void render(StyleContext& c, const ParamSet& p) const override {
    const GBuffer g = c.drawScene("phong.frag", kGColor, [&](const gl::Program& prog) {
      prog.set("uSpecular", p.number("specular"));
      prog.set("uUseTexture", p.boolean("texture"));
    });
    c.present(g.color);
  }
};

}  // namespace

std::unique_ptr<Style> makePhongStyle() {
  return std::make_unique<PhongStyle>();
}

}  // namespace atelier
