#version 330 core
// The classic Kuwahara filter (the thesis's, after Hall 2007): the (2r+1)^2 window is split
// into four overlapping (r+1)^2 quadrants; the mean of the one with the lowest variance wins.
in vec2 vUv;
out vec4 outColor;
uniform sampler2D uInput;  // premultiplied colour
uniform vec2 uTexel;
uniform int uRadius;

void main() {
  vec4 mean[4];
  vec3 sq[4];
  for (int q = 0; q < 4; ++q) {
    mean[q] = vec4(0.0);
    sq[q] = vec3(0.0);
  }
  ivec2 lo[4] = ivec2[4](ivec2(-uRadius, -uRadius), ivec2(0, -uRadius), ivec2(-uRadius, 0), ivec2(0, 0));
  for (int q = 0; q < 4; ++q)
    for (int y = 0; y <= uRadius; ++y)
      for (int x = 0; x <= uRadius; ++x) {
        vec4 c = texture(uInput, vUv + vec2(lo[q] + ivec2(x, y)) * uTexel);
        mean[q] += c;
        sq[q] += c.rgb * c.rgb;
      }
  float n = float((uRadius + 1) * (uRadius + 1));
  float best = 1e20;
  vec4 result = mean[0] / n;
  for (int q = 0; q < 4; ++q) {
    vec4 m = mean[q] / n;
    vec3 v = sq[q] / n - m.rgb * m.rgb;
    float variance = v.r + v.g + v.b;
    if (variance < best) {
      best = variance;
      result = m;
    }
  }
  outColor = result;
}
