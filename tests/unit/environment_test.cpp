// Image-based lighting on the CPU: the equirectangular mapping, the white furnace (a uniform
// environment stays uniform through every prefilter), a bright spot widening with roughness,
// the studio's shape, the BRDF table's known properties and decoding of environment files.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "atelier/core/environment.hpp"
#include "atelier/core/error.hpp"
#include "atelier/core/hdr_scan.hpp"
#include "atelier/media/environment_decode.hpp"
#include "atelier/media/png.hpp"
#include "hdr_writer.hpp"

namespace atelier {
namespace {

using test::hdrFile;

constexpr float kPi = 3.14159265358979f;

// A texel's solid angle (rows are bands of equal polar angle).
float texelSolidAngle(const EnvironmentImage& image, int y) {
  const float band = std::cos(y * kPi / image.height) - std::cos((y + 1) * kPi / image.height);
  return band * 2.0f * kPi / image.width;
}

glm::vec3 texelDirection(const EnvironmentImage& image, int x, int y) {
  return equirectDirection((x + 0.5f) / image.width, (y + 0.5f) / image.height);
}

float luminance(const EnvironmentImage& image, int x, int y) {
  const float* p = &image.rgb[(static_cast<std::size_t>(y) * image.width + x) * 3];
  return 0.2126f * p[0] + 0.7152f * p[1] + 0.0722f * p[2];
}

TEST(EnvironmentMapping, UvAndDirectionAreInverse) {
  for (float u = 0.01f; u < 1.0f; u += 0.049f)
    for (float v = 0.01f; v < 1.0f; v += 0.049f) {
      const glm::vec3 dir = equirectDirection(u, v);
      EXPECT_NEAR(glm::length(dir), 1.0f, 1e-5f);
      const glm::vec2 uv = equirectUv(dir);
      EXPECT_NEAR(uv.x, u, 1e-4f) << u << " " << v;
      EXPECT_NEAR(uv.y, v, 1e-4f) << u << " " << v;
    }
  // The documented landmarks.
  const auto near = [](glm::vec3 a, glm::vec3 b) { return glm::length(a - b) < 1e-5f; };
  EXPECT_TRUE(near(equirectDirection(0.5f, 0.5f), {0, 0, -1}));
  EXPECT_TRUE(near(equirectDirection(0.25f, 0.5f), {-1, 0, 0}));
  EXPECT_TRUE(near(equirectDirection(0.75f, 0.5f), {1, 0, 0}));
  EXPECT_TRUE(near(equirectDirection(0.0f, 0.5f), {0, 0, 1}));
  EXPECT_TRUE(near(equirectDirection(0.3f, 0.0f), {0, 1, 0}));
  EXPECT_TRUE(near(equirectDirection(0.3f, 1.0f), {0, -1, 0}));
  EXPECT_NEAR(equirectUv({0, 0, -3}).x, 0.5f, 1e-6f);  // not unit length
  EXPECT_NEAR(equirectUv({0, 2, 0}).y, 0.0f, 1e-6f);
}

TEST(EnvironmentPrefilter, WhiteFurnaceStaysUniform) {
  const glm::vec3 radiance(0.8f, 0.5f, 0.25f);
  const PrefilteredEnvironment env = prefilterEnvironment(makeUniformEnvironment(radiance));
  ASSERT_EQ(env.specular.size(), 6u);
  EXPECT_EQ(env.irradiance.width, 32);
  EXPECT_EQ(env.irradiance.height, 16);
  const int widths[] = {128, 64, 32, 16, 8, 8};
  for (int level = 0; level < 6; ++level) {
    EXPECT_EQ(env.specular[level].width, widths[level]);
    EXPECT_EQ(env.specular[level].height, widths[level] / 2);
  }
  const auto expectUniform = [&radiance](const EnvironmentImage& image, const std::string& what) {
    ASSERT_EQ(image.rgb.size(), static_cast<std::size_t>(image.width) * image.height * 3);
    for (std::size_t i = 0; i < image.rgb.size(); ++i)
      ASSERT_NEAR(image.rgb[i], radiance[i % 3], 0.01f * radiance[i % 3]) << what << " " << i;
  };
  expectUniform(env.irradiance, "irradiance");
  for (int level = 0; level < 6; ++level)
    expectUniform(env.specular[level], "level " + std::to_string(level));
}

// The radiance-weighted mean of (1 - cos) from `centre`: how far a level spreads a light.
float spread(const EnvironmentImage& image, glm::vec3 centre) {
  double moment = 0.0, energy = 0.0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const double e = luminance(image, x, y) * texelSolidAngle(image, y);
      moment += e * (1.0 - glm::dot(texelDirection(image, x, y), centre));
      energy += e;
    }
  return static_cast<float>(moment / energy);
}

TEST(EnvironmentPrefilter, BrightSpotWidensWithRoughness) {
  // A 3x3 light on the horizon at -Z (u = v = 0.5) in a black 256 x 128 world.
  EnvironmentImage source = makeUniformEnvironment(glm::vec3(0.0f), 256, 128);
  for (int y = 63; y <= 65; ++y)
    for (int x = 127; x <= 129; ++x)
      for (int c = 0; c < 3; ++c) source.rgb[(static_cast<std::size_t>(y) * 256 + x) * 3 + c] = 500;
  const PrefilteredEnvironment env = prefilterEnvironment(source);
  const glm::vec3 centre(0.0f, 0.0f, -1.0f);
  float lastSpread = 0.0f, lastPeak = std::numeric_limits<float>::max();
  for (std::size_t level = 0; level < env.specular.size(); ++level) {
    const EnvironmentImage& image = env.specular[level];
    float peak = 0.0f;
    for (int y = 0; y < image.height; ++y)
      for (int x = 0; x < image.width; ++x) {
        ASSERT_TRUE(std::isfinite(luminance(image, x, y)));
        peak = std::max(peak, luminance(image, x, y));
      }
    const float s = spread(image, centre);
    EXPECT_GT(s, lastSpread) << "level " << level;
    EXPECT_LT(peak, lastPeak) << "level " << level;
    lastSpread = s;
    lastPeak = peak;
  }
  // The light's irradiance is strongest facing it and nothing faces away from it.
  const EnvironmentImage& irradiance = env.irradiance;
  EXPECT_GT(luminance(irradiance, 16, 8), 10.0f * luminance(irradiance, 0, 8));
}

TEST(EnvironmentPrefilter, RefusesBadInputsAndCleansBadValues) {
  const auto expectInvalid = [](auto call) {
    try {
      call();
      ADD_FAILURE() << "no exception";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::kInvalidArgument) << e.what();
    }
  };
  expectInvalid([] { prefilterEnvironment(EnvironmentImage{}); });
  expectInvalid([] { prefilterEnvironment(EnvironmentImage{4, 2, std::vector<float>(23)}); });
  expectInvalid([] { prefilterEnvironment(makeUniformEnvironment({1, 1, 1}), 0); });
  expectInvalid([] { prefilterEnvironment(makeUniformEnvironment({1, 1, 1}), 64, 0); });
  expectInvalid([] { prefilterEnvironment(makeUniformEnvironment({1, 1, 1}), 64, 4, 1); });
  expectInvalid([] { makeUniformEnvironment({1, 1, 1}, 0, 4); });
  expectInvalid([] { makeStudioEnvironment(8, -1); });
  expectInvalid([] { makeBrdfLut(0); });

  EnvironmentImage source = makeUniformEnvironment(glm::vec3(1.0f), 16, 8);
  source.rgb[0] = std::numeric_limits<float>::quiet_NaN();
  source.rgb[4] = std::numeric_limits<float>::infinity();
  source.rgb[8] = -5.0f;
  source.rgb[12] = 1e30f;
  const PrefilteredEnvironment env = prefilterEnvironment(source, 16, 3, 8);
  for (const EnvironmentImage* image : {&env.irradiance, &env.specular[0], &env.specular[2]})
    for (float value : image->rgb) {
      ASSERT_TRUE(std::isfinite(value));
      ASSERT_GE(value, 0.0f);
      ASSERT_LE(value, kMaxRadiance);
    }
  // The brightest half float everywhere: rounding in the filters must not step past it.
  const PrefilteredEnvironment brightest =
      prefilterEnvironment(makeUniformEnvironment(glm::vec3(kMaxRadiance), 16, 8), 16, 3, 8);
  for (const EnvironmentImage& level : brightest.specular)
    for (float value : level.rgb) ASSERT_LE(value, kMaxRadiance);
  for (float value : brightest.irradiance.rgb) ASSERT_LE(value, kMaxRadiance);
  EXPECT_EQ(sanitizeRadiance(-0.0f), 0.0f);
  EXPECT_EQ(sanitizeRadiance(2.5f), 2.5f);
}

TEST(StudioEnvironment, IsBrighterAboveLitBySoftboxesAndDeterministic) {
  const EnvironmentImage studio = makeStudioEnvironment();
  ASSERT_EQ(studio.width, 256);
  ASSERT_EQ(studio.height, 128);
  double above = 0.0, below = 0.0;
  float brightest = 0.0f, darkest = 1e9f;
  for (int y = 0; y < studio.height; ++y)
    for (int x = 0; x < studio.width; ++x) {
      const float l = luminance(studio, x, y);
      ASSERT_TRUE(std::isfinite(l));
      brightest = std::max(brightest, l);
      darkest = std::min(darkest, l);
      (y < studio.height / 2 ? above : below) += l * texelSolidAngle(studio, y);
    }
  EXPECT_GT(above, 1.5 * below);
  EXPECT_GE(brightest, 4.0f);
  EXPECT_LE(brightest, 10.0f);
  EXPECT_GT(darkest, 0.2f);  // a grey room, no black
  // The key light is above, in front (+Z) and to the left (-X).
  const glm::vec2 key = equirectUv(glm::vec3(-0.6f, 0.65f, 0.75f));
  EXPECT_GT(luminance(studio, static_cast<int>(key.x * 256), static_cast<int>(key.y * 128)), 6.0f);
  EXPECT_EQ(environmentKey(studio), environmentKey(makeStudioEnvironment()));

  const PrefilteredEnvironment env = prefilterEnvironment(studio);
  const EnvironmentImage& irradiance = env.irradiance;
  EXPECT_GT(luminance(irradiance, 16, 0), luminance(irradiance, 16, irradiance.height - 1));
}

TEST(EnvironmentKey, FollowsContentAndShape) {
  const EnvironmentImage a = makeUniformEnvironment(glm::vec3(0.5f), 8, 4);
  EnvironmentImage b = a;
  EXPECT_EQ(environmentKey(a), environmentKey(b));
  b.rgb[7] = 0.5001f;
  EXPECT_NE(environmentKey(a), environmentKey(b));
  const EnvironmentImage c = makeUniformEnvironment(glm::vec3(0.5f), 4, 8);
  EXPECT_NE(environmentKey(a), environmentKey(c));
}

TEST(BrdfLut, KnownProperties) {
  const int size = 64;
  const std::vector<glm::vec2> lut = makeBrdfLut(size);
  ASSERT_EQ(lut.size(), static_cast<std::size_t>(size * size));
  const auto at = [&](int x, int y) { return lut[static_cast<std::size_t>(y) * size + x]; };
  for (const glm::vec2& ab : lut) {
    ASSERT_TRUE(std::isfinite(ab.x) && std::isfinite(ab.y));
    ASSERT_GE(ab.x, 0.0f);
    ASSERT_GE(ab.y, 0.0f);
    ASSERT_LE(ab.x + ab.y, 1.005f);
  }
  // A mirror (roughness ~0) reflects everything: A + B = 1 and B is Schlick's (1 - N.V)^5.
  for (int x = 0; x < size; ++x) {
    const glm::vec2 mirror = at(x, 0);
    EXPECT_NEAR(mirror.x + mirror.y, 1.0f, 0.01f) << "N.V column " << x;
    EXPECT_NEAR(mirror.y, std::pow(1.0f - (x + 0.5f) / size, 5.0f), 0.01f) << x;
  }
  EXPECT_LT(at(size / 2, 4).y, 0.05f);  // B small at low roughness
  // At N.V ~1 rough lobes lose energy (single scattering): A + B falls with roughness.
  for (int y = 1; y < size; ++y) {
    const glm::vec2 now = at(size - 1, y), before = at(size - 1, y - 1);
    EXPECT_LE(now.x + now.y, before.x + before.y + 1e-3f) << "roughness row " << y;
  }
  EXPECT_LT(at(size - 1, size - 1).x + at(size - 1, size - 1).y, 0.9f);
}

void expectRefused(const std::vector<std::uint8_t>& bytes, std::size_t maxPixels,
                   const std::string& why) {
  try {
    decodeEnvironment(bytes, "studio.hdr", maxPixels);
    ADD_FAILURE() << why << ": no exception";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kInvalidArgument) << why;
    EXPECT_EQ(std::string(e.what()).rfind("studio.hdr: ", 0), 0u) << e.what();
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
  }
}

TEST(EnvironmentDecode, ReadsRadianceHdr) {
  // Exponent byte e scales the mantissas by 2^(e - 136): 129 gives m / 128, 130 gives m / 64.
  std::vector<std::uint8_t> rgbe;
  for (int i = 0; i < 8; ++i) rgbe.insert(rgbe.end(), {128, 64, 32, std::uint8_t(129 + i % 2)});
  const EnvironmentImage image = decodeEnvironment(hdrFile(4, 2, rgbe), "studio.hdr");
  ASSERT_EQ(image.width, 4);
  ASSERT_EQ(image.height, 2);
  ASSERT_EQ(image.rgb.size(), 24u);
  for (std::size_t i = 0; i < 8; ++i) {
    const float scale = i % 2 ? 2.0f : 1.0f;
    EXPECT_NEAR(image.rgb[i * 3], 1.0f * scale, 1e-6f) << i;
    EXPECT_NEAR(image.rgb[i * 3 + 1], 0.5f * scale, 1e-6f) << i;
    EXPECT_NEAR(image.rgb[i * 3 + 2], 0.25f * scale, 1e-6f) << i;
  }
}

TEST(EnvironmentDecode, RefusesLargeWrongAspectAndGarbage) {
  const std::vector<std::uint8_t> pixels(32, 128);  // 8 RGBE pixels
  expectRefused(hdrFile(4, 2, pixels), 7, "more pixels than allowed");
  expectRefused(hdrFile(200000, 100000, {}), std::size_t{4096} * 2048, "huge header, no data");
  expectRefused(hdrFile(3, 2, std::vector<std::uint8_t>(24, 128)), 4096, "3:2");
  expectRefused(hdrFile(2, 2, std::vector<std::uint8_t>(16, 128)), 4096, "square");
  const std::string garbage = "this is not an image at all";
  expectRefused(std::vector<std::uint8_t>(garbage.begin(), garbage.end()), 4096, "garbage");
  expectRefused({}, 4096, "empty");
  // 2:1 within 1%: 202 x 100 passes, 203 x 100 does not.
  EXPECT_NO_THROW(decodeEnvironment(
      hdrFile(202, 100, std::vector<std::uint8_t>(std::size_t{202} * 400, 128)), "near.hdr"));
  expectRefused(hdrFile(203, 100, std::vector<std::uint8_t>(std::size_t{203} * 400, 128)), 1 << 20,
                "203x100");
}

// One new-style RLE scanline of `width` pixels: each channel a single run.
std::vector<std::uint8_t> rleScanline(int width) {
  std::vector<std::uint8_t> line = {2, 2, std::uint8_t(width >> 8), std::uint8_t(width & 0xff)};
  for (std::uint8_t value : {200, 100, 50, 130})
    line.insert(line.end(), {std::uint8_t(0x80 | width), value});
  return line;
}

TEST(EnvironmentDecode, RefusesTruncatedRunLengthData) {
  // stb_image would loop for ever on these: its reader yields zero-length runs past the end.
  std::vector<std::uint8_t> rle;
  for (int y = 0; y < 4; ++y) {
    const auto line = rleScanline(8);
    rle.insert(rle.end(), line.begin(), line.end());
  }
  const std::vector<std::uint8_t> whole = hdrFile(8, 4, rle);
  EXPECT_FALSE(hdrRunsTruncated(whole));
  const EnvironmentImage image = decodeEnvironment(whole, "rle.hdr");
  ASSERT_EQ(image.rgb.size(), 8u * 4 * 3);
  EXPECT_NEAR(image.rgb[0], 200.0f / 64.0f, 1e-5f);  // exponent 130: m / 64
  // Scanlines are 12 bytes: 2 2 0 8, then a count and a value per channel. Cut inside the
  // last one's runs, stb reads a count past the end (a hang); cut elsewhere it reads a zero
  // value, refuses the scanline or falls back to flat pixels, all of which end.
  for (std::size_t cut : {2u, 3u, 5u, 8u}) {
    const std::vector<std::uint8_t> truncated(whole.begin(), whole.end() - cut);
    EXPECT_TRUE(hdrRunsTruncated(truncated)) << cut;
    expectRefused(truncated, 4096, "truncated by " + std::to_string(cut));
  }
  for (std::size_t cut : {1u, 9u, 12u, 13u}) {
    const std::vector<std::uint8_t> truncated(whole.begin(), whole.end() - cut);
    EXPECT_FALSE(hdrRunsTruncated(truncated)) << cut;
    try {
      decodeEnvironment(truncated, "rle.hdr");
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::kInvalidArgument) << e.what();
    }
  }
  // A literal (dump) run of 8 with no bytes after its count.
  std::vector<std::uint8_t> dump = {2, 2, 0, 8, 8};
  EXPECT_TRUE(hdrRunsTruncated(hdrFile(8, 4, dump)));
  // Not run-length data: nothing for the guard to see.
  EXPECT_FALSE(hdrRunsTruncated(hdrFile(4, 2, {128, 64})));
  EXPECT_FALSE(hdrRunsTruncated(encodePng(Image(8, 4))));
  EXPECT_FALSE(hdrRunsTruncated({}));
}

TEST(EnvironmentDecode, ReadsSrgbPngAsLinearAndShrinksLargeOnes) {
  Image grey(8, 4);
  for (std::size_t i = 0; i < grey.rgba.size(); ++i) grey.rgba[i] = i % 4 == 3 ? 255 : 128;
  const EnvironmentImage small = decodeEnvironment(encodePng(grey), "grey.png");
  ASSERT_EQ(small.width, 8);
  ASSERT_EQ(small.height, 4);
  for (float value : small.rgb) EXPECT_NEAR(value, 0.21586f, 1e-4f);  // sRGB 128 in linear

  // 2100 x 1050: shrunk by 3 (the smallest integer factor within 1024 x 512) to 700 x 350.
  Image large(2100, 1050);
  std::fill(large.rgba.begin(), large.rgba.end(), 255);
  const EnvironmentImage shrunk = decodeEnvironment(encodePng(large), "large.png");
  EXPECT_EQ(shrunk.width, 700);
  EXPECT_EQ(shrunk.height, 350);
  for (float value : shrunk.rgb) ASSERT_NEAR(value, 1.0f, 1e-6f);
}

}  // namespace
}  // namespace atelier
