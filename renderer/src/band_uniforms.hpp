#pragma once
// Shared by the banded styles (cel, watercolor): the band table from their parameters, its
// uniforms for shaders/bands.glsl, and sRGB parameter colours made linear for the shaders.
#include <string>

#include "atelier/style_params.hpp"
#include "bands.hpp"
#include "gl_resources.hpp"

namespace atelier {

// Reads bands, band_edges, band_mode (when the style has it; floor otherwise) and band_feather.
// Throws Error(kInvalidArgument) naming `style` when band_edges is not one shorter than bands.
BandTable bandTableFromParams(const std::string& style, const ParamSet& params);

// BAND_MODE, BAND_COUNT and BAND_FEATHERED for a shader including bands.glsl.
gl::ShaderSource::Defines bandDefines(const BandTable& table);

// uBandValues, uBandEdges, uBandFeather (the program must be built with bandDefines(table)).
void setBandUniforms(const gl::Program& program, const BandTable& table);

// A colour parameter (sRGB) as the linear value shaders light with.
glm::vec3 srgbToLinear(glm::vec3 srgb);

}  // namespace atelier
