#include "atelier/core/sheet.hpp"

#include <stb/stb_easy_font.h>

#include <algorithm>
#include <cmath>

#include "atelier/core/error.hpp"

namespace atelier {

namespace {

constexpr int kLabelHeight = 22;
constexpr int kGap = 4;
constexpr int kTextScale = 2;  // stb_easy_font glyphs are ~7 px high; doubled for legibility

// `label`, shortened from the left with ".." until it fits `width` pixels (a contact sheet's
// "models/vehicles/truck cel iso" keeps its end, which tells cells apart).
std::string fitLabel(const std::string& label, int width) {
  const auto widthOf = [](const std::string& t) {
    return stb_easy_font_width(const_cast<char*>(t.c_str())) * kTextScale;
  };
  if (widthOf(label) <= width) return label;
  for (std::size_t cut = 1; cut < label.size(); ++cut) {
    std::string shorter = ".." + label.substr(cut);
    if (widthOf(shorter) <= width) return shorter;
  }
  return "";
}

// Fills stb_easy_font's quads (scaled) into the image in `ink`.
void drawText(Image& img, int x0, int y0, const std::string& text, const std::uint8_t ink[4]) {
  std::vector<char> buffer(text.size() * 270 + 64);
  const int quads = stb_easy_font_print(0, 0, const_cast<char*>(text.c_str()), nullptr,
                                        buffer.data(), static_cast<int>(buffer.size()));
  struct V {
    float x, y, z;
    unsigned char c[4];
  };
  const V* v = reinterpret_cast<const V*>(buffer.data());
  for (int q = 0; q < quads; ++q) {
    const V* quad = v + static_cast<std::ptrdiff_t>(q) * 4;
    const int qx0 = x0 + static_cast<int>(quad[0].x) * kTextScale,
              qy0 = y0 + static_cast<int>(quad[0].y) * kTextScale;
    const int qx1 = x0 + static_cast<int>(quad[2].x) * kTextScale,
              qy1 = y0 + static_cast<int>(quad[2].y) * kTextScale;
    for (int y = std::max(qy0, 0); y < std::min(qy1, img.height); ++y)
      for (int x = std::max(qx0, 0); x < std::min(qx1, img.width); ++x)
        std::copy(ink, ink + 4, img.pixel(x, y));
  }
}

}  // namespace

SheetSize sheetSize(int cellWidth, int cellHeight, int count, int columns) {
  const int w = cellWidth, h = cellHeight, n = count;
  if (n <= 0) throw Error(ErrorCode::kInvalidArgument, "a sheet needs at least one image");
  const int cols = columns > 0 ? std::min(columns, n) : static_cast<int>(std::ceil(std::sqrt(n)));
  const int rows = (n + cols - 1) / cols;
  const long long cellH = static_cast<long long>(h) + kLabelHeight;
  const long long width = static_cast<long long>(cols) * w + (cols + 1LL) * kGap;
  const long long height = rows * cellH + (rows + 1LL) * kGap;
  if (width > kMaxImageSide * 2LL || height > kMaxImageSide * 2LL)
    throw Error(ErrorCode::kLimitExceeded,
                "the sheet would be " + std::to_string(width) + "x" + std::to_string(height) +
                    " pixels, larger than " + std::to_string(kMaxImageSide * 2) +
                    " a side (fewer cells, more columns or a smaller size)",
                "styles");
  return {static_cast<int>(width), static_cast<int>(height)};
}

Image composeSheet(const std::vector<SheetCell>& cells, int columns, const Background& background) {
  if (cells.empty()) throw Error(ErrorCode::kInvalidArgument, "a sheet needs at least one image");
  const int w = cells[0].image.width, h = cells[0].image.height;
  for (const SheetCell& c : cells)
    if (c.image.width != w || c.image.height != h)
      throw Error(ErrorCode::kInvalidArgument, "sheet cells must all have the same size");
  const int n = static_cast<int>(cells.size());
  const int cols = columns > 0 ? std::min(columns, n) : static_cast<int>(std::ceil(std::sqrt(n)));
  const int cellH = h + kLabelHeight;
  const SheetSize size = sheetSize(w, h, n, columns);
  Image sheet(size.width, size.height);
  const std::uint8_t paper[4] = {static_cast<std::uint8_t>(std::lround(background.color.r * 255)),
                                 static_cast<std::uint8_t>(std::lround(background.color.g * 255)),
                                 static_cast<std::uint8_t>(std::lround(background.color.b * 255)),
                                 static_cast<std::uint8_t>(background.transparent ? 0 : 255)};
  for (size_t i = 0; i < sheet.rgba.size(); i += 4) std::copy(paper, paper + 4, &sheet.rgba[i]);
  // Labels contrast with the background: dark on light, light on dark, dark on transparent.
  const double luma =
      0.2126 * background.color.r + 0.7152 * background.color.g + 0.0722 * background.color.b;
  const std::uint8_t ink[4] = {
      static_cast<std::uint8_t>(luma > 0.5 || background.transparent ? 30 : 235),
      static_cast<std::uint8_t>(luma > 0.5 || background.transparent ? 30 : 235),
      static_cast<std::uint8_t>(luma > 0.5 || background.transparent ? 30 : 235), 255};
  for (int i = 0; i < n; ++i) {
    const int cx = kGap + (i % cols) * (w + kGap), cy = kGap + (i / cols) * (cellH + kGap);
    const Image& img = cells[i].image;
    for (int y = 0; y < h; ++y)
      std::copy(img.pixel(0, y), img.pixel(0, y) + static_cast<std::ptrdiff_t>(w) * 4,
                sheet.pixel(cx, cy + y));
    const std::string label = fitLabel(cells[i].label, w);
    const int textWidth = stb_easy_font_width(const_cast<char*>(label.c_str())) * kTextScale;
    drawText(sheet, cx + std::max(0, (w - textWidth) / 2), cy + h + 4, label, ink);
  }
  return sheet;
}

}  // namespace atelier
