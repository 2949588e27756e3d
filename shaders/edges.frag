#version 330 core
// Edge detection into a mask (r = edge strength 0-1).
// Sources: 0 the band value (thesis variant 2), 1 depth (variant 3), 2 the whole G-buffer
// (depth + normals + object/material ids: silhouettes, creases and contacts).
// Methods for sources 0-1: 0 opposite-pixel difference (thesis approach 3), 1 min/max
// (approach 4). Source 2 uses the depth Laplacian (near side of a step only, so grazing planes
// do not fire), the normal angle and id changes.
#include "gbuffer_read.glsl"

in vec2 vUv;
out vec4 outEdge;

uniform int uSource;
uniform int uMethod;
uniform float uThreshold;    // sources 0-1: on the scalar; source 2: relative depth step
uniform float uCreaseCos;    // source 2: cos of the crease angle
uniform bool uHard;          // thesis: a hard threshold; otherwise a soft ramp (less aliasing)

float scalarAt(vec2 uv) { return uSource == 0 ? surfaceAt(uv).w : depthAt(uv); }

float ramp(float value, float threshold) {
  return uHard ? float(value > threshold) : smoothstep(0.6 * threshold, threshold, value);
}

void main() {
  if (uSource < 2) {
    float c[9];
    for (int y = -1; y <= 1; ++y)
      for (int x = -1; x <= 1; ++x) c[(1 - y) * 3 + (x + 1)] = scalarAt(vUv + vec2(x, y) * uTexel);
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

  float a = coverageAt(vUv);
  if (a < 0.5) {
    outEdge = vec4(0.0);
    return;
  }
  float d = depthAt(vUv);
  vec2 dx = vec2(uTexel.x, 0.0), dy = vec2(0.0, uTexel.y);
  float l = depthAt(vUv - dx), r = depthAt(vUv + dx), b = depthAt(vUv - dy), t = depthAt(vUv + dy);
  float lap = max(l + r - 2.0 * d, b + t - 2.0 * d) / max(d, 1e-6);
  float depthEdge = ramp(lap, uThreshold);

  vec3 n = normalAt(vUv);
  float minCos = min(min(dot(n, normalAt(vUv - dx)), dot(n, normalAt(vUv + dx))),
                     min(dot(n, normalAt(vUv - dy)), dot(n, normalAt(vUv + dy))));
  float normalEdge = uHard ? float(minCos < uCreaseCos)
                           : 1.0 - smoothstep(uCreaseCos - 0.08, uCreaseCos + 0.02, minCos);

  vec2 ids = surfaceAt(vUv).xy;
  float idEdge = 0.0;
  for (int i = 0; i < 4; ++i) {
    vec2 o = i == 0 ? -dx : i == 1 ? dx : i == 2 ? -dy : dy;
    if (coverageAt(vUv + o) < 0.5) continue;  // silhouettes come from depth
    vec2 other = surfaceAt(vUv + o).xy;
    // Only the nearer side draws, so contact lines stay one line wide.
    if (any(greaterThan(abs(other - ids), vec2(0.5 / 255.0))) && depthAt(vUv + o) >= d) idEdge = 1.0;
  }
  outEdge = vec4(max(depthEdge, max(normalEdge, idEdge)), 0.0, 0.0, 1.0);
}
