// Shared by the lit fragment shaders: material inputs and the surface normal facing the viewer.
uniform sampler2D uBaseTexture;
uniform bool uHasTexture;
uniform vec4 uBaseColor;     // linear
uniform vec3 uSpecularColor;
uniform float uShininess;
uniform bool uOrthographic;

in vec3 vPositionView;
in vec3 vNormalView;
in vec2 vUv;
in vec4 vColor;
in vec3 vModelPosition;
in vec3 vModelNormal;

// Base colour in linear space: factor x vertex colour x texture (textures are sRGB textures).
vec4 albedo() {
  vec4 c = uBaseColor * vColor;
  if (uHasTexture) c *= texture(uBaseTexture, vUv);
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
  vec4 c = uBaseColor * vColor;
  if (!uHasTexture || radius <= 0) return uHasTexture ? c * texture(uBaseTexture, vUv) : c;
  vec2 texel = 1.0 / vec2(textureSize(uBaseTexture, 0));
  vec4 sum = vec4(0.0);
  for (int y = -radius; y <= radius; ++y)
    for (int x = -radius; x <= radius; ++x) sum += texture(uBaseTexture, vUv + vec2(x, y) * texel);
  return c * sum / float((2 * radius + 1) * (2 * radius + 1));
}

// The triangle's own normal (constant over it), facing the viewer.
vec3 flatNormal(vec3 v) {
  vec3 n = normalize(cross(dFdx(vPositionView), dFdy(vPositionView)));
  return dot(n, v) < 0.0 ? -n : n;
}

float luminance(vec3 c) { return dot(c, vec3(0.2126, 0.7152, 0.0722)); }
