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

uniform float uStrokeScale;   // stroke spacing and length, multiple of the default
uniform float uStrokeAngle;   // radians: the primary strokes' direction (screen strokes)
uniform float uContrast;
uniform float uGrain;         // 0-1: how much the paper tooth breaks the graphite
uniform float uTint;          // 0 greyscale .. 1 model colours
uniform float uDarkest;       // darkest graphite value (never pure black)
uniform float uPaperLight;    // lighting above which the surface is left as paper
uniform float uCrossFrom;     // darkness at which cross-hatching starts
uniform vec3 uFallbackAxis;   // x or z: the horizontal axis across which the model is thinner

vec2 rotate(vec2 p, float a) { return mat2(cos(a), sin(a), -sin(a), cos(a)) * p; }

// A stable random number in [0, 1) per stroke (an integer hash: neighbouring strokes are
// unrelated, so their ends do not line up).
float strokeRandom(vec2 id) {
  uvec2 q = uvec2(ivec2(floor(id)) + 32768);
  uint h = q.x * 1597334677u ^ q.y * 3812015801u;
  h = (h ^ (h >> 16u)) * 2246822519u;
  h = (h ^ (h >> 13u)) * 3266489917u;
  return float(h >> 8u) / 16777216.0;
}

// Threshold hatching (after Webb et al. 2002) on one octave of parallel strokes: the lines are
// the integers of x (in spacings), y runs along them. Each stroke is a segment of its line with
// its own length offset, pressure and the darkness at which it appears, and it widens as the
// tone darkens, so tone builds continuously, stroke by stroke, with no texture levels to pop.
// `pixel` is the size of a pixel in spacings (for antialiasing).
float strokes(float x, float y, float t, float from, float layer, float pixel, float widest) {
  float line = floor(x);
  float r0 = strokeRandom(vec2(line, layer));
  // The hand's tremor: each line wanders a little across itself along its length, with its own
  // phase, so flat faces get no ruled grid (two sines: no texture fetch).
  float tremor = 0.12 * sin(y * 0.31 + 6.283 * r0) + 0.07 * sin(y * 0.11 + 17.0 * r0);
  float across = abs(fract(x) + tremor - 0.5) * 2.0;  // 0 at the line's centre, 1 midway
  float s = y / 12.0 + r0;                    // strokes about 12 spacings long
  float segment = floor(s);
  float along = fract(s);
  float r1 = strokeRandom(vec2(line + 17.0 * segment, layer + 5.0));
  float r2 = strokeRandom(vec2(segment - 3.0 * line, layer + 11.0));
  float appear = from + 0.18 * r1;
  // A stroke starts thin and widens with the darkness up to `widest` (of the spacing), leaving
  // gaps between parallel strokes so that the cross strokes stay visible over them.
  float width = mix(0.1, widest, clamp((t - appear) * 2.0, 0.0, 1.0));
  // Pressure: lighter at both ends of a stroke (taper), and stroke to stroke.
  float pressure = mix(0.6, 1.0, r2) * smoothstep(0.0, 0.08, along) * smoothstep(1.0, 0.9, along);
  float aa = max(pixel * 2.0, 0.02);
  float drawn = smoothstep(appear, appear + 0.04, t);  // not there before its threshold
  return (1.0 - smoothstep(width - aa, width + aa, across)) * pressure * drawn;
}

// One layer of strokes on the level sets of h (model units), along a; the spacing follows the
// screen (uStrokeScale x 5 px at a 1080-line image, at least 3 px) by blending the two
// nearest power-of-two octaves, like the levels of a tonal art map, so strokes keep a constant
// density on screen yet stay fixed on the surface as the camera moves.
float strokeLayer(float h, float a, float t, float from, float layer, float offset,
                  float widest) {
  float perPixel = max(fwidth(h), 1e-7);
  // Never under 3 px: finer strokes blur into grey on small images (224x168 previews).
  float spacing = max(5.0 * uStrokeScale * uGrainScale, 3.0);
  float lod = log2(spacing * perPixel);
  float octave = floor(lod);
  float blend = lod - octave;
  float fine = exp2(octave), coarse = fine * 2.0;
  float c0 = strokes(h / fine + offset, a / fine, t, from, layer, perPixel / fine, widest);
  float c1 = strokes(h / coarse + offset, a / coarse, t, from, layer, perPixel / coarse, widest);
  return mix(c0, c1, blend);
}

// Graphite coverage for darkness t: primary strokes from the lightest tones, their in-between
// strokes in the mid tones, cross strokes at a clear angle only in the darks.
float hatching(float t) {
  float g1, g2, g3;
#if PENCIL_SURFACE
  // Strokes follow the form: the level sets of height wrap around it (cross-contour hatching,
  // along a cylinder's cross-section). Where the surface faces up or down they would vanish, so
  // there they become the level sets of the horizontal axis across which the model is thinner
  // (uFallbackAxis: a lying cylinder keeps its strokes along its length).
  vec3 p = vModelPosition;
  vec3 n = normalize(vModelNormal);
  float facing = smoothstep(0.75, 0.92, abs(n.y));
  vec3 a1 = normalize(mix(vec3(0.0, 1.0, 0.0), uFallbackAxis, facing));
  vec3 b1 = normalize(vec3(uFallbackAxis.z, 0.3, uFallbackAxis.x));  // along the strokes
  g1 = strokeLayer(dot(p, a1), dot(p, b1), t, 0.0, 1.0, 0.0, 0.4);
  g2 = strokeLayer(dot(p, a1), dot(p, b1), t, 0.3, 2.0, 0.5, 0.3);
  // Cross strokes: the level sets of a horizontal axis between x and z, leaning towards
  // whichever crosses the primary strokes more clearly here (its gradient's angle to theirs in
  // the tangent plane); one layer, not one per axis, for speed.
  vec3 primary = a1 - n * dot(n, a1);
  primary /= max(length(primary), 1e-4);
  vec3 tx = vec3(1.0, 0.0, 0.0) - n * n.x, tz = vec3(0.0, 0.0, 1.0) - n * n.z;
  float wx = pow(length(cross(tx, primary)), 4.0), wz = pow(length(cross(tz, primary)), 4.0);
  vec3 ac = normalize(vec3(wx, 0.0, wz) + 1e-4);
  g3 = strokeLayer(dot(p, ac), p.y + 0.3 * dot(p, ac.zyx), t, uCrossFrom, 3.0, 0.0, 0.45);
#else
  vec2 q1 = rotate(gl_FragCoord.xy, uStrokeAngle);
  vec2 q2 = rotate(gl_FragCoord.xy, uStrokeAngle + 1.2);  // about 70 degrees apart
  g1 = strokeLayer(q1.y, q1.x, t, 0.0, 1.0, 0.0, 0.4);
  g2 = strokeLayer(q1.y, q1.x, t, 0.3, 2.0, 0.5, 0.3);
  g3 = strokeLayer(q2.y, q2.x, t, uCrossFrom, 3.0, 0.0, 0.45);
#endif
  return 1.0 - (1.0 - max(g1, g2)) * (1.0 - g3);
}

void main() {
  vec3 v = viewDirection();
  Surface sf = surface(v);
  vec3 n = sf.normal;
  vec3 base = sf.albedo.rgb;
  float lum = luminance(encodeSrgb(base));
  // Emissive (and unlit) areas are drawn as light: the pencil leaves them paper.
  float glow = sf.unlit ? 1.0 : clamp(luminance(sf.emissive) * 2.0, 0.0, 1.0);
  float diffuse = mix(lambert(n) * uLightIntensity, 1.0, glow);
  float paper = paperAt(gl_FragCoord.xy);
#if PENCIL_MODE == 0
  // Tone follows the light: at and above uPaperLight the surface is left as paper, below it
  // darkness grows to 1 in the deepest shadow (ambient only); dark materials darken it a
  // little; contrast
  // pushes the midtones apart.
  float light = mix(clamp(uAmbient + diffuse, 0.0, 1.0) * mix(0.45, 1.0, lum), 1.0, glow);
  float shadow = uAmbient * 0.7;  // the lighting of the deepest shadow: darkness 1
  // A draughtsman leaves the lit faces of a white object paper and gathers the strokes in the
  // shade: for near-white materials (sRGB luminance 0.9 to 0.98, so not the default 0.8 linear
  // grey) the paper begins up to 0.3 lower.
  float paperFrom = uPaperLight - 0.3 * smoothstep(0.9, 0.98, lum);
  float t = clamp((paperFrom - light) / max(paperFrom - shadow, 0.05), 0.0, 1.0);
  t = pow(t, 1.0 / max(uContrast, 0.05));
  float graphite = hatching(t);
  graphite *= mix(1.0, smoothstep(0.15, 0.75, paper) * 1.4, uGrain);
  float value = 1.0 - clamp(graphite, 0.0, 1.0) * (1.0 - uDarkest);
#else
  vec2 uv = gl_FragCoord.xy / (256.0 * max(uGrainScale, 0.2));
  float stroke = 1.0 - hatchLevel2(uv);
  float dark = 1.0 - hatchDarkest(uv);
  float spec = dot(blinnPhongSpecular(sf, v, uLightDir), vec3(0.333)) * 0.3;
  float value = uAmbient * lum + diffuse * stroke + spec;
  value = mix(max(dark, uDarkest), value, smoothstep(0.05, 0.25, value));  // no black areas
  value += 0.35 * (0.5 + 0.5 * lum) * diffuse;  // the greyscale texture, lightened
  value = clamp(mix(value, 1.0, glow), uDarkest, 1.0);
#endif
  vec3 graphiteColor = mix(vec3(value), base * value / max(lum, 0.05), uTint * (1.0 - value));
  writeGBuffer(decodeSrgb(graphiteColor), base, n, diffuse, 1.0 - value);
}
