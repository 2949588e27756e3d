// `atelier turntable`: the animated WebP has the asked frames, loops forever, and each frame
// is exactly the still of its azimuth (lossless); numbered stills; unsupported formats refused.
#include <gtest/gtest.h>
#include <webp/demux.h>

#include <fstream>

#include "atelier/png.hpp"
#include "run_process.hpp"
#include "test_paths.hpp"

namespace atelier::test {
namespace {

namespace fs = std::filesystem;

std::vector<std::uint8_t> readBytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::vector<std::uint8_t>(std::istreambuf_iterator<char>(in), {});
}

class Turntable : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = outputDir("turntable") / ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ProcessResult atelier(std::vector<std::string> args) {
    args.insert(args.begin(), atelierBinary().string());
    return runProcess(args, 300);
  }
  fs::path dir;
};

TEST_F(Turntable, FramesAreTheStillsOfTheirAzimuthsAndLoop) {
  const std::string knot = samplePath("knot.obj").string();
  const fs::path spin = dir / "spin.webp";
  const ProcessResult r =
      atelier({"turntable", knot, "-o", spin.string(), "--frames", "6", "--size", "96x72",
               "--style", "cel", "--azimuth", "10", "--elevation", "25", "--seconds", "2"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const std::vector<std::uint8_t> bytes = readBytes(spin);
  WebPData data{bytes.data(), bytes.size()};
  WebPAnimDecoderOptions opts;
  ASSERT_TRUE(WebPAnimDecoderOptionsInit(&opts));
  opts.color_mode = MODE_RGBA;
  WebPAnimDecoder* dec = WebPAnimDecoderNew(&data, &opts);
  ASSERT_NE(dec, nullptr) << "not an animated WebP";
  WebPAnimInfo info;
  ASSERT_TRUE(WebPAnimDecoderGetInfo(dec, &info));
  EXPECT_EQ(info.frame_count, 6u);
  EXPECT_EQ(info.loop_count, 0u) << "loops forever";
  EXPECT_EQ(info.canvas_width, 96u);
  int index = 0, lastTimestamp = 0;
  while (WebPAnimDecoderHasMoreFrames(dec)) {
    std::uint8_t* rgba = nullptr;
    int timestamp = 0;
    ASSERT_TRUE(WebPAnimDecoderGetNext(dec, &rgba, &timestamp));
    // The still at this frame's azimuth, framed the same way (the bounding sphere).
    const fs::path still = dir / ("still" + std::to_string(index) + ".png");
    const double azimuth = 10 + 360.0 * index / 6;
    const ProcessResult s =
        atelier({"render", knot, "-o", still.string(), "--size", "96x72", "--style", "cel", "--fit",
                 "sphere", "--azimuth", std::to_string(azimuth), "--elevation", "25"});
    ASSERT_EQ(s.exitCode, 0) << s.err;
    const Image expected = decodeImage(readBytes(still));
    EXPECT_TRUE(std::equal(expected.rgba.begin(), expected.rgba.end(), rgba))
        << "frame " << index << " differs from the still at azimuth " << azimuth;
    lastTimestamp = timestamp;
    ++index;
  }
  EXPECT_EQ(index, 6);
  EXPECT_NEAR(lastTimestamp, 2000, 1) << "six frames over --seconds 2";
  WebPAnimDecoderDelete(dec);
}

TEST_F(Turntable, NumberedStillsAndUnsupportedFormats) {
  const std::string knot = samplePath("knot.obj").string();
  const ProcessResult r = atelier({"turntable", knot, "-o", (dir / "f/{frame:03}.png").string(),
                                   "--frames", "4", "--size", "64x64"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  for (const char* name : {"000.png", "001.png", "002.png", "003.png"})
    EXPECT_EQ(decodeImage(readBytes(dir / "f" / name)).width, 64) << name;
  EXPECT_FALSE(fs::exists(dir / "f/004.png"));
  const ProcessResult mp4 = atelier({"turntable", knot, "-o", (dir / "spin.mp4").string()});
  EXPECT_EQ(mp4.exitCode, 2);
  EXPECT_NE(mp4.err.find("'.mp4' is not supported"), std::string::npos) << mp4.err;
  EXPECT_FALSE(fs::exists(dir / "spin.mp4"));
}

}  // namespace
}  // namespace atelier::test
