#version 330 core
// One direction of a separable box mean over 2r+1 pixels (run twice for the 2-D box).
in vec2 vUv;
out vec4 outColor;
uniform sampler2D uInput;
uniform vec2 uTexel;
uniform vec2 uDirection;  // (1,0) or (0,1)
uniform int uRadius;

void main() {
  vec4 sum = vec4(0.0);
  for (int i = -uRadius; i <= uRadius; ++i) sum += texture(uInput, vUv + uDirection * uTexel * float(i));
  outColor = sum / float(2 * uRadius + 1);
}
