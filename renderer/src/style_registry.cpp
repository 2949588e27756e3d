// The registered styles: one line each, in display order.
#include "style.hpp"

namespace atelier {

std::unique_ptr<Style> makePhongStyle();
std::unique_ptr<Style> makeCelStyle();
std::unique_ptr<Style> makePencilStyle();
std::unique_ptr<Style> makeWatercolorStyle();
std::unique_ptr<Style> makeGoochStyle();

const std::vector<std::unique_ptr<Style>>& registeredStyles() {
  static const std::vector<std::unique_ptr<Style>> styles = [] {
    std::vector<std::unique_ptr<Style>> s;
    s.push_back(makePhongStyle());
    s.push_back(makeCelStyle());
    s.push_back(makePencilStyle());
    s.push_back(makeWatercolorStyle());
    s.push_back(makeGoochStyle());
    return s;
  }();
  return styles;
}

const Style* findStyle(const std::string& name) {
  for (const auto& s : registeredStyles())
    if (s->info().name == name) return s.get();
  return nullptr;
}

}  // namespace atelier
