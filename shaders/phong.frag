#version 330 core
// F1, the reference look: ambient + Lambert diffuse + Phong specular from a camera-relative
// key light, lit in linear space and written sRGB-encoded.
#include "material.glsl"

uniform vec3 uLightDir;  // towards the light, view space, unit
uniform float uLightIntensity;
uniform float uAmbient;

layout(location = 0) out vec4 outColor;

void main() {
  vec3 v = viewDirection();
  vec3 n = facingNormal(v);
  vec4 base = albedo();
  float diffuse = max(dot(n, uLightDir), 0.0);
  vec3 r = reflect(-uLightDir, n);
  float specular = diffuse > 0.0 ? pow(max(dot(r, v), 0.0), uShininess) : 0.0;
  vec3 lit = base.rgb * (uAmbient + uLightIntensity * diffuse) +
             uSpecularColor * specular * uLightIntensity;
  outColor = vec4(encodeSrgb(lit), 1.0);
}
