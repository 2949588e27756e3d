// Shared by the lit fragment shaders: the material (glTF metallic-roughness with every map,
// scene_import maps the other formats onto it) sampled at this fragment, and the normal facing
// the viewer. surface(v) is what styles call; it also cuts out MASK fragments.
//
// MATERIAL_FEATURES (gpu_scene.hpp, materialFeatures): what any material of the scene uses,
// compiled in so that a scene without normal maps pays nothing for them (llvmpipe runs both
// sides of uniform branches). Bits 0-6: a map of that MapKind; then the flags below.
#ifndef MATERIAL_FEATURES
#define MATERIAL_FEATURES 0
#endif
#define MATERIAL_MASK 128
#define MATERIAL_UNLIT 256
#define MATERIAL_HEIGHT 512
#define MATERIAL_UV1 1024
#define MATERIAL_BLEND 2048
#define MATERIAL_UV_TRANSFORM 4096
#define MATERIAL_SPEC_GLOSS 8192
#define MATERIAL_HAS(bits) ((MATERIAL_FEATURES & (bits)) != 0)
#define MAP_BASE 0
#define MAP_METAL_ROUGH 1
#define MAP_NORMAL 2
#define MAP_OCCLUSION 3
#define MAP_EMISSIVE 4
#define MAP_SPECULAR 5
#define MAP_OPACITY 6

uniform sampler2D uBaseTexture;       // unit 0, sRGB
uniform sampler2D uMetalRoughTexture; // unit 1: G roughness, B metallic
uniform sampler2D uNormalTexture;     // unit 2: tangent-space normal or height (uHeightBump)
uniform sampler2D uOcclusionTexture;  // unit 3: R
uniform sampler2D uEmissiveTexture;   // unit 4, sRGB
uniform sampler2D uSpecularTexture;   // unit 5, sRGB: RGB specular colour, A glossiness
uniform sampler2D uOpacityTexture;    // unit 6: R
uniform int uMapMask;    // bit k: this material has map k
uniform int uUv1Mask;    // bit k: map k reads UV set 1
uniform mat3 uUvTransform[7];  // per map: KHR_texture_transform (identity when none)
uniform bool uHasTexture;  // has a base colour map (the styles' "textured" tests)
uniform vec4 uBaseColor;   // linear
uniform float uMetallic;
uniform float uRoughness;
uniform vec3 uSpecularColor;  // a dielectric's F0; spec-gloss materials: the specular colour
uniform bool uSpecGloss;      // KHR_materials_pbrSpecularGlossiness: converted per pixel below
uniform vec3 uEmissive;       // linear
uniform float uNormalScale;
uniform float uOcclusionStrength;
uniform float uAlphaCutoff;
uniform int uAlphaMode;  // 0 opaque, 1 mask, 2 blend
uniform bool uUnlit;
uniform bool uHeightBump;
uniform bool uOrthographic;
uniform float uModelScale;  // 1 / bounding radius

in vec3 vPositionView;
in vec3 vNormalView;
in vec2 vUv;
in vec4 vColor;
in vec3 vModelPosition;
in vec3 vModelNormal;
in vec4 vTangentView;
in vec2 vUv1;

// The fragment's coverage for gbuffer.glsl: alpha for BLEND materials, 1 otherwise.
float gSurfaceAlpha = 1.0;

bool hasMap(int kind) { return ((uMapMask >> kind) & 1) != 0; }

vec2 mapUv(int kind) {
#if MATERIAL_HAS(MATERIAL_UV1)
  vec2 uv = ((uUv1Mask >> kind) & 1) != 0 ? vUv1 : vUv;
#else
  vec2 uv = vUv;
#endif
#if MATERIAL_HAS(MATERIAL_UV_TRANSFORM)
  uv = (uUvTransform[kind] * vec3(uv, 1.0)).xy;
#endif
  return uv;
}

// The base colour's factors: material x vertex colour, alpha x the opacity map.
vec4 baseFactor() {
  vec4 c = uBaseColor * vColor;
#if MATERIAL_HAS(1 << MAP_OPACITY)
  if (hasMap(MAP_OPACITY)) c.a *= texture(uOpacityTexture, mapUv(MAP_OPACITY)).r;
#endif
  return c;
}

// Base colour in linear space: the factors x the map (sRGB textures decode on read).
vec4 albedo() {
  vec4 c = baseFactor();
#if MATERIAL_HAS(1 << MAP_BASE)
  if (hasMap(MAP_BASE)) c *= texture(uBaseTexture, mapUv(MAP_BASE));
#endif
  return c;
}

vec3 viewDirection() {
  return uOrthographic ? vec3(0.0, 0.0, 1.0) : normalize(-vPositionView);
}

// Models often have inconsistent winding or normals: light the side the viewer sees.
vec3 facingNormal(vec3 v) {
  vec3 n = normalize(vNormalView);
  return dot(n, v) < 0.0 ? -n : n;
}

// The sRGB transfer curve, exact both ways (IEC 61966-2-1); C++ has the same in
// band_uniforms.cpp (srgbToLinear) for colour parameters.
vec3 encodeSrgb(vec3 linear) {
  vec3 c = clamp(linear, 0.0, 1.0);
  return mix(c * 12.92, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(0.0031308, c));
}

vec3 decodeSrgb(vec3 srgb) {
  vec3 c = clamp(srgb, 0.0, 1.0);
  return mix(c / 12.92, pow((c + 0.055) / 1.055, vec3(2.4)), step(0.04045, c));
}

// The base colour with the texture box-blurred over (2r+1)^2 texels (the thesis strips
// texture detail this way before banded lighting).
vec4 albedoBlurred(int radius) {
#if MATERIAL_HAS(1 << MAP_BASE)
  if (!hasMap(MAP_BASE) || radius <= 0) return albedo();
  vec2 uv = mapUv(MAP_BASE);
  vec2 texel = 1.0 / vec2(textureSize(uBaseTexture, 0));
  vec4 sum = vec4(0.0);
  for (int y = -radius; y <= radius; ++y)
    for (int x = -radius; x <= radius; ++x) sum += texture(uBaseTexture, uv + vec2(x, y) * texel);
  return baseFactor() * sum / float((2 * radius + 1) * (2 * radius + 1));
#else
  return albedo();
#endif
}

// The triangle's own normal (constant over it), facing the viewer.
vec3 flatNormal(vec3 v) {
  vec3 n = normalize(cross(dFdx(vPositionView), dFdy(vPositionView)));
  return dot(n, v) < 0.0 ? -n : n;
}

float luminance(vec3 c) { return dot(c, vec3(0.2126, 0.7152, 0.0722)); }

// The normal with the normal (or height) map applied; n faces the viewer, `flipped` says
// whether it was turned round (a back face), which turns the tangent frame round too.
vec3 mappedNormal(vec3 n, bool flipped) {
#if MATERIAL_HAS(1 << MAP_NORMAL)
  if (!hasMap(MAP_NORMAL)) return n;
  vec2 uv = mapUv(MAP_NORMAL);
  vec3 dpx = dFdx(vPositionView), dpy = dFdy(vPositionView);
#if MATERIAL_HAS(MATERIAL_HEIGHT)
  if (uHeightBump) {
    // Bump mapping from heights without tangents (Mikkelsen 2010): the map's full range is a
    // relief of 1% of the model's size, times the bump multiplier.
    float h = texture(uNormalTexture, uv).r * uNormalScale * 0.01 / max(uModelScale, 1e-30);
    vec3 r1 = cross(dpy, n), r2 = cross(n, dpx);
    float det = dot(dpx, r1);
    vec3 grad = sign(det) * (dFdx(h) * r1 + dFdy(h) * r2);
    return normalize(abs(det) * n - grad);
  }
#endif
  vec3 t, b;
  if (dot(vTangentView.xyz, vTangentView.xyz) > 1e-8) {
    t = normalize(vTangentView.xyz - n * dot(n, vTangentView.xyz));
    b = cross(n, t) * (vTangentView.w < 0.0 ? -1.0 : 1.0);
    if (flipped) b = -b;  // n turned round, t not: keep the frame's handedness
  } else {
    // No tangents: the cotangent frame from screen derivatives (Schüler 2013), with the
    // bitangent up the image (decreasing v), glTF's convention.
    vec2 dux = dFdx(uv), duy = dFdy(uv);
    vec3 px = cross(n, dpx), py = cross(dpy, n);
    t = py * dux.x + px * duy.x;
    b = -(py * dux.y + px * duy.y);
    float scale = inversesqrt(max(max(dot(t, t), dot(b, b)), 1e-30));
    t *= scale;
    b *= scale;
  }
  vec3 m = texture(uNormalTexture, uv).xyz * 2.0 - 1.0;
  m.xy *= uNormalScale;
  vec3 mapped = normalize(mat3(t, b, n) * m);
  return length(mapped) > 0.5 ? mapped : n;
#else
  return n;
#endif
}

// Everything a style shades with, at this fragment.
struct Surface {
  vec4 albedo;      // linear base colour (vertex colour, map) and alpha
  vec3 normal;      // view space, unit, facing the viewer, normal map applied
  vec3 diffuse;     // albedo x (1 - metallic): what diffuse light reflects
  vec3 f0;          // reflectance at normal incidence (metals: their colour)
  float metallic;
  float roughness;  // perceptual, 0-1
  float occlusion;  // 1 = none
  vec3 emissive;    // linear
  bool unlit;
};

#if MATERIAL_HAS(MATERIAL_SPEC_GLOSS)
float perceivedBrightness(vec3 c) { return sqrt(dot(c * c, vec3(0.299, 0.587, 0.114))); }

// Specular-glossiness to metallic-roughness as the Khronos converter does it (solveMetallic):
// a strong, coloured specular is a metal of that colour, so a spec-gloss gold bottle reflects
// its ambient in gold in every style, as its metal-rough twin does. A dielectric's (specular
// 0.04) is unchanged: metallic 0, base colour the diffuse.
void specularGlossinessToMetalRoughness(inout Surface s, inout vec3 specular) {
  const float dielectric = 0.04;
  float oneMinusSpecular = 1.0 - max(specular.r, max(specular.g, specular.b));
  float d = perceivedBrightness(s.albedo.rgb), sp = perceivedBrightness(specular);
  float m = 0.0;
  if (sp >= dielectric) {
    float b = d * oneMinusSpecular / (1.0 - dielectric) + sp - 2.0 * dielectric;
    float c = dielectric - sp;
    m = clamp((-b + sqrt(max(b * b - 4.0 * dielectric * c, 0.0))) / (2.0 * dielectric), 0.0, 1.0);
  }
  vec3 fromDiffuse = s.albedo.rgb * oneMinusSpecular / ((1.0 - dielectric) * max(1.0 - m, 1e-4));
  vec3 fromSpecular = (specular - dielectric * (1.0 - m)) / max(m, 1e-4);
  s.albedo.rgb = clamp(mix(fromDiffuse, fromSpecular, m * m), 0.0, 1.0);
  s.metallic = m;
  specular = vec3(dielectric);
}
#endif

// Samples the material; discards MASK fragments below the cutoff and sets gSurfaceAlpha.
Surface surface(vec3 v) {
  Surface s;
  s.albedo = albedo();
#if MATERIAL_HAS(MATERIAL_MASK)
  if (uAlphaMode == 1 && s.albedo.a < uAlphaCutoff) discard;
#endif
#if MATERIAL_HAS(MATERIAL_BLEND)
  gSurfaceAlpha = uAlphaMode == 2 ? clamp(s.albedo.a, 0.0, 1.0) : 1.0;
#endif
  vec3 geometric = normalize(vNormalView);
  bool flipped = dot(geometric, v) < 0.0;
  s.normal = mappedNormal(flipped ? -geometric : geometric, flipped);
  s.metallic = uMetallic;
  s.roughness = uRoughness;
  vec3 specular = uSpecularColor;
#if MATERIAL_HAS(1 << MAP_METAL_ROUGH)
  if (hasMap(MAP_METAL_ROUGH)) {
    vec4 mr = texture(uMetalRoughTexture, mapUv(MAP_METAL_ROUGH));
    s.roughness *= mr.g;
    s.metallic *= mr.b;
  }
#endif
#if MATERIAL_HAS(1 << MAP_SPECULAR)
  if (hasMap(MAP_SPECULAR)) {
    vec4 sg = texture(uSpecularTexture, mapUv(MAP_SPECULAR));
    specular *= sg.rgb;
    s.roughness = 1.0 - (1.0 - s.roughness) * sg.a;
  }
#endif
#if MATERIAL_HAS(MATERIAL_SPEC_GLOSS)
  if (uSpecGloss) specularGlossinessToMetalRoughness(s, specular);
#endif
  s.metallic = clamp(s.metallic, 0.0, 1.0);
  s.roughness = clamp(s.roughness, 0.0, 1.0);
  s.f0 = mix(specular, s.albedo.rgb, s.metallic);
  s.diffuse = s.albedo.rgb * (1.0 - s.metallic);
  s.occlusion = 1.0;
#if MATERIAL_HAS(1 << MAP_OCCLUSION)
  if (hasMap(MAP_OCCLUSION))
    s.occlusion = 1.0 + uOcclusionStrength * (texture(uOcclusionTexture, mapUv(MAP_OCCLUSION)).r - 1.0);
#endif
  s.emissive = uEmissive;
#if MATERIAL_HAS(1 << MAP_EMISSIVE)
  if (hasMap(MAP_EMISSIVE)) s.emissive *= texture(uEmissiveTexture, mapUv(MAP_EMISSIVE)).rgb;
#endif
  s.unlit = false;
#if MATERIAL_HAS(MATERIAL_UNLIT)
  s.unlit = uUnlit;
#endif
  return s;
}

// The colour cel and watercolor paint with: the base colour with its texture blurred over
// (2r+1)^2 texels; a spec-gloss material's converted base colour (surface()), unblurred, so a
// spec-gloss gold is painted gold as its metal-rough twin is.
vec3 paintBase(Surface s, int radius) {
#if MATERIAL_HAS(MATERIAL_SPEC_GLOSS)
  if (uSpecGloss) return s.albedo.rgb;
#endif
  return albedoBlurred(radius).rgb;
}

// The Blinn-Phong exponent with the highlight width of this GGX roughness (n = 2 / a^2 - 2,
// a = roughness^2, the usual equivalence; a floor keeps a polished surface's dot visible).
float blinnExponent(float roughness) {
  float a = max(roughness * roughness, 0.03);
  return clamp(2.0 / (a * a) - 2.0, 1.0, 2048.0);
}

// How much light a surface's key-light highlight sends to the viewer, per unit light: the
// Blinn-Phong lobe normalised ((n + 8) / 8) so that its energy follows F0 and roughness as a
// physically based highlight does, instead of a fixed peak.
vec3 blinnPhongSpecular(Surface s, vec3 v, vec3 lightDir) {
  float nl = dot(s.normal, lightDir);
  if (nl <= 0.0) return vec3(0.0);
  float n = blinnExponent(s.roughness);
  float nh = max(dot(s.normal, normalize(lightDir + v)), 0.0);
  return s.f0 * ((n + 8.0) / 8.0) * pow(nh, n) * nl;
}
