// Reading the resolved G-buffer in post passes. Multisample resolve averages covered and
// empty samples, so every attribute arrives multiplied by coverage (alpha of the colour
// buffer); dividing by it recovers the surface's own value at anti-aliased edges.
uniform sampler2D uColor;        // premultiplied shaded colour, alpha = coverage
uniform sampler2D uNormalDepth;  // view normal, depth / bounding radius (x coverage)
uniform sampler2D uSurface;      // ids, N.L, band (x coverage)
uniform vec2 uTexel;
uniform vec2 uSize;

const float kBackgroundDepth = 50.0;  // in bounding radii: far behind any surface

float coverageAt(vec2 uv) { return texture(uColor, uv).a; }

float depthAt(vec2 uv) {
  float a = coverageAt(uv);
  return a < 0.5 ? kBackgroundDepth : texture(uNormalDepth, uv).w / a;
}

vec3 normalAt(vec2 uv) {
  vec3 n = texture(uNormalDepth, uv).xyz;
  return length(n) > 1e-6 ? normalize(n) : vec3(0.0, 0.0, 1.0);
}

vec4 surfaceAt(vec2 uv) {
  float a = coverageAt(uv);
  return a < 0.5 ? vec4(0.0) : texture(uSurface, uv) / a;
}
