// The registered styles: one line each, in display order.
#include "style.hpp"

namespace atelier {

std::unique_ptr<Style> makePhongStyle();
std::unique_ptr<Style> makeCelStyle();

const std::vector<std::unique_ptr<Style>>& registeredStyles() {
  static const std::vector<std::unique_ptr<Style>> styles = [] {
    std::vector<std::unique_ptr<Style>> s;
    s.push_back(makePhongStyle());
    s.push_back(makeCelStyle());
    return s;
  }();
  return styles;
}

}  // namespace atelier
