#include "band_uniforms.hpp"

#include "atelier/error.hpp"

namespace atelier {

BandTable bandTableFromParams(const std::string& style, const ParamSet& p) {
  BandTable t;
  t.mode = p.values.count("band_mode") ? bandModeFromName(p.choice("band_mode")) : BandMode::kFloor;
  t.values = p.list("bands");
  t.edges = p.list("band_edges");
  t.feather = p.number("band_feather");
  if (t.mode != BandMode::kNearest && t.edges.size() + 1 != t.values.size())
    throw Error(ErrorCode::kInvalidArgument,
                "style '" + style + "' parameter 'band_edges' must have " +
                    std::to_string(t.values.size() - 1) + " numbers (one fewer than bands)",
                "params.band_edges");
  return t;
}

gl::ShaderSource::Defines bandDefines(const BandTable& t) {
  return {{"BAND_MODE", static_cast<int>(t.mode)},
          {"BAND_COUNT", static_cast<int>(t.values.size())},
          {"BAND_FEATHERED", t.feather > 0 ? 1 : 0}};
}

void setBandUniforms(const gl::Program& program, const BandTable& t) {
  const int count = static_cast<int>(t.values.size());
  program.setArray("uBandValues", t.values, count);
  program.setArray("uBandEdges", t.edges, count, 2.0f);  // padding edges above any intensity
  program.set("uBandFeather", t.feather);
}

glm::vec3 srgbToLinear(glm::vec3 srgb) {
  return glm::pow(srgb, glm::vec3(2.2f));
}

}  // namespace atelier
