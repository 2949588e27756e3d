#version 330 core
// Cel / toon shading: light intensity through a band table (hard or feathered), shadows
// darkened or tinted with an artist colour, optional Phong or stylised highlight and rim light.
// With CEL_FACING, faces turning away from the viewer are painted in the line colour
// (the thesis's variant 1 silhouette: whole triangles, by their own normal).
// Modes are #defines (cel_style.cpp): CEL_TINT 0 darken / 1 tint towards uShadeColor;
// CEL_SPECULAR 0 none, 1 Phong, 2 Phong x band, 3 stylised; CEL_RIM 0/1; CEL_FACING 0/1.
#include "material.glsl"
#include "lighting.glsl"
#include "bands.glsl"
#include "gbuffer.glsl"

uniform int uTextureBlur;      // texels
uniform float uCelAmbient;
uniform vec3 uShadeColor;      // linear
uniform float uSpecularScale;
uniform float uSpecularSize;   // stylised: 0 small .. 1 large
uniform float uSpecularHardness;
uniform float uRim;
uniform float uRimWidth;
uniform vec3 uRimColor;        // linear
uniform float uFacingThreshold;
uniform vec3 uFacingColor;     // linear

void main() {
  vec3 v = viewDirection();
  Surface sf = surface(v);
  vec3 n = sf.normal;
  vec3 base = paintBase(sf, uTextureBlur);
  float nDotL = sf.unlit ? 1.0 : lambert(n);
  float band = bandValue(clamp(nDotL * (sf.unlit ? 1.0 : uLightIntensity), 0.0, 1.0));

  // Metals take no diffuse light: their colour comes back in the ambient and the highlight.
  vec3 diffuseBase = base * (1.0 - sf.metallic);
#if CEL_TINT
  vec3 lit = diffuseBase * mix(uShadeColor, vec3(1.0), band);
#else
  vec3 lit = diffuseBase * band;
#endif
  lit += (diffuseBase + sf.f0 * sf.metallic) * uCelAmbient * sf.occlusion;
  // A metal has no diffuse bands, and with only the ambient it would be a black shape: it
  // reflects a neutral room instead, flat in its own colour (45%), whatever the key light, and
  // its highlight comes on top as for every material.
  lit += sf.f0 * sf.metallic * 0.45 * sf.occlusion;

#if CEL_SPECULAR == 1 || CEL_SPECULAR == 2
  vec3 spec = blinnPhongSpecular(sf, v, uLightDir) * uSpecularScale;
#if CEL_SPECULAR == 2
  spec *= band;
#endif
  if (!sf.unlit) lit += spec;
#elif CEL_SPECULAR == 3
  float h = blinnHalf(n, v);
  float edge = mix(0.995, 0.90, uSpecularSize);
  float soft = mix(0.04, 0.002, uSpecularHardness);
  lit += vec3(smoothstep(edge - soft, edge + soft, h) * uSpecularScale * float(nDotL > 0.0));
#endif

#if CEL_RIM
  float rim = smoothstep(1.0 - uRimWidth, 1.0 - uRimWidth * 0.5, 1.0 - max(dot(n, v), 0.0));
  lit += uRimColor * rim * uRim * (0.4 + 0.6 * band);
#endif
  // Emissive areas glow flat: their own colour added whatever band they fall in.
  lit += sf.emissive;
  if (sf.unlit) lit = base;  // KHR_materials_unlit: no bands, tint or highlight
#if CEL_FACING
  if (dot(flatNormal(v), v) < uFacingThreshold) lit = uFacingColor;
#endif
  writeGBuffer(lit, base, n, nDotL, band);
}
