// G-buffer outputs shared by every scene shader (see GBufferOutput in renderer/src/style.hpp).
layout(location = 0) out vec4 outColor;        // the style's shaded colour, sRGB
layout(location = 1) out vec4 outAlbedo;       // surface colour, sRGB
layout(location = 2) out vec4 outNormal;       // view normal * 0.5 + 0.5 (depth: resolve.frag)
layout(location = 3) out vec4 outSurface;      // object id, material id, N.L, band value

uniform float uObjectId;    // (instance % 255 + 1) / 255
uniform float uMaterialId;  // (material % 255 + 1) / 255

void writeGBuffer(vec3 shadedLinear, vec3 albedoLinear, vec3 n, float nDotL, float band) {
  outColor = vec4(encodeSrgb(shadedLinear), 1.0);
  outAlbedo = vec4(encodeSrgb(albedoLinear), 1.0);
  outNormal = vec4(n * 0.5 + 0.5, 1.0);
  outSurface = vec4(uObjectId, uMaterialId, clamp(nDotL, 0.0, 1.0), band);
}
