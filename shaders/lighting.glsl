// The key light and the lighting terms styles build on.
uniform vec3 uLightDir;  // towards the light, view space, unit
uniform float uLightIntensity;
uniform float uAmbient;

float lambert(vec3 n) { return max(dot(n, uLightDir), 0.0); }

float blinnHalf(vec3 n, vec3 v) { return max(dot(n, normalize(uLightDir + v)), 0.0); }
