#version 330 core
// One line end per CELL x CELL block of line_ends.frag's output (a pass at 1/CELL size): the
// outermost end pixel of the block (farthest along its own outward direction), so that
// line_runon.frag finds the ends near a pixel in 2x2 texels instead of searching the image.
// Out: x the end pixel relative to the block's corner (x * CELL + y, exact in a half float), yz
// its outward direction (cos, sin), w its mask strength (0: the block has no end). CELL is a
// #define (the loops unroll).
in vec2 vUv;
out vec4 outColor;

uniform sampler2D uEnds;
uniform vec2 uFullSize;
#ifndef CELL
#define CELL 16
#endif

const float kPi = 3.14159265;

void main() {
  ivec2 corner = ivec2(gl_FragCoord.xy) * CELL;
  ivec2 last = ivec2(uFullSize) - 1;
  vec4 best = vec4(0.0);
  float bestAlong = -1e9;
  for (int y = 0; y < CELL; ++y)
    for (int x = 0; x < CELL; ++x) {
      ivec2 q = min(corner + ivec2(x, y), last);
      vec4 e = texelFetch(uEnds, q, 0);
      if (e.a <= 0.0) continue;
      float angle = (e.a - 0.02) / 0.98 * 2.0 * kPi - kPi;
      vec2 d = vec2(cos(angle), sin(angle));
      float along = dot(vec2(q - corner), d);
      if (along > bestAlong) {
        bestAlong = along;
        best = vec4(float((q.x - corner.x) * CELL + (q.y - corner.y)), d, e.r);
      }
    }
  outColor = best;
}
