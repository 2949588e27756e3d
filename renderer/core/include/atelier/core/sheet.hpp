#pragma once
// Contact sheets: several images of one view side by side, each labelled (the thesis's
// fig. 27, "the same scene in every technique").
#include <string>
#include <vector>

#include "atelier/core/image.hpp"
#include "atelier/core/render_job.hpp"

namespace atelier {

struct SheetCell {
  std::string label;
  Image image;  // straight alpha; all cells the same size
};

struct SheetSize {
  int width = 0, height = 0;
};

// The size of a sheet of `count` cells of `cellWidth` x `cellHeight` in `columns` (0 = as square
// as possible), labels and gaps included: known before anything is drawn. Throws
// Error(kLimitExceeded) when a side would pass twice kMaxImageSide, Error(kInvalidArgument)
// for no cells.
SheetSize sheetSize(int cellWidth, int cellHeight, int count, int columns);

// Lays the cells out in a grid of `columns` (0 = as square as possible) with a label strip
// under each (a label wider than its cell is shortened from the left with ".."), over `background`
// (transparent: alpha 0 between cells). Throws Error(kInvalidArgument) for no cells or cells of
// different sizes.
Image composeSheet(const std::vector<SheetCell>& cells, int columns, const Background& background);

}  // namespace atelier
