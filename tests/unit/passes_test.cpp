// Pass names, the id palette and pass PNGs: 16-bit grey depth and 8-bit RGB ids decode back to
// the same samples, with their text chunks.
#include <gtest/gtest.h>
#include <stb/stb_image.h>

#include <set>

#include "atelier/core/error.hpp"
#include "atelier/core/pass_images.hpp"
#include "atelier/core/render_passes.hpp"
#include "atelier/media/png.hpp"

namespace atelier {
namespace {

TEST(PassNames, ListsParseAndUnknownNamesAreRefused) {
  EXPECT_EQ(passesNamed(""), 0u);
  EXPECT_EQ(passesNamed("beauty"), 0u);
  EXPECT_EQ(passesNamed("depth,id"), unsigned{kPassDepth | kPassId});
  EXPECT_EQ(passesNamed("beauty,depth,normal,mask,id,material"), kAllPasses);
  try {
    passesNamed("depth,zdepth", "passes");
    ADD_FAILURE() << "accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.field(), "passes");
    EXPECT_NE(std::string(e.what()).find("unknown pass 'zdepth'"), std::string::npos);
  }
}

TEST(PassNames, IdColoursAreDistinct) {
  std::set<std::array<std::uint8_t, 3>> seen;
  for (int v = 1; v <= 255; ++v) seen.insert(idColour(v));
  EXPECT_EQ(seen.size(), 255u);
  EXPECT_EQ(idColour(0), (std::array<std::uint8_t, 3>{0, 0, 0}));
  // Neighbouring values (adjacent objects, often) differ clearly.
  for (int v = 1; v < 255; ++v) {
    const auto a = idColour(v), b = idColour(v + 1);
    EXPECT_GT(std::abs(a[0] - b[0]) + std::abs(a[1] - b[1]) + std::abs(a[2] - b[2]), 60) << v;
  }
}

TEST(PassPng, SixteenBitGreyAndRgbRoundTripWithTheirText) {
  PassImage depth;
  depth.width = 3;
  depth.height = 2;
  depth.channels = 1;
  depth.bitDepth = 16;
  const std::uint16_t values[6] = {0, 1, 256, 4095, 65534, 65535};
  for (const std::uint16_t v : values)
    depth.data.insert(depth.data.end(), {std::uint8_t(v >> 8), std::uint8_t(v)});
  depth.text = {{"atelier:near", "1.5"}};
  const std::vector<std::uint8_t> png = encodePassPng(depth);
  int w = 0, h = 0, n = 0;
  stbi_us* back = stbi_load_16_from_memory(png.data(), static_cast<int>(png.size()), &w, &h, &n, 1);
  ASSERT_NE(back, nullptr);
  EXPECT_EQ(w, 3);
  EXPECT_EQ(h, 2);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(back[i], values[i]) << i;
  stbi_image_free(back);
  const std::string bytes(png.begin(), png.end());
  EXPECT_NE(bytes.find("tEXtatelier:near"), std::string::npos);
  EXPECT_EQ(bytes.find("sRGB"), std::string::npos) << "data, not colour";

  PassImage bad = depth;
  bad.data.pop_back();
  EXPECT_THROW(encodePassPng(bad), Error);
}

// The id maps are palette PNGs: a reader gets the value as the index (PNG colour type 3) and
// the legend's colour when it expands the palette.
TEST(PassPng, IdMapsArePaletteImagesWhoseIndexIsTheValue) {
  const int w = 4, h = 2;
  std::vector<std::uint8_t> depthIds(static_cast<std::size_t>(w) * h * 4, 0);
  for (int i = 0; i < w * h; ++i) {
    depthIds[static_cast<std::size_t>(i) * 4 + 2] = static_cast<std::uint8_t>(i % 3);  // object
    depthIds[static_cast<std::size_t>(i) * 4 + 3] = static_cast<std::uint8_t>(200 + i);
  }
  PassBuffers b;
  b.width = w;
  b.height = h;
  b.depthIds = depthIds.data();
  Scene scene;
  const std::vector<PassImage> passes = assemblePasses(kPassId | kPassMaterial, b, scene);
  ASSERT_EQ(passes.size(), 2u);
  const PassImage& id = passes[0];
  ASSERT_EQ(id.channels, 1);
  ASSERT_EQ(id.palette.size(), 256u);
  // Row 0 of the image is GL's top row (y = h - 1): pixels 4..7.
  EXPECT_EQ(std::vector<std::uint8_t>(id.data.begin(), id.data.begin() + 4),
            (std::vector<std::uint8_t>{1, 2, 0, 1}));
  EXPECT_EQ(passes[1].data[0], 204);

  const std::vector<std::uint8_t> png = encodePassPng(id);
  ASSERT_GT(png.size(), 26u);
  EXPECT_EQ(png[25], 3) << "IHDR colour type: palette";
  EXPECT_NE(std::string(png.begin(), png.end()).find("PLTE"), std::string::npos);
  int rw = 0, rh = 0, n = 0;
  stbi_uc* rgb = stbi_load_from_memory(png.data(), static_cast<int>(png.size()), &rw, &rh, &n, 3);
  ASSERT_NE(rgb, nullptr);
  EXPECT_EQ((std::array<std::uint8_t, 3>{rgb[3], rgb[4], rgb[5]}), idColour(2));
  EXPECT_EQ((std::array<std::uint8_t, 3>{rgb[6], rgb[7], rgb[8]}), idColour(0));
  stbi_image_free(rgb);

  PassImage bad = id;
  bad.channels = 3;
  bad.data.resize(bad.data.size() * 3);
  EXPECT_THROW(encodePassPng(bad), Error) << "a palette is for one 8-bit channel";
}

}  // namespace
}  // namespace atelier
