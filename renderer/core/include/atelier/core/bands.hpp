#pragma once
// Band tables: the step functions cel shading maps light intensity through.
#include <string>
#include <vector>

#include "atelier/core/style_params.hpp"

namespace atelier {

enum class BandMode { kFloor, kThreshold, kNearest };

struct BandTable {
  BandMode mode = BandMode::kFloor;
  std::vector<double> values;  // ascending band values, at least one
  std::vector<double> edges;   // values.size() - 1 ascending edges (unused by kNearest)
  double feather = 0;          // width of the smooth transition at each edge, 0 = hard
};

// kFloor: the value of the last edge with i >= edge (the thesis's variant 1 rounds down);
// kThreshold: i > edge (variant 3); kNearest: the value nearest to i (variant 2).
// Matches shaders/bands.glsl exactly for hard edges.
double bandValue(const BandTable& table, double intensity);

BandMode bandModeFromName(const std::string& name);  // "floor", "threshold", "nearest"

// Reads bands, band_edges, band_mode (when the style has it; floor otherwise) and band_feather.
// Throws Error(kInvalidArgument) naming `style` when band_edges is not one shorter than bands.
BandTable bandTableFromParams(const std::string& style, const ParamSet& params);

}  // namespace atelier
