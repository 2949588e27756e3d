#version 330 core
// Generalized Kuwahara filter (Papari, Petkov & Campisi, IEEE TIP 2007): a disc split into 8
// smoothly overlapping sectors with Gaussian radial falloff; sector means are blended with
// weights 1 / (1 + sigma^q), so flat sectors dominate and edges stay sharp without the square
// filter's block artefacts. Sector weights are a trig-free polynomial bump computed four
// sectors at a time (vec4), and loops have constant bounds so llvmpipe unrolls them: dynamic
// array indexing or per-sector trigonometry is several times slower there.
in vec2 vUv;
out vec4 outColor;
uniform sampler2D uInput;  // premultiplied colour
uniform vec2 uSize;
uniform int uRadius;
uniform int uStep;         // tap spacing: large radii sample a sparse grid (cost stays ~81 taps)
uniform float uSharpness;  // q

const float PI = 3.14159265;

void main() {
  vec4 m[8];
  vec3 s[8];
  float w[8];
  for (int k = 0; k < 8; ++k) {
    m[k] = vec4(0.0);
    s[k] = vec3(0.0);
    w[k] = 0.0;
  }
  ivec2 p = ivec2(gl_FragCoord.xy), last = ivec2(uSize) - 1;
  float r = float(uRadius);
  const vec4 ka = vec4(0.0, 1.0, 2.0, 3.0), kb = vec4(4.0, 5.0, 6.0, 7.0);
  int n = uRadius / uStep;
  for (int y = -n; y <= n; ++y)
    for (int x = -n; x <= n; ++x) {
      vec2 o = vec2(x, y) * float(uStep);
      float d2 = dot(o, o);
      if (d2 > (r + 0.5) * (r + 0.5)) continue;
      vec4 c = texelFetch(uInput, clamp(p + ivec2(o), ivec2(0), last), 0);
      vec3 c2 = c.rgb * c.rgb;
      float g = exp(-2.0 * d2 / (r * r));
      vec4 wa, wb;
      if (d2 < 0.25) {  // the centre belongs to every sector
        wa = vec4(g);
        wb = vec4(g);
      } else {
        float a = atan(o.y, o.x) * (4.0 / PI);  // sector units, -4..4
        vec4 da = abs(mod(a - ka + 12.0, 8.0) - 4.0);
        vec4 db = abs(mod(a - kb + 12.0, 8.0) - 4.0);
        wa = max(vec4(0.0), 1.0 - da * da);
        wb = max(vec4(0.0), 1.0 - db * db);
        wa *= wa * g;
        wb *= wb * g;
      }
      for (int k = 0; k < 4; ++k) {
        m[k] += c * wa[k];
        s[k] += c2 * wa[k];
        w[k] += wa[k];
        m[k + 4] += c * wb[k];
        s[k + 4] += c2 * wb[k];
        w[k + 4] += wb[k];
      }
    }
  vec4 sum = vec4(0.0);
  float total = 0.0;
  for (int k = 0; k < 8; ++k) {
    vec4 mean = m[k] / max(w[k], 1e-6);
    vec3 v = abs(s[k] / max(w[k], 1e-6) - mean.rgb * mean.rgb);
    float sigma2 = (v.r + v.g + v.b) * 255.0;
    float alpha = 1.0 / (1.0 + pow(sigma2, 0.5 * uSharpness));
    sum += mean * alpha;
    total += alpha;
  }
  outColor = sum / total;
}
