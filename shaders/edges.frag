#version 330 core
// Edge detection into a mask (r = edge strength 0-1).
// Sources: 0 the band value (thesis variant 2), 1 depth (variant 3), 2 the whole G-buffer
// (depth + normals + object/material ids: silhouettes, creases and contacts).
// Methods for sources 0-1: 0 opposite-pixel difference (thesis approach 3), 1 min/max
// (approach 4). Source 2 uses the depth Laplacian (near side of a step only, so grazing planes
// do not fire), the normal angle and id changes. Each texel is fetched once (texelFetch):
// on llvmpipe the fetches are most of a pass's cost.
#include "gbuffer_read.glsl"

in vec2 vUv;
out vec4 outEdge;

uniform int uSource;
uniform int uMethod;
uniform float uThreshold;  // sources 0-1: on the scalar; source 2: relative depth step
uniform float uCreaseCos;  // source 2: cos of the crease angle
uniform bool uHard;        // thesis: a hard threshold; otherwise a soft ramp (less aliasing)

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
  if (uSource == 0) return a < 0.5 ? 0.0 : texelFetch(uSurface, p, 0).w / a;
  return a < 0.5 ? kBackgroundDepth : texelFetch(uNormalDepth, p, 0).w / a;
}

float ramp(float value, float threshold) {
  return uHard ? float(value > threshold) : smoothstep(0.6 * threshold, threshold, value);
}

void main() {
  ivec2 p = ivec2(gl_FragCoord.xy);
  if (uSource < 2) {
    float c[9];
    for (int y = -1; y <= 1; ++y)
      for (int x = -1; x <= 1; ++x) c[(1 - y) * 3 + (x + 1)] = scalarAt(p + ivec2(x, y));
    float value;
    if (uMethod == 0) {
      value = (abs(c[0] - c[8]) + abs(c[1] - c[7]) + abs(c[2] - c[6]) + abs(c[3] - c[5])) / 4.0;
    } else {
      float lo = c[0], hi = c[0];
      for (int i = 1; i < 9; ++i) {
        lo = min(lo, c[i]);
        hi = max(hi, c[i]);
      }
      value = hi - lo;
    }
    outEdge = vec4(ramp(value, uThreshold), 0.0, 0.0, 1.0);
    return;
  }

  Sample c = fetch(p);
  if (!c.covered) {
    outEdge = vec4(0.0);
    return;
  }
  Sample n[4];
  n[0] = fetch(p + ivec2(-1, 0));
  n[1] = fetch(p + ivec2(1, 0));
  n[2] = fetch(p + ivec2(0, -1));
  n[3] = fetch(p + ivec2(0, 1));
  float lap = max(n[0].depth + n[1].depth, n[2].depth + n[3].depth) - 2.0 * c.depth;
  float depthEdge = ramp(lap / max(c.depth, 1e-6), uThreshold);

  float minCos = 1.0;
  float idEdge = 0.0;
  for (int i = 0; i < 4; ++i) {
    if (!n[i].covered) continue;  // silhouettes come from depth
    minCos = min(minCos, dot(c.normal, n[i].normal));
    // Only the nearer side draws, so contact lines stay one line wide.
    if (any(greaterThan(abs(n[i].surface.xy - c.surface.xy), vec2(0.5 / 255.0))) && n[i].depth >= c.depth)
      idEdge = 1.0;
  }
  float normalEdge = uHard ? float(minCos < uCreaseCos)
                           : 1.0 - smoothstep(uCreaseCos - 0.08, uCreaseCos + 0.02, minCos);
  outEdge = vec4(max(depthEdge, max(normalEdge, idEdge)), 0.0, 0.0, 1.0);
}
