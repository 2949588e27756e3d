#version 330 core
// Pencil. PENCIL_MODE 0: hatching with a tonal art map, continuous tone from the lighting, strokes
// fixed on screen or on the surface (triplanar in model space), graphite catching on the
// paper's tooth, greyscale or tinted. PENCIL_MODE 1: the thesis's F5: a stroke texture replaces the
// diffuse texture, a dark stroke texture replaces black areas, the original texture comes back
// greyscale and lightened. PENCIL_SURFACE 1: strokes on the surface (PENCIL_MODE 0). Modes
// are #defines (pencil_style.cpp): llvmpipe would run every branch of a uniform switch.
#ifndef PENCIL_MODE
#define PENCIL_MODE 0
#endif
#ifndef PENCIL_SURFACE
#define PENCIL_SURFACE 0
#endif
#include "material.glsl"
#include "lighting.glsl"
#include "procedural.glsl"
#include "gbuffer.glsl"

uniform float uStrokeScale;   // texels of the hatching texture per pixel (screen) or per radius
uniform float uStrokeAngle;   // radians, screen strokes
uniform float uContrast;
uniform float uGrain;         // 0-1: how much the paper tooth breaks the graphite
uniform float uTint;          // 0 greyscale .. 1 model colours
uniform float uDarkest;       // darkest graphite value (never pure black)
uniform float uModelScale;    // 1 / bounding radius

vec2 rotate(vec2 p, float a) { return mat2(cos(a), sin(a), -sin(a), cos(a)) * p; }

float hatching(float t) {
#if !PENCIL_SURFACE
  vec2 uv = rotate(gl_FragCoord.xy, uStrokeAngle) / (256.0 * max(uGrainScale, 0.2) * uStrokeScale);
  return hatchTone(uv, t);
#else
  // Triplanar: three planar projections blended by the normal, so strokes stay on the form.
  vec3 p = vModelPosition * uModelScale * 2.0 / uStrokeScale;
  vec3 w = pow(abs(normalize(vModelNormal)), vec3(4.0));
  w /= w.x + w.y + w.z;
  return hatchTone(p.yz, t) * w.x + hatchTone(p.zx, t) * w.y + hatchTone(p.xy, t) * w.z;
#endif
}

void main() {
  vec3 v = viewDirection();
  vec3 n = facingNormal(v);
  vec3 base = albedo().rgb;
  float lum = luminance(encodeSrgb(base));
  float diffuse = lambert(n) * uLightIntensity;
  float paper = paperAt(gl_FragCoord.xy);
#if PENCIL_MODE == 0
  // Tone from light and the model's own lightness; contrast pushes the midtones apart.
  float light = clamp(uAmbient + diffuse, 0.0, 1.0) * mix(0.3, 1.0, lum);
  float t = clamp(pow(1.0 - light, 1.0 / max(uContrast, 0.05)), 0.0, 1.0);
  float graphite = hatching(t);
  graphite *= mix(1.0, smoothstep(0.15, 0.75, paper) * 1.4, uGrain);
  float value = 1.0 - clamp(graphite, 0.0, 1.0) * (1.0 - uDarkest);
#else
  vec2 uv = gl_FragCoord.xy / (256.0 * max(uGrainScale, 0.2));
  float stroke = 1.0 - hatchLevel2(uv);
  float dark = 1.0 - hatchDarkest(uv);
  float spec = phongSpecular(n, v, uShininess) * 0.3;
  float value = uAmbient * lum + diffuse * stroke + spec;
  value = mix(max(dark, uDarkest), value, smoothstep(0.05, 0.25, value));  // no black areas
  value += 0.35 * (0.5 + 0.5 * lum) * diffuse;  // the greyscale texture, lightened
  value = clamp(value, uDarkest, 1.0);
#endif
  vec3 graphiteColor = mix(vec3(value), base * value / max(lum, 0.05), uTint * (1.0 - value));
  writeGBuffer(decodeSrgb(graphiteColor), base, n, diffuse, 1.0 - value);
}
