#version 330 core
// F1, the reference look: ambient + Lambert diffuse + a Blinn-Phong highlight from a
// camera-relative key light, lit in linear space and written sRGB-encoded. The highlight's
// colour and width come from the material's metal and roughness; metals reflect the ambient
// in their own colour instead of diffusing it; occlusion darkens the ambient; emissive adds
// light that nothing takes away.
#include "material.glsl"
#include "lighting.glsl"
#include "gbuffer.glsl"

uniform float uSpecular;  // multiplies the material's highlight
uniform bool uUseTexture;

void main() {
  vec3 v = viewDirection();
  Surface s = surface(v);
  if (!uUseTexture) {  // the material's colours without its base colour map
    s.albedo = baseFactor();
    s.diffuse = s.albedo.rgb * (1.0 - s.metallic);
    s.f0 = mix(uSpecularColor, s.albedo.rgb, s.metallic);
  }
  vec3 n = s.normal;
  float diffuse = lambert(n);
  vec3 lit = s.albedo.rgb;
  if (!s.unlit) {
    vec3 specular = blinnPhongSpecular(s, v, uLightDir);
    lit = (s.diffuse + s.f0 * s.metallic) * uAmbient * s.occlusion +
          s.diffuse * uLightIntensity * diffuse + specular * uLightIntensity * uSpecular;
  }
  lit += s.emissive;
  writeGBuffer(lit, s.albedo.rgb, n, s.unlit ? 1.0 : diffuse, s.unlit ? 1.0 : diffuse);
}
