// gooch: cool-to-warm technical illustration with black silhouettes and creases.
#include "outline_pass.hpp"
#include "style.hpp"
#include "style_schema.hpp"

namespace atelier {

namespace {

class GoochStyle final : public Style {
 public:
  GoochStyle() { info_ = goochStyleInfo(); }

  void render(StyleContext& c, const ParamSet& p) const override {
    const GBuffer g =
        c.drawScene("gooch.frag", kGColor | kGNormalDepth, [&](const gl::Program& prog) {
          prog.set("uCool", p.color("cool"));
          prog.set("uWarm", p.color("warm"));
          setNumbers(prog, p,
                     {{"uAlpha", "alpha"}, {"uBeta", "beta"}, {"uHighlight", "highlight"}});
        });
    EdgeSettings e;
    e.creaseDegrees = p.number("crease_angle");
    c.present(drawLines(c, g.color, detectEdges(c, g, e), lineSettings(c, p)));
  }
};

}  // namespace

std::unique_ptr<Style> makeGoochStyle() {
  return std::make_unique<GoochStyle>();
}

}  // namespace atelier
