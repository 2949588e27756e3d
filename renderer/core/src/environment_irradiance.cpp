// Irradiance by order-2 spherical harmonics (Ramamoorthi & Hanrahan 2001): the cosine lobe is
// nearly band-limited, so nine coefficients reproduce the convolution within a few percent, at
// a cost linear in the source's texels.
#include <algorithm>
#include <array>
#include <cmath>

#include "environment_sampling.hpp"

namespace atelier::envmap {

namespace {

constexpr double kPi = 3.14159265358979323846;

// The real SH basis Y_lm for l <= 2, in the order (0,0), (1,-1), (1,0), (1,1), (2,-2) ...
std::array<double, 9> basis(double x, double y, double z) {
  return {0.282095,
          0.488603 * y,
          0.488603 * z,
          0.488603 * x,
          1.092548 * x * y,
          1.092548 * y * z,
          0.315392 * (3.0 * z * z - 1.0),
          1.092548 * x * z,
          0.546274 * (x * x - y * y)};
}

// The clamped cosine's band factors A_l (pi, 2pi/3, pi/4), divided by pi for the 1/pi
// normalisation of the irradiance map.
constexpr double kBand[9] = {1.0, 2.0 / 3.0, 2.0 / 3.0, 2.0 / 3.0, 0.25, 0.25, 0.25, 0.25, 0.25};

}  // namespace

EnvironmentImage irradianceMap(const EnvironmentImage& source, int width) {
  const int w = source.width, h = source.height;
  // A texel's exact solid angle: its row's band (cos theta0 - cos theta1) over w columns. The
  // weights sum to 4 pi, so a uniform source projects exactly.
  std::vector<double> sinPhi(w), cosPhi(w);
  for (int x = 0; x < w; ++x) {
    const double phi = ((x + 0.5) / w - 0.5) * 2.0 * kPi;
    sinPhi[x] = std::sin(phi);
    cosPhi[x] = std::cos(phi);
  }
  std::array<glm::dvec3, 9> coefficients{};
  for (int y = 0; y < h; ++y) {
    const double theta = (y + 0.5) / h * kPi;
    const double band = std::cos(y * kPi / h) - std::cos((y + 1) * kPi / h);
    const double solidAngle = band * 2.0 * kPi / w;
    const double sinTheta = std::sin(theta), cosTheta = std::cos(theta);
    for (int x = 0; x < w; ++x) {
      const float* p = &source.rgb[(static_cast<std::size_t>(y) * w + x) * 3];
      const glm::dvec3 radiance = glm::dvec3(p[0], p[1], p[2]) * solidAngle;
      const auto yl = basis(sinTheta * sinPhi[x], cosTheta, -sinTheta * cosPhi[x]);
      for (int i = 0; i < 9; ++i) coefficients[i] += radiance * yl[i];
    }
  }
  for (int i = 0; i < 9; ++i) coefficients[i] *= kBand[i];

  EnvironmentImage out{width, std::max(1, width / 2), {}};
  out.rgb.resize(static_cast<std::size_t>(out.width) * out.height * 3);
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x) {
      const glm::vec3 n = equirectDirection((x + 0.5f) / out.width, (y + 0.5f) / out.height);
      const auto yl = basis(n.x, n.y, n.z);
      glm::dvec3 e(0.0);
      for (int i = 0; i < 9; ++i) e += coefficients[i] * yl[i];
      // Nine coefficients ring a little opposite a strong light: never below zero.
      float* o = &out.rgb[(static_cast<std::size_t>(y) * out.width + x) * 3];
      for (int k = 0; k < 3; ++k) o[k] = sanitizeRadiance(static_cast<float>(e[k]));
    }
  return out;
}

}  // namespace atelier::envmap
