#pragma once
// Shared by the banded styles (cel, watercolor): the band table's defines and uniforms for
// shaders/bands.glsl (the table itself: bands.hpp; sRGB colour parameters: srgb.hpp).
#include <string>

#include "atelier/core/bands.hpp"
#include "atelier/core/srgb.hpp"
#include "atelier/core/style_params.hpp"
#include "gl_resources.hpp"

namespace atelier {

// BAND_MODE, BAND_COUNT and BAND_FEATHERED for a shader including bands.glsl.
gl::ShaderSource::Defines bandDefines(const BandTable& table);

// uBandValues, uBandEdges, uBandFeather (the program must be built with bandDefines(table)).
void setBandUniforms(const gl::Program& program, const BandTable& table);

}  // namespace atelier
