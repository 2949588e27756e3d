// G-buffer outputs shared by every scene shader (see GBufferOutput in renderer/gl/src/style.hpp).
// The normal travels octahedron-encoded in two 8-bit channels beside the two ids, so edges need
// one multisampled attachment (resolve.frag decodes it and adds the depth buffer's depth).
layout(location = 0) out vec4 outColor;    // the style's shaded colour, sRGB
layout(location = 1) out vec4 outAlbedo;   // surface colour, sRGB
layout(location = 2) out vec4 outNormal;   // octahedral view normal (xy), object id, material id
layout(location = 3) out vec4 outShading;  // -, -, N.L, band value

uniform float uObjectId;    // (instance % 255 + 1) / 255
uniform float uMaterialId;  // (material % 255 + 1) / 255

// Unit vector -> [0, 1]^2 (octahedral mapping; decoded in resolve.frag).
vec2 octahedralEncode(vec3 n) {
  n /= abs(n.x) + abs(n.y) + abs(n.z);
  vec2 e = n.z >= 0.0 ? n.xy : (1.0 - abs(n.yx)) * vec2(n.x >= 0.0 ? 1.0 : -1.0, n.y >= 0.0 ? 1.0 : -1.0);
  return e * 0.5 + 0.5;
}

void writeGBuffer(vec3 shadedLinear, vec3 albedoLinear, vec3 n, float nDotL, float band) {
  // Alpha: coverage, and a BLEND surface's opacity (blended over what is behind, gpu_scene.cpp).
  outColor = vec4(encodeSrgb(shadedLinear), gSurfaceAlpha);
  outAlbedo = vec4(encodeSrgb(albedoLinear), gSurfaceAlpha);
  outNormal = vec4(octahedralEncode(n), uObjectId, uMaterialId);
  outShading = vec4(0.0, 0.0, clamp(nDotL, 0.0, 1.0), band);
}
