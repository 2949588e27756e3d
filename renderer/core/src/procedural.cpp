#include "atelier/core/procedural.hpp"

#include <algorithm>
#include <cmath>

namespace atelier {

std::uint64_t Random::next() {
  std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

double Random::uniform() {
  return static_cast<double>(next() >> 11) * 0x1.0p-53;
}

double GreyTexture::mean() const {
  double sum = 0;
  for (std::uint8_t t : texels) sum += t;
  return texels.empty() ? 0 : sum / (texels.size() * 255.0);
}

namespace {

// Tileable value noise: a lattice of random values, smoothly interpolated, wrapping at `cells`.
class ValueNoise {
 public:
  ValueNoise(Random& rng, int cells) : cells_(cells), lattice_(static_cast<size_t>(cells) * cells) {
    for (double& v : lattice_) v = rng.uniform();
  }
  double at(double x, double y) const {  // x, y in lattice units
    const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
    const double fx = x - x0, fy = y - y0;
    const double sx = fx * fx * (3 - 2 * fx), sy = fy * fy * (3 - 2 * fy);
    const auto v = [&](int i, int j) {
      return lattice_[static_cast<size_t>(((j % cells_) + cells_) % cells_) * cells_ +
                      ((i % cells_) + cells_) % cells_];
    };
    const double a = v(x0, y0) + (v(x0 + 1, y0) - v(x0, y0)) * sx;
    const double b = v(x0, y0 + 1) + (v(x0 + 1, y0 + 1) - v(x0, y0 + 1)) * sx;
    return a + (b - a) * sy;
  }

 private:
  int cells_;
  std::vector<double> lattice_;
};

std::uint8_t toByte(double v) {
  return static_cast<std::uint8_t>(std::clamp(std::lround(v * 255.0), 0L, 255L));
}

// Adds one anti-aliased, tapered stroke to `graphite` (wrapping around the tile edges).
void drawStroke(std::vector<float>& graphite, int size, double x0, double y0, double angle,
                double length, double width, double darkness, double bend) {
  const double dx = std::cos(angle), dy = std::sin(angle);
  const double nx = -dy, ny = dx;
  const double reach = length / 2 + width + std::abs(bend) + 2;
  const int minX = static_cast<int>(std::floor(x0 - reach)),
            maxX = static_cast<int>(std::ceil(x0 + reach));
  const int minY = static_cast<int>(std::floor(y0 - reach)),
            maxY = static_cast<int>(std::ceil(y0 + reach));
  for (int y = minY; y <= maxY; ++y)
    for (int x = minX; x <= maxX; ++x) {
      const double px = x + 0.5 - x0, py = y + 0.5 - y0;
      const double along = px * dx + py * dy;
      if (std::abs(along) > length / 2) continue;
      const double t = along / (length / 2);     // -1..1
      const double centre = bend * (1 - t * t);  // a slight arc, as a hand draws
      const double across = std::abs(px * nx + py * ny - centre);
      const double taper = 1 - t * t * t * t;  // pressure fades at both ends
      const double coverage = std::clamp(width * 0.5 * taper + 0.5 - across, 0.0, 1.0);
      if (coverage <= 0) continue;
      float& g = graphite[static_cast<size_t>(((y % size) + size) % size) * size +
                          ((x % size) + size) % size];
      g = static_cast<float>(1 - (1 - g) * (1 - coverage * darkness * taper));
    }
}

}  // namespace

GreyTexture makePaper(std::uint64_t seed, int size) {
  Random rng(seed ^ 0x7061706572ull);
  ValueNoise coarse(rng, 8), medium(rng, 32), fine(rng, 128), grain(rng, 256);
  GreyTexture t{size, std::vector<std::uint8_t>(static_cast<size_t>(size) * size)};
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const double u = static_cast<double>(x) / size, v = static_cast<double>(y) / size;
      // Mostly fine tooth (what graphite and pigment catch on), some cloudy unevenness.
      const double h = 0.15 * coarse.at(u * 8, v * 8) + 0.25 * medium.at(u * 32, v * 32) +
                       0.35 * fine.at(u * 128, v * 128) + 0.25 * grain.at(u * 256, v * 256);
      t.texels[static_cast<size_t>(y) * size + x] = toByte(h);
    }
  return t;
}

GreyTexture makeNoise(std::uint64_t seed, int size, int cells, int octaves) {
  Random rng(seed ^ (0x6e6f697365ull + static_cast<std::uint64_t>(cells)));
  std::vector<ValueNoise> layers;
  layers.reserve(static_cast<std::size_t>(std::max(0, octaves)));
  for (int o = 0; o < octaves; ++o) layers.emplace_back(rng, cells << o);
  GreyTexture t{size, std::vector<std::uint8_t>(static_cast<size_t>(size) * size)};
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      double sum = 0, weight = 0, amp = 1;
      for (int o = 0; o < octaves; ++o) {
        const double c = static_cast<double>(cells << o);
        sum += amp * layers[o].at(x * c / size, y * c / size);
        weight += amp;
        amp *= 0.5;
      }
      t.texels[static_cast<size_t>(y) * size + x] = toByte(sum / weight);
    }
  return t;
}

std::vector<GreyTexture> makeTonalArtMap(std::uint64_t seed, int size, int levels) {
  Random rng(seed ^ 0x68617463680ull);
  std::vector<float> graphite(static_cast<size_t>(size) * size, 0.0f);
  std::vector<GreyTexture> out;
  const double baseAngle = 0.0;  // along the texture rows; stroke_angle turns them on screen
  for (int level = 0; level < levels; ++level) {
    // Target mean darkness grows with the level; crosses start in the darker half.
    const double target = 0.08 + 0.62 * (level + 1) / levels;
    const bool cross = level >= levels / 2;
    double mean = 0;
    for (int guard = 0; guard < 20000; ++guard) {
      if ((guard & 15) == 0) {
        double sum = 0;
        for (float g : graphite) sum += g;
        mean = sum / graphite.size();
        if (mean >= target) break;
      }
      const bool crossStroke = cross && rng.uniform() < 0.5;
      const double angle = (crossStroke ? baseAngle - 1.45 : baseAngle) + rng.uniform(-0.12, 0.12);
      drawStroke(graphite, size, rng.uniform(0, size), rng.uniform(0, size), angle,
                 rng.uniform(0.25, 0.6) * size, rng.uniform(0.9, 1.6), rng.uniform(0.45, 0.85),
                 rng.uniform(-2.0, 2.0));
    }
    GreyTexture t{size, std::vector<std::uint8_t>(graphite.size())};
    for (size_t i = 0; i < graphite.size(); ++i) t.texels[i] = toByte(graphite[i]);
    out.push_back(std::move(t));
  }
  return out;
}

}  // namespace atelier
