// `atelier turntable`: the animated WebP has the asked frames, loops forever, and each frame
// is exactly the still of its azimuth (lossless); numbered stills; unsupported formats refused.
#include <gtest/gtest.h>
#include <webp/demux.h>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
}

#include <fstream>

#include "atelier/media/png.hpp"
#include "cli_fixture.hpp"

namespace atelier::test {
namespace {

namespace fs = std::filesystem;

class Turntable : public CliFixture {
 protected:
  Turntable() { timeoutSeconds = 300; }  // dozens of frames
};

TEST_F(Turntable, FramesAreTheStillsOfTheirAzimuthsAndLoop) {
  const std::string knot = samplePath("knot.obj").string();
  const fs::path spin = dir / "spin.webp";
  const ProcessResult r =
      atelier({"turntable", knot, "-o", spin.string(), "--frames", "6", "--size", "96x72",
               "--style", "cel", "--azimuth", "10", "--elevation", "25", "--seconds", "2"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const std::vector<std::uint8_t> bytes = fileBytes(spin);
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
    const Image expected = decodeImage(fileBytes(still));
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
    EXPECT_EQ(decodeImage(fileBytes(dir / "f" / name)).width, 64) << name;
  EXPECT_FALSE(fs::exists(dir / "f/004.png"));
  const ProcessResult avi = atelier({"turntable", knot, "-o", (dir / "spin.avi").string()});
  EXPECT_EQ(avi.exitCode, 2);
  EXPECT_NE(avi.err.find("'.avi' is not supported"), std::string::npos) << avi.err;
  EXPECT_FALSE(fs::exists(dir / "spin.avi"));
}

// Frames (packets), the frames a player decodes and shows (libavformat applies the MP4's edit
// list: packets it marks discard are decoded but not shown) and duration of a video file.
struct VideoFacts {
  int frames = 0;
  int decoded = 0;
  double seconds = 0;
  std::string codec;
  int width = 0, height = 0;
};

VideoFacts readVideo(const fs::path& path) {
  VideoFacts v;
  AVFormatContext* ctx = nullptr;
  if (avformat_open_input(&ctx, path.c_str(), nullptr, nullptr) < 0) return v;
  avformat_find_stream_info(ctx, nullptr);
  const int s = av_find_best_stream(ctx, AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
  if (s >= 0) {
    AVStream* st = ctx->streams[s];
    v.codec = avcodec_get_name(st->codecpar->codec_id);
    v.width = st->codecpar->width;
    v.height = st->codecpar->height;
    const AVCodec* decoder = avcodec_find_decoder(st->codecpar->codec_id);
    AVCodecContext* dec = decoder ? avcodec_alloc_context3(decoder) : nullptr;
    if (dec && (avcodec_parameters_to_context(dec, st->codecpar) < 0 ||
                avcodec_open2(dec, decoder, nullptr) < 0))
      avcodec_free_context(&dec);
    AVPacket* p = av_packet_alloc();
    AVFrame* f = av_frame_alloc();
    const auto drain = [&] {
      while (dec && avcodec_receive_frame(dec, f) >= 0) {
        ++v.decoded;
        av_frame_unref(f);
      }
    };
    std::int64_t end = 0;
    while (av_read_frame(ctx, p) >= 0) {
      if (p->stream_index == s) {
        ++v.frames;
        end = std::max<std::int64_t>(end, p->pts + p->duration);
        if (dec && avcodec_send_packet(dec, p) >= 0) drain();
      }
      av_packet_unref(p);
    }
    if (dec && avcodec_send_packet(dec, nullptr) >= 0) drain();
    av_frame_free(&f);
    avcodec_free_context(&dec);
    av_packet_free(&p);
    v.seconds = end * av_q2d(st->time_base);
  }
  avformat_close_input(&ctx);
  return v;
}

// Every frame in, every frame out, whatever the count: a player decodes and shows all of them
// for the whole duration (12 frames gave 11 shown, 2.75 s of 3, when the encoder's B-frames
// made the muxer cut the first frame with an edit list).
TEST_F(Turntable, Mp4ShowsEveryFrameForAnyCount) {
  const std::string knot = samplePath("knot.obj").string();
  for (const int count : {2, 12, 13, 36}) {
    const fs::path mp4 = dir / ("count" + std::to_string(count) + ".mp4");
    const ProcessResult r =
        atelier({"turntable", knot, "-o", mp4.string(), "--frames", std::to_string(count), "--fps",
                 "4", "--size", "64x48", "--style", "phong"});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const VideoFacts m = readVideo(mp4);
    EXPECT_EQ(m.frames, count);
    EXPECT_EQ(m.decoded, count) << count << " frames";
    EXPECT_NEAR(m.seconds, count / 4.0, 0.01) << count << " frames";
  }
}

TEST_F(Turntable, Mp4AndGifHaveTheFramesAndTheDuration) {
  const std::string knot = samplePath("knot.obj").string();
  const fs::path mp4 = dir / "spin.mp4", gif = dir / "spin.gif";
  for (const fs::path& out : {mp4, gif}) {
    const ProcessResult r = atelier({"turntable", knot, "-o", out.string(), "--frames", "24",
                                     "--fps", "12", "--size", "128x96", "--style", "cel"});
    ASSERT_EQ(r.exitCode, 0) << out << ": " << r.err;
  }
  const VideoFacts m = readVideo(mp4);
  EXPECT_EQ(m.codec, "h264");
  EXPECT_EQ(m.frames, 24);
  EXPECT_EQ(m.decoded, 24) << "every frame shown";
  EXPECT_NEAR(m.seconds, 2.0, 0.01);
  EXPECT_EQ(m.width, 128);
  const VideoFacts g = readVideo(gif);
  EXPECT_EQ(g.codec, "gif");
  EXPECT_EQ(g.frames, 24);
  EXPECT_NEAR(g.seconds, 2.0, 0.05);  // GIF delays are in hundredths of a second
  // The GIF's first frame looks like the still: its palette is made from the frames.
  const Image first = decodeImage(fileBytes(gif));
  const fs::path still = dir / "still.png";
  ASSERT_EQ(atelier({"render", knot, "-o", still.string(), "--size", "128x96", "--style", "cel",
                     "--fit", "sphere"})
                .exitCode,
            0);
  const Image expected = decodeImage(fileBytes(still));
  ASSERT_EQ(first.width, expected.width);
  double diff = 0;
  for (std::size_t i = 0; i < first.rgba.size(); i += 4)
    for (int c = 0; c < 3; ++c) diff += std::abs(first.rgba[i + c] - expected.rgba[i + c]);
  // Mean difference per channel, in levels: palette quantisation and dithering stay small
  // on a cel image of a few flat tones; a wrong frame or a broken palette is far off.
  EXPECT_LT(diff / (static_cast<double>(first.rgba.size()) / 4 * 3), 3.0);
  // Odd sizes cannot be 4:2:0 H.264: refused before rendering.
  const ProcessResult odd =
      atelier({"turntable", knot, "-o", (dir / "odd.mp4").string(), "--size", "101x100"});
  EXPECT_EQ(odd.exitCode, 2);
  EXPECT_FALSE(fs::exists(dir / "odd.mp4"));
}

// FFmpeg is a module loaded for the first video (the slim runtime image leaves it out): when
// it cannot be loaded, a video is a usage error naming what is missing, nothing is written,
// and animated WebP still works.
TEST_F(Turntable, WithoutFfmpegAVideoIsAClearErrorAndWebpStillWorks) {
  const std::string knot = samplePath("knot.obj").string();
  const std::vector<std::string> env = {"ATELIER_VIDEO_PLUGIN=" + (dir / "absent.so").string()};
  const ProcessResult mp4 = atelier(
      {"turntable", knot, "-o", (dir / "spin.mp4").string(), "--frames", "4", "--size", "64x64"},
      env);
  EXPECT_EQ(mp4.exitCode, 2);
  EXPECT_NE(mp4.err.find("MP4 and GIF need FFmpeg's libraries"), std::string::npos) << mp4.err;
  EXPECT_NE(mp4.err.find("absent.so"), std::string::npos) << mp4.err;
  EXPECT_FALSE(fs::exists(dir / "spin.mp4"));
  const ProcessResult webp = atelier(
      {"turntable", knot, "-o", (dir / "spin.webp").string(), "--frames", "4", "--size", "64x64"},
      env);
  EXPECT_EQ(webp.exitCode, 0) << webp.err;
  EXPECT_TRUE(fs::exists(dir / "spin.webp"));
}

}  // namespace
}  // namespace atelier::test
