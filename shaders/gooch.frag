#version 330 core
// Gooch cool-to-warm shading (Gooch et al., SIGGRAPH 1998): k_cool = blue + alpha kd,
// k_warm = yellow + beta kd, blended by (1 + N.L) / 2, in display (sRGB) space as the paper
// does; a white Phong highlight. Silhouettes come from the line passes.
#include "material.glsl"
#include "lighting.glsl"
#include "gbuffer.glsl"

uniform vec3 uCool;  // sRGB
uniform vec3 uWarm;  // sRGB
uniform float uAlpha;
uniform float uBeta;
uniform float uHighlight;


void main() {
  vec3 v = viewDirection();
  Surface s = surface(v);
  vec3 n = s.normal;
  vec3 base = s.albedo.rgb;
  vec3 kd = encodeSrgb(base);
  float t = s.unlit ? 1.0 : 0.5 * (1.0 + dot(n, uLightDir));
  vec3 cool = uCool + uAlpha * kd;
  vec3 warm = uWarm + uBeta * kd;
  // The paper's white highlight, as wide as the material's roughness says (never broader than
  // a Phong 16 so that rough materials keep a highlight to read the form by).
  float highlight = pow(blinnHalf(n, v), max(blinnExponent(s.roughness), 64.0)) *
                    float(dot(n, uLightDir) > 0.0);
  vec3 c = mix(cool, warm, t) + vec3(highlight * uHighlight);
  writeGBuffer(decodeSrgb(clamp(c, 0.0, 1.0)) + s.emissive, base, n, lambert(n), t);
}
