#version 330 core
// Generalized Kuwahara filter (Papari, Petkov & Campisi, IEEE TIP 2007): a disc split into 8
// smoothly overlapping sectors with Gaussian radial falloff; sector means are blended with
// weights 1 / (1 + sigma^q), so flat sectors dominate and edges stay sharp without the square
// filter's block artefacts.
in vec2 vUv;
out vec4 outColor;
uniform sampler2D uInput;  // premultiplied colour
uniform vec2 uTexel;
uniform int uRadius;
uniform float uSharpness;  // q

const int N = 8;
const float PI = 3.14159265;

void main() {
  vec4 m[N];
  vec3 s[N];
  float w[N];
  for (int k = 0; k < N; ++k) {
    m[k] = vec4(0.0);
    s[k] = vec3(0.0);
    w[k] = 0.0;
  }
  float r = float(uRadius);
  for (int y = -uRadius; y <= uRadius; ++y)
    for (int x = -uRadius; x <= uRadius; ++x) {
      vec2 o = vec2(x, y);
      float d = length(o);
      if (d > r + 0.5) continue;
      vec4 c = texture(uInput, vUv + o * uTexel);
      float g = exp(-2.0 * d * d / (r * r));
      if (d < 0.5) {  // the centre belongs to every sector
        for (int k = 0; k < N; ++k) {
          m[k] += c * g;
          s[k] += c.rgb * c.rgb * g;
          w[k] += g;
        }
        continue;
      }
      float a = atan(o.y, o.x) / (2.0 * PI / float(N));  // sector units
      for (int k = 0; k < N; ++k) {
        float delta = abs(mod(a - float(k) + float(N) * 0.5, float(N)) - float(N) * 0.5);
        float ws = delta < 1.0 ? 0.5 + 0.5 * cos(PI * delta) : 0.0;  // smooth, sums to 1
        float wk = ws * g;
        m[k] += c * wk;
        s[k] += c.rgb * c.rgb * wk;
        w[k] += wk;
      }
    }
  vec4 sum = vec4(0.0);
  float total = 0.0;
  for (int k = 0; k < N; ++k) {
    vec4 mean = m[k] / max(w[k], 1e-6);
    vec3 v = abs(s[k] / max(w[k], 1e-6) - mean.rgb * mean.rgb);
    float sigma2 = (v.r + v.g + v.b) * 255.0;
    float alpha = 1.0 / (1.0 + pow(sigma2, 0.5 * uSharpness));
    sum += mean * alpha;
    total += alpha;
  }
  outColor = sum / total;
}
