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
  vec3 n = facingNormal(v);
  vec3 base = albedo().rgb;
  vec3 kd = encodeSrgb(base);
  float t = 0.5 * (1.0 + dot(n, uLightDir));
  vec3 cool = uCool + uAlpha * kd;
  vec3 warm = uWarm + uBeta * kd;
  vec3 c = mix(cool, warm, t) + vec3(phongSpecular(n, v, max(uShininess, 16.0)) * uHighlight);
  writeGBuffer(decodeSrgb(clamp(c, 0.0, 1.0)), base, n, lambert(n), t);
}
