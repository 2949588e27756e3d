#version 330 core
// F1, the reference look: ambient + Lambert diffuse + Phong specular from a camera-relative
// key light, lit in linear space and written sRGB-encoded.
#include "material.glsl"
#include "lighting.glsl"
#include "gbuffer.glsl"

uniform float uSpecular;  // multiplies the material's specular colour
uniform bool uUseTexture;

void main() {
  vec3 v = viewDirection();
  vec3 n = facingNormal(v);
  vec4 base = uUseTexture ? albedo() : uBaseColor * vColor;
  float diffuse = lambert(n);
  float specular = phongSpecular(n, v, uShininess);
  vec3 lit = base.rgb * (uAmbient + uLightIntensity * diffuse) +
             uSpecularColor * specular * uLightIntensity * uSpecular;
  writeGBuffer(lit, base.rgb, n, diffuse, diffuse);
}
