#version 330 core
// Watercolor, the paint (after Bousseau et al., NPAR 2006, and Montesdeoca et al., 2017):
// wobbling by the paper's gradient, colour bleeding across band borders, pigment density
// variation C' = C - (C - C^2)(d - 1) from turbulence and dispersion noise, edge darkening,
// granulation into the paper's valleys, and the paper itself under and over everything.
#include "procedural.glsl"

in vec2 vUv;
out vec4 outColor;

uniform sampler2D uInput;    // abstracted colour, premultiplied
uniform sampler2D uBlurred;  // the same, box-blurred over bleed_radius (bleeding)
uniform sampler2D uEdgeBlur; // the same, box-blurred over edge_width (pooling, gaps)
uniform vec2 uTexel;
uniform vec2 uSize;
uniform vec4 uBackground;
uniform vec3 uPaperColor;    // sRGB
uniform float uWobble;       // pixels
uniform float uBleed;        // 0-1
uniform float uTurbulence;   // 0-1
uniform float uDispersion;   // 0-1
uniform float uEdgeDarkening;
uniform float uGranulation;
uniform float uPaperStrength;
uniform float uDilution;     // 0-1: water in the wash; paper shows through the pigment
uniform float uGaps;         // 0-1: paper gaps and darker overlaps where two washes meet
uniform float uDryBrush;     // 0-1: the brush skips the paper's peaks near a wash's edge
uniform vec3 uPoolColor;     // sRGB: the pigment a white wash leaves along its edge (shade_color)

vec3 density(vec3 c, float d) { return c - (c - c * c) * (d - 1.0); }

void main() {
  vec2 frag = vUv * uSize;
  float paper = paperAt(frag);
  vec2 e = vec2(1.5, 0.0);
  vec2 grad = vec2(paperAt(frag + e.xy) - paperAt(frag - e.xy), paperAt(frag + e.yx) - paperAt(frag - e.yx));
  vec2 uv = vUv + grad * uWobble * 4.0 * uTexel;

  vec4 p = texture(uInput, uv);
  vec4 b = texture(uBlurred, uv);
  vec4 eb = texture(uEdgeBlur, uv);
  vec3 c = p.a > 0.0 ? p.rgb / p.a : vec3(1.0);
  vec3 cb = b.a > 0.0 ? b.rgb / b.a : c;
  vec3 ce = eb.a > 0.0 ? eb.rgb / eb.a : c;
  float border = smoothstep(0.02, 0.12, length(c - cb));
  float meet = smoothstep(0.03, 0.1, length(c - ce));  // within edge_width of another wash
  // Wet-in-wet: at some borders (where the low noise says the paper was still wet) paint runs
  // into its neighbour; elsewhere the washes keep their edge.
  float wet = smoothstep(0.42, 0.58, texture(uNoiseLow, screenTexCoord(frag, 420.0) + 0.37).r);
  c = mix(c, cb, uBleed * border * wet);
  float alpha = mix(p.a, max(p.a, b.a * 0.85), uBleed * wet * smoothstep(0.05, 0.4, b.a - p.a));

  // Pigment density: low-frequency turbulence and high-frequency dispersion.
  float turb = texture(uNoiseLow, screenTexCoord(frag, 700.0)).r - 0.5;
  float disp = texture(uNoiseHigh, screenTexCoord(frag, 512.0)).r - 0.5;
  float d = 1.0 + uTurbulence * turb * 2.4 + uDispersion * disp * 1.6;
  // Edge darkening: pigment pools along the boundary of each wash, within edge_width of where it
  // ends (alpha falls off) or meets another colour, darkest right at the boundary.
  float rim = clamp((p.a - eb.a) * 3.0, 0.0, 1.0) + meet * 0.7 * (1.0 - wet * uBleed);
  d += uEdgeDarkening * rim;
  // Gaps and overlaps where two washes meet: here a thread of paper left between them, there
  // the second wash laid over the first (darker).
  float n2 = texture(uNoiseLow, screenTexCoord(frag, 260.0) + vec2(0.71, 0.13)).r;
  float gap = uGaps * meet * (1.0 - wet) * smoothstep(0.62, 0.72, n2);
  d += uGaps * meet * smoothstep(0.38, 0.28, n2) * 0.8;
  c = 1.0 - (1.0 - c) * (1.0 - uDilution);  // a transparent wash, lighter than the body colour
  c = clamp(density(c, d), 0.0, 1.0);
  // Density darkens pigment, and a white wash has none: where the paper itself is the colour,
  // the wash's edge is a tide line of the shade colour, so a white model keeps its silhouette.
  float pale = smoothstep(0.86, 0.97, min(c.r, min(c.g, c.b)));
  float tide = clamp((p.a - eb.a) * 3.0, 0.0, 1.0) * pale * min(uEdgeDarkening * 0.5, 1.0);
  c = mix(c, mix(vec3(1.0), uPoolColor, 0.75), tide);
  // Granulation: pigment settles into the paper's valleys.
  c = pow(c, vec3(1.0 + uGranulation * (1.0 - paper) * 1.5));
  // Dry brush: near a wash's edge the brush skips the paper's peaks; and the gaps.
  float dry = uDryBrush * smoothstep(0.55, 0.8, paper) * (0.25 + clamp((p.a - eb.a) * 3.0, 0.0, 1.0));
  c = mix(c, vec3(1.0), clamp(max(dry, gap), 0.0, 1.0));

  float sheet = mix(1.0, 0.82 + 0.18 * paper, uPaperStrength);
  vec3 paperRgb = uPaperColor * sheet;
  vec4 painted = vec4(c * paperRgb, 1.0) * alpha;
  vec4 result = uBackground.a > 0.5 ? painted + vec4(uBackground.rgb * paperRgb, 1.0) * (1.0 - alpha) : painted;
  result.rgb = max(result.rgb, vec3(0.06) * result.a);  // watercolor is never pure black
  outColor = result;
}
