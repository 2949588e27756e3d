// phong: the thesis's F1, the reference look.
#include "style.hpp"
#include "style_schema.hpp"

namespace atelier {

namespace {

class PhongStyle final : public Style {
 public:
  PhongStyle() { info_ = phongStyleInfo(); }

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
