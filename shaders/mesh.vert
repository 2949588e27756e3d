#version 330 core
// Transforms mesh vertices into view space for the lit passes.
layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;
layout(location = 2) in vec2 aUv;
layout(location = 3) in vec4 aColor;
layout(location = 4) in vec4 aTangent;  // xyz along +u, w the bitangent's sign; 0 = none
layout(location = 5) in vec2 aUv1;

uniform mat4 uModelView;
uniform mat3 uNormalMatrix;
uniform mat4 uProjection;

out vec3 vPositionView;
out vec3 vNormalView;
out vec2 vUv;
out vec4 vColor;
out vec3 vModelPosition;  // mesh space, for textures fixed to the surface
out vec3 vModelNormal;
out vec4 vTangentView;
out vec2 vUv1;

void main() {
  vec4 p = uModelView * vec4(aPosition, 1.0);
  vPositionView = p.xyz;
  vNormalView = uNormalMatrix * aNormal;
  vUv = aUv;
  vColor = aColor;
  vModelPosition = aPosition;
  vModelNormal = aNormal;
  // Tangents are surface directions: they transform with the model-view, not the normal matrix.
  vTangentView = vec4(mat3(uModelView) * aTangent.xyz, aTangent.w);
  vUv1 = aUv1;
  gl_Position = uProjection * p;
}
