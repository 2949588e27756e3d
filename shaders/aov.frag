#version 330 core
// The passes' draw (render_passes.hpp), one sample a pixel into two RGBA8 targets read back as
// they are: A = the view-space normal (its normal map included) as n * 0.5 + 0.5 and 1 for
// "a surface"; B = the view depth as a 16-bit value (1 at the near plane, 65535 at the far; 0
// is left for "no surface" by the clear) in r (high byte) and g (low), the object id in b and
// the material id in a. Nothing is lit. Cut-out (MASK) fragments are discarded as in every
// style; alpha 1 everywhere, so that blended surfaces overwrite instead of mixing numbers.
#include "material.glsl"

layout(location = 0) out vec4 outA;
layout(location = 1) out vec4 outB;

uniform float uObjectId;    // (instance % 255 + 1) / 255
uniform float uMaterialId;  // (material % 255 + 1) / 255
uniform vec2 uDepthRange;   // near, far: view depths of the bounding sphere

void main() {
  Surface s = surface(viewDirection());
  outA = vec4(s.normal * 0.5 + 0.5, 1.0);
  float t = clamp((-vPositionView.z - uDepthRange.x) / (uDepthRange.y - uDepthRange.x), 0.0, 1.0);
  float v = floor(1.0 + t * 65534.0 + 0.5);
  outB = vec4(floor(v / 256.0) / 255.0, mod(v, 256.0) / 255.0, uObjectId, uMaterialId);
}
