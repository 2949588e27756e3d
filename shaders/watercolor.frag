#version 330 core
// Watercolor, scene pass: blurred texture, soft cel bands whose darkest band is a dark shade of
// the colour (never black), no outlines.
#include "material.glsl"
#include "lighting.glsl"
#include "bands.glsl"
#include "gbuffer.glsl"

uniform int uTextureBlur;
uniform vec3 uShadeColor;   // linear: the hue shadows take
uniform float uShadeMix;    // 0 darken only .. 1 full shade colour
uniform float uPaperLight;  // lighting from which the wash thins to bare paper (highlights)
uniform vec3 uGreyPigment;  // linear: the wash a grey, untextured surface gets
uniform float uGreyPalette; // 0 grey stays grey .. 1 full pigment

void main() {
  vec3 v = viewDirection();
  Surface sf = surface(v);
  vec3 n = sf.normal;
  vec3 base = paintBase(sf, uTextureBlur);
  // A grey, untextured surface is painted, not photographed: a wash of uGreyPigment at its
  // lightness, and its shadows mostly in shade_color (a limited palette, as a painter would
  // use). A texture's own greys are the model's colours and stay.
  // White and near-white are painted as a watercolorist paints them: the paper is the white,
  // and the form is a cool shadow wash (shade_color at full strength) on the shaded side.
  float pale = smoothstep(0.82, 0.95, luminance(base));
  float hi = max(base.r, max(base.g, base.b)), lo = min(base.r, min(base.g, base.b));
  float grey = (1.0 - smoothstep(0.06, 0.2, hi > 1e-4 ? (hi - lo) / hi : 0.0)) * uGreyPalette *
               (uHasTexture ? 0.0 : 1.0) * (1.0 - pale);
  vec3 pigment = uGreyPigment * (luminance(base) / max(luminance(uGreyPigment), 1e-3));
  base = mix(base, clamp(pigment, 0.0, 1.0), grey);
  float shadeMix = mix(mix(uShadeMix, max(uShadeMix, 0.8), grey), 1.0, pale);
  float nDotL = sf.unlit ? 1.0 : lambert(n);
  float light = clamp(uAmbient * sf.occlusion + nDotL * uLightIntensity, 0.0, 1.0);
  float band = bandValue(light);
  vec3 shadow = mix(base, base * uShadeColor * 1.6, shadeMix);
  vec3 lit = mix(shadow * band, base, smoothstep(0.0, 1.0, band) * band);
  // Highlights are left as paper: the wash thins to nothing where the light is strongest.
  float shine = dot(blinnPhongSpecular(sf, v, uLightDir), vec3(0.333));
  float raw = uAmbient + nDotL * uLightIntensity;  // unclamped: the lightest stay apart
  lit = mix(lit, vec3(1.0), smoothstep(uPaperLight, uPaperLight + 0.06, raw + 0.6 * shine));
  // Emissive areas stay bright pigment: their colour laid on at full strength.
  lit = mix(lit, max(lit, sf.emissive), clamp(luminance(sf.emissive) * 4.0, 0.0, 1.0));
  writeGBuffer(lit, base, n, nDotL, band);
}
