#include "atelier/service/render_costs.hpp"

#include <bit>

namespace atelier::engine {

std::string RenderCosts::keyOf(const std::string& style, std::size_t triangles) {
  // Models within a factor of two of triangles cost alike.
  return style + "|" + std::to_string(std::bit_width(triangles));
}

void RenderCosts::record(const std::string& style, std::size_t triangles, double pixels,
                         double ms) {
  if (pixels < kMinPixels || ms <= 0) return;
  const double perMegapixel = ms / (pixels / 1e6);
  std::lock_guard lock(mutex_);
  auto [it, fresh] = msPerMegapixel_.emplace(keyOf(style, triangles), perMegapixel);
  if (!fresh) it->second = 0.7 * it->second + 0.3 * perMegapixel;  // follows load changes
}

std::optional<double> RenderCosts::expectMs(const std::string& style, std::size_t triangles,
                                            double pixels) const {
  if (pixels < kMinPixels) return std::nullopt;
  std::lock_guard lock(mutex_);
  const auto it = msPerMegapixel_.find(keyOf(style, triangles));
  if (it == msPerMegapixel_.end()) return std::nullopt;
  return it->second * pixels / 1e6;
}

}  // namespace atelier::engine
