#include "atelier/core/bands.hpp"

#include "atelier/core/error.hpp"

#include <algorithm>

namespace atelier {

namespace {

double smoothstep(double a, double b, double x) {
  const double t = std::clamp((x - a) / (b - a), 0.0, 1.0);
  return t * t * (3 - 2 * t);
}

}  // namespace

double bandValue(const BandTable& t, double i) {
  double value = t.values.at(0);
  for (size_t k = 1; k < t.values.size(); ++k) {
    const double e =
        t.mode == BandMode::kNearest ? 0.5 * (t.values[k - 1] + t.values[k]) : t.edges.at(k - 1);
    double s;
    if (t.feather > 0)
      s = smoothstep(e - 0.5 * t.feather, e + 0.5 * t.feather, i);
    else
      s = t.mode == BandMode::kThreshold ? (i > e) : (i >= e);
    value += (t.values[k] - t.values[k - 1]) * s;
  }
  return value;
}

BandMode bandModeFromName(const std::string& name) {
  if (name == "threshold") return BandMode::kThreshold;
  if (name == "nearest") return BandMode::kNearest;
  return BandMode::kFloor;
}

BandTable bandTableFromParams(const std::string& style, const ParamSet& p) {
  BandTable t;
  t.mode = p.values.count("band_mode") ? bandModeFromName(p.choice("band_mode")) : BandMode::kFloor;
  t.values = p.list("bands");
  t.edges = p.list("band_edges");
  t.feather = p.number("band_feather");
  if (t.mode != BandMode::kNearest && t.edges.size() + 1 != t.values.size())
    throw Error(ErrorCode::kInvalidArgument,
                "style '" + style + "' parameter 'band_edges' must have " +
                    std::to_string(t.values.size() - 1) + " numbers (one fewer than bands)",
                "params.band_edges");
  return t;
}

}  // namespace atelier
