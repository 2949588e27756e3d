#version 330 core
// Where the lines of an edge mask end, for tapering and overshooting them. At each edge pixel
// the mask is sampled on three circles (radii uTaperLength / 3, 2/3, 1): a line passing
// through crosses a circle twice, a line that ends within the radius once. Out: r, g the mask's
// strength and kind; b the taper, 1 along a line and falling to 0 at its ends (the share of
// circles crossed twice, so it starts uTaperLength from the end); a the end's outward
// direction (0: not an end; else 0.02 + 0.98 * (angle + pi) / 2pi).
in vec2 vUv;
out vec4 outColor;

uniform sampler2D uEdges;
uniform vec2 uSize;
uniform float uTaperLength;  // pixels

const float kPi = 3.14159265;

// Crossings of the circle of `radius` around `p`, and the mean direction of the edge samples.
int crossings(ivec2 p, float radius, out vec2 towards) {
  int samples = int(clamp(ceil(2.0 * kPi * radius), 8.0, 64.0));
  ivec2 last = ivec2(uSize) - 1;
  bool first = false, previous = false;
  int rises = 0;
  towards = vec2(0.0);
  for (int i = 0; i < samples; ++i) {
    float a = 2.0 * kPi * float(i) / float(samples);
    vec2 o = radius * vec2(cos(a), sin(a));
    ivec2 q = ivec2(floor(vec2(p) + 0.5 + o));
    bool inside = all(greaterThanEqual(q, ivec2(0))) && all(lessThanEqual(q, last));
    bool on = inside && texelFetch(uEdges, q, 0).r > 0.3;
    if (on) towards += o;
    if (i == 0) first = on;
    else if (on && !previous) ++rises;
    previous = on;
  }
  if (first && !previous) ++rises;  // the run that wraps past sample 0
  if (first && previous && rises == 0) rises = 2;  // the whole circle is edge: inside a blob
  return rises;
}

void main() {
  ivec2 p = ivec2(gl_FragCoord.xy);
  vec2 edge = texelFetch(uEdges, p, 0).rg;
  if (edge.r <= 0.3) {
    outColor = vec4(edge, 1.0, 0.0);
    return;
  }
  float through = 0.0;
  vec2 unused;
  for (int k = 1; k <= 3; ++k)
    through += crossings(p, max(2.0, uTaperLength * float(k) / 3.0), unused) >= 2 ? 1.0 : 0.0;
  // An end: one line leaves it, seen on circles of 3 and 6 pixels (a fragment shorter than
  // that, a speck or a 2-pixel-thick line's side, is no end); its direction from the larger.
  vec2 towards;
  float end = 0.0;
  if (crossings(p, 3.0, unused) == 1 && crossings(p, 6.0, towards) == 1 && length(towards) > 0.0) {
    vec2 outward = -normalize(towards);
    end = 0.02 + 0.98 * (atan(outward.y, outward.x) + kPi) / (2.0 * kPi);
  }
  outColor = vec4(edge, through / 3.0, end);
}
