// Band table lookup, the GLSL twin of renderer/core/src/bands.cpp (unit-tested there).
// BAND_MODE 0 "floor": the value of the last edge with i >= edge; 1 "threshold": i > edge;
// 2 "nearest": the nearest value. BAND_FEATHERED: blend across each edge over uBandFeather.
// BAND_COUNT: number of values (edges = count - 1). All three are #defines set by
// band_uniforms.cpp, so the loop unrolls and no mode is evaluated in vain.
#ifndef BAND_MODE
#define BAND_MODE 0
#endif
#ifndef BAND_COUNT
#define BAND_COUNT 3
#endif
#ifndef BAND_FEATHERED
#define BAND_FEATHERED 0
#endif
uniform float uBandValues[BAND_COUNT];
uniform float uBandEdges[BAND_COUNT];
uniform float uBandFeather;

float bandEdge(int k) {  // edge below value k (k >= 1)
#if BAND_MODE == 2
  return 0.5 * (uBandValues[k - 1] + uBandValues[k]);
#else
  return uBandEdges[k - 1];
#endif
}

float bandValue(float i) {
  float value = uBandValues[0];
  for (int k = 1; k < BAND_COUNT; ++k) {
    float e = bandEdge(k);
#if BAND_FEATHERED
    float s = smoothstep(e - 0.5 * uBandFeather, e + 0.5 * uBandFeather, i);
#elif BAND_MODE == 1
    float s = float(i > e);
#else
    float s = float(i >= e);
#endif
    value += (uBandValues[k] - uBandValues[k - 1]) * s;
  }
  return value;
}
