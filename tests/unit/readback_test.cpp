#include <gtest/gtest.h>

#include "atelier/core/premultiplied.hpp"

namespace atelier {
namespace {

TEST(Readback, TransparentBackgroundGivesStraightAlpha) {
  // Two rows, bottom-up as GL returns them: bottom = half-covered red edge, top = empty.
  const std::uint8_t premultiplied[] = {100, 0, 0, 128, 0, 0, 0, 0};
  Background bg;
  bg.transparent = true;
  const Image img = convertPremultiplied(premultiplied, 1, 2, bg);
  // Row 0 of the image is the top: nothing drawn.
  EXPECT_EQ(img.pixel(0, 0)[3], 0);
  EXPECT_EQ(img.pixel(0, 0)[0], 0);
  // The edge keeps its full colour; coverage goes to alpha.
  EXPECT_EQ(img.pixel(0, 1)[0], 199);  // 100 * 255 / 128, rounded
  EXPECT_EQ(img.pixel(0, 1)[3], 128);
}

TEST(Readback, OpaqueBackgroundIsCompositedUnder) {
  const std::uint8_t premultiplied[] = {100, 0, 0, 128};
  Background bg;
  bg.color = {1.0f, 1.0f, 1.0f};
  const Image img = convertPremultiplied(premultiplied, 1, 1, bg);
  EXPECT_EQ(img.pixel(0, 0)[0], 100 + 127);
  EXPECT_EQ(img.pixel(0, 0)[1], 127);
  EXPECT_EQ(img.pixel(0, 0)[3], 255);
}

}  // namespace
}  // namespace atelier
