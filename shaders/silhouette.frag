#version 330 core
// A faint line just outside the silhouette, where a neighbour's coverage exceeds the pixel's
// own: a white model on a white background (a lit face is the background's colour) keeps its
// outline, and so does any model on a background of its own colour. Only the coverage is
// read: inner edges and creases are the shading's to show.
in vec2 vUv;
out vec4 outColor;

uniform sampler2D uColor;  // premultiplied, alpha = coverage
uniform vec2 uTexel;
uniform float uStrength;   // the line's opacity where a pixel is uncovered beside a covered one
uniform vec3 uLineColor;   // sRGB

void main() {
  vec4 c = texture(uColor, vUv);
  float neighbour = 0.0;
  for (int y = -1; y <= 1; ++y)
    for (int x = -1; x <= 1; ++x)
      neighbour = max(neighbour, texture(uColor, vUv + vec2(x, y) * uTexel).a);
  float line = uStrength * max(0.0, neighbour - c.a);
  // Under the surface's own colour: partly covered edge pixels keep their anti-aliasing.
  outColor = c + (1.0 - c.a) * line * vec4(uLineColor, 1.0);
}
