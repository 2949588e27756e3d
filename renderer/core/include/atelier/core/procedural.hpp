#pragma once
// Procedural textures generated on the CPU from a seed: the same seed gives the same bytes on
// every machine (own PRNG and integer-exact drawing order; no std:: distributions).
#include <cstdint>
#include <vector>

namespace atelier {

// splitmix64: small, fast, well distributed, and fully specified.
class Random {
 public:
  explicit Random(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next();
  double uniform();  // [0, 1)
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

 private:
  std::uint64_t state_;
};

struct GreyTexture {
  int size = 0;  // square, tileable
  std::vector<std::uint8_t> texels;
  double mean() const;
};

// Paper height: fibrous fBm grain, tileable, mean ~0.5.
GreyTexture makePaper(std::uint64_t seed, int size = 512);

// Smooth tileable noise with `cells` lattice cells per side (low values: turbulence; high
// values: pigment dispersion).
GreyTexture makeNoise(std::uint64_t seed, int size, int cells, int octaves);

// A tonal art map: `levels` hatching textures of increasing darkness (texel = graphite amount,
// 0 = paper, 255 = full), each containing every stroke of the lighter ones (nested, so blending
// neighbours never makes strokes pop). Levels past half the sequence add cross-hatching.
std::vector<GreyTexture> makeTonalArtMap(std::uint64_t seed, int size = 256, int levels = 6);

}  // namespace atelier
