// gooch: cool-to-warm technical illustration with black silhouettes and creases.
#include "outline_pass.hpp"
#include "style.hpp"

namespace atelier {

namespace {

class GoochStyle final : public Style {
 public:
  GoochStyle() {
    info_ = {"gooch",
             "Gooch technical illustration",
             "Cool-to-warm tone shading (Gooch et al. 1998) with black silhouette and crease lines",
             {}};
    auto& p = info_.params;
    p.push_back(colorParam("cool", {0.0f, 0.0f, 0.55f},
                           "Cool colour for surfaces facing away from the light (k_blue)"));
    p.push_back(colorParam("warm", {0.45f, 0.45f, 0.0f},
                           "Warm colour for surfaces facing the light (k_yellow)"));
    p.push_back(
        numberParam("alpha", 0.25, 0, 1, "", "Share of the surface colour in the cool tone"));
    p.push_back(
        numberParam("beta", 0.55, 0, 1, "", "Share of the surface colour in the warm tone"));
    p.push_back(numberParam("highlight", 0.6, 0, 1, "", "White highlight strength"));
    p.push_back(numberParam("crease_angle", 50, 1, 180, "deg",
                            "Normals turning by more than this draw a crease line"));
    addLineParams(p, 2.0, "color", {0.0f, 0.0f, 0.0f});
  }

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
