#version 330 core
// A soft contact shadow on the ground plane under the model, behind it: each empty (or partly
// covered) pixel's ray meets the plane y = uGroundY; the shadow is a soft ellipse over the
// model's footprint (its bounding box's x-z extent), composited under the premultiplied scene.
in vec2 vUv;
out vec4 outColor;

uniform sampler2D uColor;  // premultiplied, alpha = coverage
uniform mat4 uInverseViewProjection;
uniform float uGroundY;
uniform vec2 uFootprintCenter;
uniform vec2 uFootprintHalfSize;
uniform float uStrength;

void main() {
  vec4 scene = texture(uColor, vUv);
  vec4 near = uInverseViewProjection * vec4(vUv * 2.0 - 1.0, -1.0, 1.0);
  vec4 far = uInverseViewProjection * vec4(vUv * 2.0 - 1.0, 1.0, 1.0);
  near /= near.w;
  far /= far.w;
  float shadow = 0.0;
  float dy = far.y - near.y;
  if (abs(dy) > 1e-12) {
    float t = (uGroundY - near.y) / dy;
    if (t > 0.0 && t < 1.0) {
      vec2 ground = mix(near.xz, far.xz, t);
      float d = length((ground - uFootprintCenter) / uFootprintHalfSize);
      shadow = uStrength * (1.0 - smoothstep(0.35, 1.35, d));
    }
  }
  outColor = scene + (1.0 - scene.a) * vec4(0.0, 0.0, 0.0, shadow);
}
