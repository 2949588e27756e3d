#version 330 core
// Cel / toon shading: light intensity through a band table (hard or feathered), shadows
// darkened or tinted with an artist colour, optional Phong or stylised highlight and rim light.
// With uFacingOutline, faces turning away from the viewer are painted in the line colour
// (the thesis's variant 1 silhouette: whole triangles, by their own normal).
#include "material.glsl"
#include "lighting.glsl"
#include "bands.glsl"
#include "gbuffer.glsl"

uniform int uTextureBlur;      // texels
uniform float uCelAmbient;
uniform int uShading;          // 0 darken, 1 tint towards uShadeColor
uniform vec3 uShadeColor;      // linear
uniform int uSpecularMode;     // 0 none, 1 Phong, 2 Phong x band, 3 stylised
uniform float uSpecularScale;
uniform float uSpecularSize;   // stylised: 0 small .. 1 large
uniform float uSpecularHardness;
uniform float uRim;
uniform float uRimWidth;
uniform vec3 uRimColor;        // linear
uniform bool uFacingOutline;
uniform float uFacingThreshold;
uniform vec3 uFacingColor;     // linear

void main() {
  vec3 v = viewDirection();
  vec3 n = facingNormal(v);
  vec3 base = albedoBlurred(uTextureBlur).rgb;
  float nDotL = lambert(n);
  float band = bandValue(clamp(nDotL * uLightIntensity, 0.0, 1.0));

  vec3 lit = uShading == 1 ? base * mix(uShadeColor, vec3(1.0), band) : base * band;
  lit += base * uCelAmbient;

  float spec = 0.0;
  if (uSpecularMode == 1 || uSpecularMode == 2) {
    spec = phongSpecular(n, v, uShininess) * uSpecularScale;
    if (uSpecularMode == 2) spec *= band;
  } else if (uSpecularMode == 3) {
    float h = blinnHalf(n, v);
    float edge = mix(0.995, 0.90, uSpecularSize);
    float soft = mix(0.04, 0.002, uSpecularHardness);
    spec = smoothstep(edge - soft, edge + soft, h) * uSpecularScale * float(nDotL > 0.0);
  }
  lit += uSpecularMode == 3 ? vec3(spec) : spec * uSpecularColor;  // stylised: white paint

  if (uRim > 0.0) {
    float rim = smoothstep(1.0 - uRimWidth, 1.0 - uRimWidth * 0.5, 1.0 - max(dot(n, v), 0.0));
    lit += uRimColor * rim * uRim * (0.4 + 0.6 * band);
  }
  if (uFacingOutline && dot(flatNormal(v), v) < uFacingThreshold) lit = uFacingColor;
  writeGBuffer(lit, base, n, nDotL, band);
}
