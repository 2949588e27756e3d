// Mean of a pixel's samples in a multisampled attachment (the MSAA resolve).
uniform int uSampleCount;

vec4 mean(sampler2DMS s, ivec2 p) {
  if (uSampleCount == 4) {  // the default: unrolled, ~10% faster on llvmpipe than the loop
    return 0.25 * (texelFetch(s, p, 0) + texelFetch(s, p, 1) + texelFetch(s, p, 2) +
                   texelFetch(s, p, 3));
  }
  vec4 sum = vec4(0.0);
  for (int i = 0; i < uSampleCount; ++i) sum += texelFetch(s, p, i);
  return sum / float(uSampleCount);
}
