// The seeded procedural textures (renderer/src/procedural.cpp), sampled in screen or surface
// space. Their scale follows the output height so a 2048-pixel image shows the same grain as
// a 512-pixel one, only finer.
uniform sampler2D uPaper;       // paper height
uniform sampler2D uNoiseLow;    // turbulence
uniform sampler2D uNoiseHigh;   // dispersion
uniform sampler2DArray uHatching;  // nested tonal art map, darkest last
uniform int uHatchingLevels;
uniform float uGrainScale;      // output height / 1080

vec2 screenTexCoord(vec2 fragCoord, float texels) {
  return fragCoord / (texels * max(uGrainScale, 0.2));
}

float paperAt(vec2 fragCoord) { return texture(uPaper, screenTexCoord(fragCoord, 512.0)).r; }

// Graphite amount (0-1) of the tonal art map for darkness t (0 = paper, 1 = densest).
float hatchTone(vec2 uv, float t) {
  float level = clamp(t, 0.0, 1.0) * float(uHatchingLevels) - 1.0;
  if (level < 0.0) return texture(uHatching, vec3(uv, 0.0)).r * (level + 1.0);
  float lo = floor(level);
  float hi = min(lo + 1.0, float(uHatchingLevels - 1));
  return mix(texture(uHatching, vec3(uv, lo)).r, texture(uHatching, vec3(uv, hi)).r, level - lo);
}
