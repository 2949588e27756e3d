#version 330 core
// Watercolor, scene pass: blurred texture, soft cel bands whose darkest band is a dark shade of
// the colour (never black), no outlines.
#include "material.glsl"
#include "lighting.glsl"
#include "bands.glsl"
#include "gbuffer.glsl"

uniform int uTextureBlur;
uniform vec3 uShadeColor;  // linear: the hue shadows take
uniform float uShadeMix;   // 0 darken only .. 1 full shade colour

void main() {
  vec3 v = viewDirection();
  vec3 n = facingNormal(v);
  vec3 base = albedoBlurred(uTextureBlur).rgb;
  float nDotL = lambert(n);
  float band = bandValue(clamp(uAmbient + nDotL * uLightIntensity, 0.0, 1.0));
  vec3 shadow = mix(base, base * uShadeColor * 1.6, uShadeMix);
  vec3 lit = mix(shadow * band, base, smoothstep(0.0, 1.0, band) * band);
  writeGBuffer(lit, base, n, nDotL, band);
}
