// The seeded procedural textures (renderer/core/src/procedural.cpp), sampled in screen or surface
// space. Their scale follows the output height so a 2048-pixel image shows the same grain as
// a 512-pixel one, only finer.
uniform sampler2D uPaper;       // paper height
uniform sampler2D uNoiseLow;    // turbulence
uniform sampler2D uNoiseHigh;   // dispersion
uniform sampler2D uHatchA;       // tonal art map levels 0-3 in r, g, b, a (lightest first)
uniform sampler2D uHatchB;       // levels 4-5 in r, g
uniform float uGrainScale;      // output height / 1080

vec2 screenTexCoord(vec2 fragCoord, float texels) {
  return fragCoord / (texels * max(uGrainScale, 0.2));
}

float paperAt(vec2 fragCoord) { return texture(uPaper, screenTexCoord(fragCoord, 512.0)).r; }

// Graphite amount (0-1) of the six nested tonal-art-map levels for darkness t (0 = paper,
// 1 = densest), blended between the two nearest levels. Levels are packed four to a texture
// so one fetch reads four of them (texture arrays are slow on llvmpipe).
float hatchTone(vec2 uv, float t) {
  vec4 a = texture(uHatchA, uv);
  vec2 b = texture(uHatchB, uv).rg;
  float level = clamp(t, 0.0, 1.0) * 6.0 - 1.0;  // -1 = paper .. 5 = darkest
  vec4 wa = max(vec4(0.0), 1.0 - abs(level - vec4(0.0, 1.0, 2.0, 3.0)));
  vec2 wb = max(vec2(0.0), 1.0 - abs(level - vec2(4.0, 5.0)));
  return dot(a, wa) + dot(b, wb);
}

float hatchLevel2(vec2 uv) { return texture(uHatchA, uv).b; }  // the thesis's stroke texture
float hatchDarkest(vec2 uv) { return texture(uHatchB, uv).g; }  // "pencil pressed hard"
