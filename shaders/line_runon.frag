#version 330 core
// Tapers and run-ons at the ends of an edge mask's lines, from the ends in the 2x2 cells nearest
// each pixel (line_end_cells.frag): every end within CELL / 2 pixels. Along a line, within uTaperLength of an end, b falls from 1
// to 0 at the end (the line pass narrows the line by it) and the strength r by uFade of it (a
// lifted pencil); past the end, a run-on of uRunOn pixels continues the line in its own
// direction, fading. Out: r the strength, g the kind, b the taper, a 0.
in vec2 vUv;
out vec4 outColor;

uniform sampler2D uEnds;   // line_ends.frag's: r, g the mask
uniform sampler2D uCells;  // line_end_cells.frag's, one texel per CELL x CELL block
uniform float uTaperLength;  // pixels
uniform float uFade;         // share of the strength lost at an end
uniform float uRunOn;        // pixels
#ifndef CELL
#define CELL 16
#endif

void main() {
  ivec2 p = ivec2(gl_FragCoord.xy);
  vec2 edge = texelFetch(uEnds, p, 0).rg;
  ivec2 first = (p - CELL / 2) / CELL;  // of the 2x2 cells nearest p (p - CELL / 2 >= -CELL / 2)
  if (p.x < CELL / 2) first.x = -1;
  if (p.y < CELL / 2) first.y = -1;
  ivec2 lastCell = textureSize(uCells, 0) - 1;
  vec2 here = vec2(p) + 0.5;
  float taper = 1.0, runOn = 0.0;
  for (int y = 0; y <= 1; ++y)
    for (int x = 0; x <= 1; ++x) {
      ivec2 c = first + ivec2(x, y);
      if (any(lessThan(c, ivec2(0))) || any(greaterThan(c, lastCell))) continue;
      vec4 end = texelFetch(uCells, c, 0);
      if (end.w <= 0.0) continue;
      int at = int(end.x + 0.5);
      vec2 d = end.yz;
      vec2 v = here - (vec2(c * CELL + ivec2(at / CELL, at % CELL)) + 0.5);
      float along = dot(v, d), across = abs(dot(v, vec2(-d.y, d.x)));
      if (along <= 0.0 && across < 2.0)  // on the line, behind its end
        taper = min(taper, clamp(-along / uTaperLength, 0.0, 1.0));
      else if (along > 0.0 && along <= uRunOn)  // past it: a run-on, a pixel wide, fading
        runOn = max(runOn, max(end.w, 0.6) * (1.0 - 0.5 * along / uRunOn) *
                               clamp(1.25 - across, 0.0, 1.0));
    }
  float strength = edge.r * (1.0 - uFade * (1.0 - taper));
  outColor = vec4(max(strength, runOn), edge.g, taper, 0.0);
}
