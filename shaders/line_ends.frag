#version 330 core
// Where the lines of an edge mask end. At each edge pixel the mask is sampled on circles of 3
// and 6 pixels: a line passing through crosses a circle twice, a line that ends inside it once.
// An end crosses both once (a fragment shorter than 6 px, a speck or the side of a 2-pixel-thick
// line, is no end). Out: r, g the mask's strength and kind; b 1; a the end's outward direction
// (0: not an end; else 0.02 + 0.98 * (angle + pi) / 2pi), from the 6-pixel circle.
in vec2 vUv;
out vec4 outColor;

uniform sampler2D uEdges;
uniform vec2 uSize;

const float kPi = 3.14159265;

// Crossings of the circle of `radius` around `p`, and the sum of the offsets of its edge
// samples (the direction the lines leave in).
int crossings(ivec2 p, float radius, out vec2 towards) {
  int samples = int(ceil(2.0 * kPi * radius));
  ivec2 last = ivec2(uSize) - 1;
  bool first = false, previous = false;
  int rises = 0;
  towards = vec2(0.0);
  // The offsets turn by a fixed rotation (no sin and cos per sample).
  float step_ = 2.0 * kPi / float(samples);
  mat2 turn = mat2(cos(step_), sin(step_), -sin(step_), cos(step_));
  vec2 o = vec2(radius, 0.0);
  for (int i = 0; i < samples; ++i, o = turn * o) {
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
  float end = 0.0;
  vec2 towards;
  // The small circle first: most edge pixels are along a line and stop there.
  if (edge.r > 0.3 && crossings(p, 3.0, towards) == 1 && crossings(p, 6.0, towards) == 1 &&
      length(towards) > 0.0) {
    vec2 outward = -normalize(towards);
    end = 0.02 + 0.98 * (atan(outward.y, outward.x) + kPi) / (2.0 * kPi);
  }
  outColor = vec4(edge, 1.0, end);
}
