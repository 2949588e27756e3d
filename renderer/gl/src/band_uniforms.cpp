#include "band_uniforms.hpp"

namespace atelier {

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

}  // namespace atelier
