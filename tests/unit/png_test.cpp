#include <gtest/gtest.h>

#include <random>

#include "atelier/core/error.hpp"
#include "atelier/media/png.hpp"
#include "test_paths.hpp"

namespace atelier {
namespace {

Image noiseImage(int w, int h, unsigned seed) {
  Image img(w, h);
  std::mt19937 rng(seed);
  for (auto& b : img.rgba) b = static_cast<std::uint8_t>(rng());
  return img;
}

TEST(Png, RoundTripIsLosslessForEverySetting) {
  const Image img = noiseImage(37, 23, 7);  // odd sizes: no row padding assumptions
  for (int level : {0, 1, 6, 9})
    for (bool sub : {false, true}) {
      const std::vector<std::uint8_t> png = encodePng(img, {level, sub});
      ASSERT_GT(png.size(), 8u);
      EXPECT_EQ(png[1], 'P');
      const Image back = decodeImage(png);  // stb_image: an independent decoder
      EXPECT_EQ(back.width, img.width);
      EXPECT_EQ(back.height, img.height);
      EXPECT_EQ(back.rgba, img.rgba) << "level " << level << " sub " << sub;
    }
}

// The colour space is stated: an sRGB chunk, with gAMA (1/2.2: 45455) and cHRM for older
// readers, before the pixels.
TEST(Png, SaysItsPixelsAreSrgb) {
  Image img(4, 4);
  const std::vector<std::uint8_t> png = encodePng(img);
  const std::string bytes(png.begin(), png.end());
  const std::size_t srgb = bytes.find("sRGB"), gama = bytes.find("gAMA"), idat = bytes.find("IDAT");
  ASSERT_NE(srgb, std::string::npos);
  ASSERT_NE(gama, std::string::npos);
  EXPECT_NE(bytes.find("cHRM"), std::string::npos);
  EXPECT_LT(srgb, idat);
  const auto be32 = [&](std::size_t at) {
    return static_cast<std::uint32_t>(png[at]) << 24 |
           static_cast<std::uint32_t>(png[at + 1]) << 16 |
           static_cast<std::uint32_t>(png[at + 2]) << 8 | png[at + 3];
  };
  EXPECT_EQ(be32(gama + 4), 45455u);
}

TEST(Png, FlatImagesCompressWell) {
  Image img(256, 256);
  for (size_t i = 0; i < img.rgba.size(); i += 4) img.rgba[i + 3] = 255;
  EXPECT_LT(encodePng(img).size(), 4000u);
}

TEST(Png, RejectsEmptyImageAndGarbage) {
  EXPECT_THROW(encodePng(Image{}), Error);
  const std::vector<std::uint8_t> garbage = {1, 2, 3, 4, 5};
  try {
    decodeImage(garbage);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kInvalidArgument);
  }
}

TEST(WriteFileAtomic, WritesAndReplaces) {
  const auto dir = test::processOutputDir("atomic");
  const auto file = dir / "out.bin";
  const std::vector<std::uint8_t> a = {1, 2, 3}, b = {4, 5};
  writeFileAtomic(file, a);
  writeFileAtomic(file, b);
  EXPECT_EQ(std::filesystem::file_size(file), 2u);
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    EXPECT_EQ(entry.path().filename(), "out.bin") << "temporary file left behind";
}

TEST(WriteFileAtomic, FailureLeavesNothing) {
  const std::vector<std::uint8_t> a = {1};
  try {
    writeFileAtomic("/nonexistent-dir/x/out.png", a);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kIo);
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/x/out.png"), std::string::npos);
  }
}

}  // namespace
}  // namespace atelier
