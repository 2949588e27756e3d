#version 330 core
// pbr: Cook-Torrance (GGX distribution, height-correlated Smith-GGX visibility, Schlick
// Fresnel) for the key light as a punctual light, and image-based lighting from a prefiltered
// equirectangular environment (split sum, Karis 2013), with the multiple-scattering energy
// compensation of Fdez-Aguera 2019 so rough metals do not lose light. Exposure, then tone
// mapping, then sRGB. The environment's conventions are renderer/core's environment.hpp.
// PBR_TONEMAP (#define, pbr_style.cpp): 0 none (clip), 1 Khronos PBR Neutral, 2 ACES (fit).
#ifndef PBR_TONEMAP
#define PBR_TONEMAP 1
#endif
#include "material.glsl"
#include "lighting.glsl"
#include "gbuffer.glsl"

uniform sampler2D uIrradiance;       // equirectangular, (1/pi) cosine-convolved radiance
uniform sampler3D uSpecularEnv;      // slice i: GGX-prefiltered for roughness i / (layers - 1)
uniform sampler2D uBrdfLut;          // (A, B) by (N.V, roughness)
uniform float uSpecularLayers;
uniform mat3 uViewToWorld;           // view-space directions to the environment's world space
uniform float uEnvironmentIntensity;
uniform float uExposure;             // linear multiplier (2^EV)

const float kPi = 3.14159265358979;

vec2 equirectUv(vec3 d) {
  return vec2(atan(d.x, -d.z) / (2.0 * kPi) + 0.5, acos(clamp(d.y, -1.0, 1.0)) / kPi);
}

// Slice centres are at (i + 0.5) / layers: the 3D texture's linear filter across slices is the
// mix of the two levels around roughness * (layers - 1), in one fetch.
vec3 specularEnvironment(vec3 worldDir, float roughness) {
  float layer = roughness * (uSpecularLayers - 1.0);
  return texture(uSpecularEnv, vec3(equirectUv(worldDir), (layer + 0.5) / uSpecularLayers)).rgb;
}

float distributionGgx(float nh, float a2) {
  float d = nh * nh * (a2 - 1.0) + 1.0;
  return a2 / (kPi * d * d);
}

float visibilitySmithGgx(float nl, float nv, float a2) {
  float gv = nl * sqrt(nv * nv * (1.0 - a2) + a2);
  float gl = nv * sqrt(nl * nl * (1.0 - a2) + a2);
  return 0.5 / max(gv + gl, 1e-6);
}

// x^5 by multiplication: llvmpipe's pow is an exp2(log2) polynomial, several times dearer.
float pow5(float x) {
  float x2 = x * x;
  return x2 * x2 * x;
}

vec3 fresnelSchlick(vec3 f0, float vh) { return f0 + (1.0 - f0) * pow5(1.0 - vh); }

vec3 toneMap(vec3 c) {
#if PBR_TONEMAP == 1
  // Khronos PBR Neutral: base colours under white light come out as authored.
  const float startCompression = 0.8 - 0.04;
  const float desaturation = 0.15;
  float x = min(c.r, min(c.g, c.b));
  float offset = x < 0.08 ? x - 6.25 * x * x : 0.04;
  c -= offset;
  float peak = max(c.r, max(c.g, c.b));
  if (peak < startCompression) return c;
  const float d = 1.0 - startCompression;
  float newPeak = 1.0 - d * d / (peak + d - startCompression);
  c *= newPeak / peak;
  float g = 1.0 - 1.0 / (desaturation * (peak - newPeak) + 1.0);
  return mix(c, vec3(newPeak), g);
#elif PBR_TONEMAP == 2
  return clamp((c * (2.51 * c + 0.03)) / (c * (2.43 * c + 0.59) + 0.14), 0.0, 1.0);
#else
  return c;
#endif
}

void main() {
  vec3 v = viewDirection();
  Surface s = surface(v);
  vec3 n = s.normal;
  float nl = lambert(n);
  if (s.unlit) {  // KHR_materials_unlit: the base colour as is, no exposure, no tone mapping
    writeGBuffer(s.albedo.rgb, s.albedo.rgb, n, 1.0, 1.0);
    return;
  }
  float nv = clamp(dot(n, v), 1e-4, 1.0);
  float a = max(s.roughness * s.roughness, 2e-3);
  float a2 = a * a;

  // The key light: a punctual light of radiance uLightIntensity (so that Lambert gives
  // albedo x N.L x intensity, as in the other styles).
  vec3 h = normalize(uLightDir + v);
  vec3 f = fresnelSchlick(s.f0, max(dot(v, h), 0.0));
  vec3 direct = vec3(0.0);
  if (nl > 0.0) {
    vec3 specular = f * distributionGgx(max(dot(n, h), 0.0), a2) * visibilitySmithGgx(nl, nv, a2);
    direct = ((1.0 - f) * s.diffuse + kPi * specular) * nl * uLightIntensity;
  }

  // The environment, split sum with multiple scattering.
  vec3 worldN = normalize(uViewToWorld * n);
  vec3 worldR = normalize(uViewToWorld * reflect(-v, n));
  vec2 ab = texture(uBrdfLut, vec2(nv, s.roughness)).rg;
  vec3 fr = max(vec3(1.0 - s.roughness), s.f0) - s.f0;
  vec3 ks = s.f0 + fr * pow5(1.0 - nv);
  vec3 fssEss = ks * ab.x + ab.y;
  float ems = 1.0 - (ab.x + ab.y);
  vec3 fAvg = s.f0 + (1.0 - s.f0) / 21.0;
  vec3 fmsEms = ems * fssEss * fAvg / (1.0 - ems * fAvg);
  vec3 kd = s.diffuse * (1.0 - fssEss - fmsEms);
  vec3 irradiance = texture(uIrradiance, equirectUv(worldN)).rgb;
  vec3 ambient = fssEss * specularEnvironment(worldR, s.roughness) + (fmsEms + kd) * irradiance;
  ambient *= uEnvironmentIntensity * s.occlusion;
  // The ambient control: a uniform fill on top of the environment, as in the other styles.
  ambient += (s.diffuse + s.f0 * s.metallic) * uAmbient * s.occlusion;

  vec3 radiance = (direct + ambient + s.emissive) * uExposure;
  writeGBuffer(toneMap(radiance), s.albedo.rgb, n, nl, nl);
}
