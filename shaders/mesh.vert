#version 330 core
// Transforms mesh vertices into view space for the lit passes.
layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;
layout(location = 2) in vec2 aUv;
layout(location = 3) in vec4 aColor;

uniform mat4 uModelView;
uniform mat3 uNormalMatrix;
uniform mat4 uProjection;

out vec3 vPositionView;
out vec3 vNormalView;
out vec2 vUv;
out vec4 vColor;
out vec3 vModelPosition;  // mesh space, for textures fixed to the surface
out vec3 vModelNormal;

void main() {
  vec4 p = uModelView * vec4(aPosition, 1.0);
  vPositionView = p.xyz;
  vNormalView = uNormalMatrix * aNormal;
  vUv = aUv;
  vColor = aColor;
  vModelPosition = aPosition;
  vModelNormal = aNormal;
  gl_Position = uProjection * p;
}
