// Band table lookup, the GLSL twin of renderer/src/bands.cpp (unit-tested there).
// mode 0 "floor": the value of the last edge with i >= edge; 1 "threshold": i > edge;
// 2 "nearest": the nearest value. feather > 0 blends across each edge over that width.
const int kMaxBands = 8;
uniform int uBandMode;
uniform int uBandCount;  // number of values; edges = count - 1
uniform float uBandValues[kMaxBands];
uniform float uBandEdges[kMaxBands];
uniform float uBandFeather;

float bandEdge(int k) {  // edge below value k (k >= 1)
  return uBandMode == 2 ? 0.5 * (uBandValues[k - 1] + uBandValues[k]) : uBandEdges[k - 1];
}

float bandValue(float i) {
  float value = uBandValues[0];
  for (int k = 1; k < kMaxBands; ++k) {
    if (k >= uBandCount) break;
    float e = bandEdge(k);
    float s;
    if (uBandFeather > 0.0)
      s = smoothstep(e - 0.5 * uBandFeather, e + 0.5 * uBandFeather, i);
    else
      s = (uBandMode == 1) ? float(i > e) : float(i >= e);
    value += (uBandValues[k] - uBandValues[k - 1]) * s;
  }
  return value;
}
