#version 330 core
// Pencil outlines: several overlapping copies of the edge mask (with its ends faded and run on
// past, outline_pass.hpp's findLineEnds), each displaced by its own
// low-frequency wobble and slightly different width and pressure, drawn over the drawing and
// broken by the paper's tooth; the final pass also lays the paper under everything.
#include "procedural.glsl"

in vec2 vUv;
out vec4 outColor;

uniform sampler2D uColor;  // premultiplied drawing
uniform sampler2D uEdges;
uniform vec2 uTexel;
uniform vec2 uSize;
uniform vec4 uBackground;  // rgb, 1 opaque / 0 transparent
uniform float uWidth;      // pixels
#ifndef PENCIL_STROKES  // strokes per outline (a #define: the loop unrolls)
#define PENCIL_STROKES 2
#endif
#ifndef PENCIL_DARK_STROKES  // thesis: outlines drawn with the dark stroke texture
#define PENCIL_DARK_STROKES 0
#endif
uniform float uWobble;     // pixels
uniform float uPressure;   // 0-1 darkness of one stroke
uniform float uGrain;
uniform float uDarkest;
uniform float uPaperTone;  // how much the paper's grain shades the sheet
float dilated(vec2 uv, float radius) {
  int reach = int(ceil(radius));
  float c = 0.0;
  for (int y = -reach; y <= reach; ++y)
    for (int x = -reach; x <= reach; ++x) {
      float w = clamp(radius + 0.5 - length(vec2(x, y)), 0.0, 1.0);
      c = max(c, texture(uEdges, uv + vec2(x, y) * uTexel).r * w);
    }
  return c;
}

void main() {
  vec2 frag = vUv * uSize;
  float paper = paperAt(frag);
  float untouched = 1.0;
  for (int k = 0; k < PENCIL_STROKES; ++k) {
    vec2 seed = vec2(0.37, 0.71) * float(k + 1);
    vec2 wobble = vec2(texture(uNoiseLow, frag / 900.0 + seed).r, texture(uNoiseLow, frag / 900.0 + seed.yx).r) - 0.5;
    vec2 offset = (wobble * 2.0 * uWobble + (seed - 0.5) * uWobble * 0.6) * uTexel;
    float width = uWidth * (0.75 + 0.5 * texture(uNoiseLow, frag / 1500.0 + seed * 3.0).r);
    float c = dilated(vUv + offset, 0.5 * width);
    untouched *= 1.0 - c * uPressure;
  }
  float line = 1.0 - untouched;
  line *= mix(1.0, smoothstep(0.1, 0.7, paper) * 1.3, uGrain);
  // Heavier on the shadow side, lighter where the drawing beside the line is paper: the tone
  // a few pixels around (the line itself sits on the silhouette, half on the background).
  float shade = 0.0;
  for (int k = 0; k < 4; ++k) {
    vec2 d = vec2(k < 2 ? 1.0 : -1.0, k % 2 == 0 ? 1.0 : -1.0) * (uWidth + 2.0) * uTexel;
    vec4 c = texture(uColor, vUv + d);
    shade = max(shade, c.a * (1.0 - dot(c.rgb / max(c.a, 1e-3), vec3(0.333))));
  }
  line *= mix(0.55, 1.25, smoothstep(0.05, 0.5, shade));
  float lineValue = uDarkest;
#if PENCIL_DARK_STROKES
  vec2 uv = frag / (256.0 * max(uGrainScale, 0.2));
  lineValue = max(uDarkest, 1.0 - hatchDarkest(uv));
#endif

  vec4 drawing = texture(uColor, vUv);
  if (uBackground.a > 0.5) drawing += vec4(uBackground.rgb, 1.0) * (1.0 - drawing.a);
  float sheet = mix(1.0, 0.88 + 0.12 * paper, uPaperTone);
  vec4 result = drawing * vec4(vec3(sheet), 1.0);
  line = clamp(line, 0.0, 1.0);
  result = vec4(vec3(lineValue), 1.0) * line + result * (1.0 - line);
  result.rgb = max(result.rgb, vec3(uDarkest) * result.a);  // graphite is never black
  outColor = result;
}
