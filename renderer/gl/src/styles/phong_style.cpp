// phong: the thesis's F1, the reference look.
#include "style.hpp"

namespace atelier {

void renderPhong(StyleContext& c, const ParamSet& p) {
  const GBuffer g = c.drawScene("phong.frag", kGColor, [&](const gl::Program& prog) {
    prog.set("uSpecular", p.number("specular"));
    prog.set("uUseTexture", p.boolean("texture"));
  });
  c.present(g.color);
}

}  // namespace atelier
