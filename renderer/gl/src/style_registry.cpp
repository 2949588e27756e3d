// The registered styles, one line each in display order: a schema and a render function.
#include "atelier/core/style_schema.hpp"
#include "style.hpp"

namespace atelier {

const std::vector<Style>& registeredStyles() {
  static const std::vector<Style> styles = {
      {phongStyleInfo(), renderPhong},   {celStyleInfo(), renderCel},
      {pencilStyleInfo(), renderPencil}, {watercolorStyleInfo(), renderWatercolor},
      {goochStyleInfo(), renderGooch},   {pbrStyleInfo(), renderPbr},
  };
  return styles;
}

const Style* findStyle(const std::string& name) {
  for (const Style& s : registeredStyles())
    if (s.info().name == name) return &s;
  return nullptr;
}

}  // namespace atelier
