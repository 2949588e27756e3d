// pbr: physically based shading with image-based lighting (shaders/pbr.frag), and an optional
// soft ground shadow under the model (shaders/ground_shadow.frag).
#include <cmath>

#include <glm/gtc/matrix_inverse.hpp>

#include "style.hpp"

namespace atelier {

namespace {

int toneMapDefine(const std::string& mode) {
  if (mode == "none") return 0;
  if (mode == "aces") return 2;
  return 1;  // neutral
}

}  // namespace

void renderPbr(StyleContext& c, const ParamSet& p) {
  const gl::ShaderSource shader("pbr.frag",
                                {{"PBR_TONEMAP", toneMapDefine(p.choice("tone_mapping"))}});
  const GBuffer g = c.drawScene(shader, kGColor, [&](const gl::Program& prog) {
    c.bindEnvironment(prog, p.choice("environment"));
    prog.set("uEnvironmentIntensity", p.number("environment_intensity"));
    prog.set("uExposure", std::exp2(p.number("exposure")));
  });
  if (!p.boolean("ground_shadow")) {
    c.present(g.color);
    return;
  }
  // The ground is the plane under the model's lowest point; the shadow a soft ellipse of its
  // footprint, darkest under its middle (a contact shadow for product shots, not a cast one).
  const Bounds& b = c.scene().bounds;
  const View& view = c.view();
  const GLuint shadowed =
      c.pass("ground_shadow.frag", {{"uColor", g.color}}, GL_RGBA8, [&](const gl::Program& prog) {
        const glm::mat4 inverse(glm::inverse(view.projection * view.view));
        prog.set("uInverseViewProjection", inverse);
        prog.set("uGroundY", static_cast<float>(b.min.y));
        prog.set("uFootprintCenter", glm::vec2(b.center.x, b.center.z));
        prog.set("uFootprintHalfSize",
                 glm::max(glm::vec2((b.max.x - b.min.x) * 0.5, (b.max.z - b.min.z) * 0.5),
                          glm::vec2(b.radius * 0.05)));
        prog.set("uStrength", p.number("shadow_strength"));
      });
  c.present(shadowed);
}

}  // namespace atelier
