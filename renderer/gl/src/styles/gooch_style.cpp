// gooch: cool-to-warm technical illustration with black silhouettes and creases.
#include "outline_pass.hpp"
#include "style.hpp"

namespace atelier {

void renderGooch(StyleContext& c, const ParamSet& p) {
  const GBuffer g =
      c.drawScene("gooch.frag", kGColor | kGNormalDepth, [&](const gl::Program& prog) {
        prog.set("uCool", p.color("cool"));
        prog.set("uWarm", p.color("warm"));
        setNumbers(prog, p, {{"uAlpha", "alpha"}, {"uBeta", "beta"}, {"uHighlight", "highlight"}});
      });
  EdgeSettings e;
  e.creaseDegrees = p.number("crease_angle");
  c.present(drawLines(c, g.color, detectEdges(c, g, e), lineSettings(c, p)));
}

}  // namespace atelier
