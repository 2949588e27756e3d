#version 330 core
// Resolves the scene's multisampled attachments into single-sampled textures in one pass.
// Colour and albedo: the mean of the samples (what glBlitFramebuffer gives). Sample attachment
// 2 holds an octahedral normal and the two ids, the depth buffer the depth: resolved output 2
// is the mean of (normal, view depth / bounding radius) and output 3's xy the mean of the ids,
// each sample weighted by its coverage (colour alpha), the G-buffer convention of
// gbuffer_read.glsl; output 3's zw are the mean N.L and band of sample attachment 3.
// A shader rather than a blit: llvmpipe builds its blit shaders anew in every process, outside
// Mesa's disk cache (~60 ms of a cold render), and a blit cannot decode normals or depth.
// #defines (renderer.cpp): RESOLVE_MASK, bit i = sample attachment i present; RESOLVE_SAMPLES.
#ifndef RESOLVE_MASK
#define RESOLVE_MASK 1
#endif
#ifndef RESOLVE_SAMPLES
#define RESOLVE_SAMPLES 4
#endif

uniform sampler2DMS uSamples0;  // colour (alpha = coverage)
uniform sampler2DMS uSamples1;  // albedo
uniform sampler2DMS uSamples2;  // octahedral normal, object id, material id
uniform sampler2DMS uSamples3;  // -, -, N.L, band
uniform sampler2DMS uDepthSamples;
uniform vec4 uDepthUnproject;   // projection[2][2], [3][2], [2][3], [3][3]
uniform float uDepthScale;      // 1 / bounding radius

layout(location = 0) out vec4 out0;
layout(location = 1) out vec4 out1;
layout(location = 2) out vec4 out2;
layout(location = 3) out vec4 out3;

vec3 octahedralDecode(vec2 e) {
  e = e * 2.0 - 1.0;
  vec3 n = vec3(e, 1.0 - abs(e.x) - abs(e.y));
  if (n.z < 0.0) n.xy = (1.0 - abs(n.yx)) * vec2(n.x >= 0.0 ? 1.0 : -1.0, n.y >= 0.0 ? 1.0 : -1.0);
  return normalize(n);
}

// View-space distance in bounding radii from a window-space depth (perspective or parallel).
float viewDepth(float windowDepth) {
  float z = windowDepth * 2.0 - 1.0;
  float zView = (uDepthUnproject.y - z * uDepthUnproject.w) /
                (z * uDepthUnproject.z - uDepthUnproject.x);
  return -zView * uDepthScale;
}

void main() {
  ivec2 p = ivec2(gl_FragCoord.xy);
  vec4 color = vec4(0.0), albedo = vec4(0.0), normalDepth = vec4(0.0), surface = vec4(0.0);
  for (int i = 0; i < RESOLVE_SAMPLES; ++i) {
    vec4 c = texelFetch(uSamples0, p, i);
    color += c;
#if (RESOLVE_MASK & 2) != 0
    albedo += texelFetch(uSamples1, p, i);
#endif
#if (RESOLVE_MASK & 4) != 0
    vec4 normalIds = texelFetch(uSamples2, p, i);
    normalDepth +=
        c.a * vec4(octahedralDecode(normalIds.xy), viewDepth(texelFetch(uDepthSamples, p, i).r));
    surface.xy += c.a * normalIds.zw;
#endif
#if (RESOLVE_MASK & 8) != 0
    surface.zw += c.a * texelFetch(uSamples3, p, i).zw;
#endif
  }
  const float scale = 1.0 / float(RESOLVE_SAMPLES);
  out0 = color * scale;
  out1 = albedo * scale;
  out2 = normalDepth * scale;
  out3 = surface * scale;
}
