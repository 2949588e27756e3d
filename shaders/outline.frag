#version 330 core
// Widens an edge mask into anti-aliased lines of uWidth pixels and draws them over the colour
// (premultiplied), in a fixed colour or a darker shade of the region under the line.
in vec2 vUv;
out vec4 outColor;

uniform sampler2D uColor;  // premultiplied
uniform sampler2D uEdges;
uniform vec2 uTexel;
uniform float uWidth;      // pixels
uniform vec3 uLineColor;   // sRGB
uniform bool uDarkerShade;
uniform float uDarken;     // darker shade = region colour * uDarken
uniform float uOpacity;

void main() {
  float radius = 0.5 * uWidth;
  int reach = int(ceil(radius));
  float coverage = 0.0;
  vec2 source = vUv;
  for (int y = -reach; y <= reach; ++y)
    for (int x = -reach; x <= reach; ++x) {
      vec2 o = vec2(x, y);
      float w = clamp(radius + 0.5 - length(o), 0.0, 1.0);
      float e = texture(uEdges, vUv + o * uTexel).r * w;
      if (e > coverage) {
        coverage = e;
        source = vUv + o * uTexel;
      }
    }
  coverage *= uOpacity;
  vec4 base = texture(uColor, vUv);
  vec3 line = uLineColor;
  if (uDarkerShade) {
    vec4 region = texture(uColor, source);
    line = region.a > 0.0 ? region.rgb / region.a * uDarken : uLineColor;
  }
  outColor = vec4(line, 1.0) * coverage + base * (1.0 - coverage);
}
