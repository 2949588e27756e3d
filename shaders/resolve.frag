#version 330 core
// Multisample resolve of the scene's attachments in one pass: each output is the mean of its
// samples (what glBlitFramebuffer gives). A shader because llvmpipe builds its blit shaders anew
// in every process, outside Mesa's disk cache: ~60 ms of a cold render; this one is cached.
// resolve_color.frag is the colour-only variant.
#include "resolve_samples.glsl"

uniform sampler2DMS uSamples0;
uniform sampler2DMS uSamples1;
uniform sampler2DMS uSamples2;
uniform sampler2DMS uSamples3;
uniform int uMask;  // bit i: attachment i is present and wanted

layout(location = 0) out vec4 out0;
layout(location = 1) out vec4 out1;
layout(location = 2) out vec4 out2;
layout(location = 3) out vec4 out3;

void main() {
  ivec2 p = ivec2(gl_FragCoord.xy);
  out0 = (uMask & 1) != 0 ? mean(uSamples0, p) : vec4(0.0);
  out1 = (uMask & 2) != 0 ? mean(uSamples1, p) : vec4(0.0);
  out2 = (uMask & 4) != 0 ? mean(uSamples2, p) : vec4(0.0);
  out3 = (uMask & 8) != 0 ? mean(uSamples3, p) : vec4(0.0);
}
