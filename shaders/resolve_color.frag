#version 330 core
// resolve.frag for the colour attachment alone (styles without post passes on the G-buffer).
#include "resolve_samples.glsl"

uniform sampler2DMS uSamples0;

layout(location = 0) out vec4 out0;

void main() { out0 = mean(uSamples0, ivec2(gl_FragCoord.xy)); }
