#version 330 core
// One pixel of overshoot: a pixel beyond the end of a line (line_ends.frag's a), in the line's
// outward direction rounded to the nearest of the eight neighbours, becomes part of it, a
// little fainter and tapered; it is the line's new end. Run N times for N pixels.
in vec2 vUv;
out vec4 outColor;

uniform sampler2D uEnds;
uniform vec2 uSize;

const float kPi = 3.14159265;

void main() {
  ivec2 p = ivec2(gl_FragCoord.xy);
  vec4 here = texelFetch(uEnds, p, 0);
  if (here.r > 0.3) {
    outColor = here;
    return;
  }
  ivec2 last = ivec2(uSize) - 1;
  vec4 grown = here;
  for (int y = -1; y <= 1; ++y)
    for (int x = -1; x <= 1; ++x) {
      ivec2 q = p - ivec2(x, y);  // the neighbour this pixel would continue
      if ((x == 0 && y == 0) || any(lessThan(q, ivec2(0))) || any(greaterThan(q, last))) continue;
      vec4 n = texelFetch(uEnds, q, 0);
      if (n.a <= 0.0 || n.r <= 0.3) continue;
      float angle = (n.a - 0.02) / 0.98 * 2.0 * kPi - kPi;
      ivec2 step_ = ivec2(round(vec2(cos(angle), sin(angle)) * 1.4142));
      // The run-on keeps a pencil line's weight even where the crease faded out before it.
      if (step_ == ivec2(x, y)) grown = vec4(max(n.r * 0.92, 0.45), n.g, n.b * 0.8, n.a);
    }
  outColor = grown;
}
