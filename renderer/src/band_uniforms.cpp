#include "band_uniforms.hpp"

#include <algorithm>
#include <cmath>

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
  // Exact, as shaders/material.glsl's decodeSrgb and encodeSrgb.
  const auto decode = [](float c) {
    c = std::clamp(c, 0.0f, 1.0f);
    return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
  };
  return {decode(srgb.r), decode(srgb.g), decode(srgb.b)};
}

}  // namespace atelier
