#version 330 core
// Edge detection into a mask (r = edge strength 0-1).
// EDGE_SOURCE: 0 the band value (thesis variant 2), 1 depth (variant 3), 2 the whole G-buffer
// (depth + normals + object/material ids: silhouettes, creases and contacts).
// EDGE_METHOD for sources 0-1: 0 opposite-pixel difference (thesis approach 3), 1 min/max
// (approach 4). EDGE_HARD: 1 thresholds hard (the thesis), 0 a soft ramp (less aliasing).
// The modes are #defines (outline_pass.cpp): a uniform branch would run every path. Source 2 uses the depth Laplacian (near side of a step only, so grazing planes
// do not fire), the normal angle and id changes. Each texel is fetched once (texelFetch):
// on llvmpipe the fetches are most of a pass's cost.
#include "gbuffer_read.glsl"

in vec2 vUv;
out vec4 outEdge;

#ifndef EDGE_SOURCE
#define EDGE_SOURCE 2
#endif
#ifndef EDGE_METHOD
#define EDGE_METHOD 0
#endif
#ifndef EDGE_HARD
#define EDGE_HARD 0
#endif

uniform float uThreshold;  // sources 0-1: on the scalar; source 2: relative depth step
uniform float uCreaseCos;  // source 2: cos of the crease angle

struct Sample {
  float depth;  // bounding radii; kBackgroundDepth where nothing was drawn
  vec3 normal;
  vec4 surface;  // ids, N.L, band (coverage removed)
  bool covered;
};

Sample fetch(ivec2 p) {
  p = clamp(p, ivec2(0), ivec2(uSize) - 1);
  Sample s;
  float a = texelFetch(uColor, p, 0).a;
  s.covered = a >= 0.5;
  if (!s.covered) {
    s.depth = kBackgroundDepth;
    s.normal = vec3(0.0, 0.0, 1.0);
    s.surface = vec4(0.0);
    return s;
  }
  vec4 nd = texelFetch(uNormalDepth, p, 0);
  s.depth = nd.w / a;
  s.normal = length(nd.xyz) > 1e-6 ? normalize(nd.xyz) : vec3(0.0, 0.0, 1.0);
  s.surface = texelFetch(uSurface, p, 0) / a;
  return s;
}

float scalarAt(ivec2 p) {
  p = clamp(p, ivec2(0), ivec2(uSize) - 1);
  float a = texelFetch(uColor, p, 0).a;
#if EDGE_SOURCE == 0
  return a < 0.5 ? 0.0 : texelFetch(uSurface, p, 0).w / a;
#else
  return a < 0.5 ? kBackgroundDepth : texelFetch(uNormalDepth, p, 0).w / a;
#endif
}

bool differentSurface(Sample c, Sample n) {
  vec2 delta = abs(n.surface.xy - c.surface.xy);
  return n.covered && max(delta.x, delta.y) > 0.5 / 255.0 && n.depth >= c.depth;
}

float ramp(float value, float threshold) {
#if EDGE_HARD
  return float(value > threshold);
#else
  return smoothstep(0.6 * threshold, threshold, value);
#endif
}

void main() {
  ivec2 p = ivec2(gl_FragCoord.xy);
#if EDGE_SOURCE < 2
  float c[9];
  for (int y = -1; y <= 1; ++y)
    for (int x = -1; x <= 1; ++x) c[(1 - y) * 3 + (x + 1)] = scalarAt(p + ivec2(x, y));
#if EDGE_METHOD == 0
  float value = (abs(c[0] - c[8]) + abs(c[1] - c[7]) + abs(c[2] - c[6]) + abs(c[3] - c[5])) / 4.0;
#else
  float lo = c[0], hi = c[0];
  for (int i = 1; i < 9; ++i) {
    lo = min(lo, c[i]);
    hi = max(hi, c[i]);
  }
  float value = hi - lo;
#endif
  outEdge = vec4(ramp(value, uThreshold), 1.0, 0.0, 1.0);  // the thesis's lines: one weight
#else

  Sample c = fetch(p);
  if (!c.covered) {
    outEdge = vec4(0.0);
    return;
  }
  Sample l = fetch(p + ivec2(-1, 0));
  Sample r = fetch(p + ivec2(1, 0));
  Sample d = fetch(p + ivec2(0, -1));
  Sample u = fetch(p + ivec2(0, 1));
  float lap = max(l.depth + r.depth, d.depth + u.depth) - 2.0 * c.depth;
  float depthEdge = ramp(lap / max(c.depth, 1e-6), uThreshold);

  // Silhouettes come from depth, so uncovered neighbours count for neither normals nor ids.
  float minCos = min(min(l.covered ? dot(c.normal, l.normal) : 1.0,
                         r.covered ? dot(c.normal, r.normal) : 1.0),
                     min(d.covered ? dot(c.normal, d.normal) : 1.0,
                         u.covered ? dot(c.normal, u.normal) : 1.0));
  // Across the pixel too: where a crease passes through it, its resolved normal is the blend of
  // both faces and is within the crease angle of each neighbour; the opposite neighbours are
  // not. Without this a sloping crease was drawn only where it missed pixel centres: dashes.
  if (l.covered && r.covered) minCos = min(minCos, dot(l.normal, r.normal));
  if (d.covered && u.covered) minCos = min(minCos, dot(d.normal, u.normal));
  // Only the nearer side draws, so contact lines stay one line wide.
  float idEdge = float(differentSurface(c, l) || differentSurface(c, r) ||
                       differentSurface(c, d) || differentSurface(c, u));
#if EDGE_HARD
  float normalEdge = float(minCos < uCreaseCos);
#else
  float normalEdge = 1.0 - smoothstep(uCreaseCos - 0.08, uCreaseCos + 0.02, minCos);
#endif
  // The kind, for the line's weight (outline.frag): a depth edge 0.5-1 by the size of its step
  // (1 against the background or a far surface), a crease or material boundary 0.
  // A crease also kinks the depth (its Laplacian fires): it counts as a depth edge only with a
  // real step behind it.
  float step = max(max(l.depth, r.depth), max(d.depth, u.depth)) - c.depth;
  bool occlusion = depthEdge > 0.0 && step > 0.04;
  float kind = occlusion || (depthEdge > max(normalEdge, idEdge))
                   ? 0.5 + 0.5 * smoothstep(0.05, 0.6, step)
                   : 0.0;
  outEdge = vec4(max(depthEdge, max(normalEdge, idEdge)), kind, 0.0, 1.0);
#endif
}
