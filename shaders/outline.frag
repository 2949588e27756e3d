#version 330 core
// Widens an edge mask into anti-aliased lines of uWidth pixels and draws them over the colour
// (premultiplied), in a fixed colour or a darker shade of the region under the line.
// #defines (outline_pass.cpp): OUTLINE_REACH = ceil(uWidth / 2 - 0.5), the farthest tap with
// any weight (a constant bound unrolls the loop); OUTLINE_DARKER 1 = the darker shade.
in vec2 vUv;
out vec4 outColor;

uniform sampler2D uColor;  // premultiplied
uniform sampler2D uEdges;
uniform vec2 uTexel;
uniform float uWidth;      // pixels
uniform vec3 uLineColor;   // sRGB
#ifndef OUTLINE_REACH
#define OUTLINE_REACH 1
#endif
#ifndef OUTLINE_DARKER
#define OUTLINE_DARKER 0
#endif
#ifndef OUTLINE_TAPER  // 1: uEdges is line_ends.frag's, its b the taper along each line
#define OUTLINE_TAPER 0
#endif
uniform float uTaper;  // share of the width lost at a line's end
uniform float uDarken;     // darker shade = region colour * uDarken
uniform float uOpacity;
uniform float uMinWidth;      // pixels: no line is thinner
uniform float uCreaseWeight;  // creases' width / the silhouette's
uniform float uDepthWeight;   // the smallest depth step's width / the silhouette's

uniform vec2 uSize;

void main() {
  float radius = 0.5 * uWidth;
  ivec2 p = ivec2(gl_FragCoord.xy);
  ivec2 last = ivec2(uSize) - 1;
  float coverage = 0.0;
  ivec2 source = p;
  for (int y = -OUTLINE_REACH; y <= OUTLINE_REACH; ++y)
    for (int x = -OUTLINE_REACH; x <= OUTLINE_REACH; ++x) {
      ivec2 q = clamp(p + ivec2(x, y), ivec2(0), last);
      vec4 edge = texelFetch(uEdges, q, 0);
      // Each edge pixel's own line weight: silhouettes heaviest, contours over near surfaces
      // lighter with their depth step, creases lighter still; never under the minimum width.
      float weight = edge.g >= 0.25 ? mix(uDepthWeight, 1.0, edge.g * 2.0 - 1.0) : uCreaseWeight;
#if OUTLINE_TAPER
      weight *= 1.0 - uTaper * (1.0 - edge.b);
#endif
      float r = max(radius * weight, 0.5 * uMinWidth);
      float w = clamp(r + 0.5 - length(vec2(x, y)), 0.0, 1.0);
      float e = edge.r * w;
      if (e > coverage) {
        coverage = e;
        source = q;
      }
    }
  coverage *= uOpacity;
  vec4 base = texelFetch(uColor, p, 0);
#if OUTLINE_DARKER
  vec4 region = texelFetch(uColor, source, 0);
  vec3 line = region.a > 0.0 ? region.rgb / region.a * uDarken : uLineColor;
#else
  vec3 line = uLineColor;
#endif
  outColor = vec4(line, 1.0) * coverage + base * (1.0 - coverage);
}
