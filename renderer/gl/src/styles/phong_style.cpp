// phong: the thesis's F1, the reference look, with a faint line around the silhouette (on by
// default: a white model's lit faces are the white background's colour, and vanished).
#include "style.hpp"

namespace atelier {

void renderPhong(StyleContext& c, const ParamSet& p) {
  const GBuffer g = c.drawScene("phong.frag", kGColor, [&](const gl::Program& prog) {
    prog.set("uSpecular", p.number("specular"));
    prog.set("uUseTexture", p.boolean("texture"));
  });
  const double outline = p.number("outline");
  if (outline <= 0) return c.present(g.color);
  c.present(c.pass("silhouette.frag", {{"uColor", g.color}}, GL_RGBA8, [&](const gl::Program& s) {
    s.set("uStrength", outline);
    s.set("uLineColor", glm::vec3(0.1f));
  }));
}

}  // namespace atelier
