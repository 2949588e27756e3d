// MP4 and GIF through FFmpeg's libraries: built as a module (libatelier_video_ffmpeg.so) that
// video_loader.cpp loads on the first video, so that a runtime without FFmpeg still runs.
#include "atelier/media/video.hpp"
#include "video_module.hpp"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavfilter/avfilter.h>
#include <libavfilter/buffersink.h>
#include <libavfilter/buffersrc.h>
#include <libavformat/avformat.h>
#include <libavutil/imgutils.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <string>
#include <system_error>

#include "atelier/core/error.hpp"

namespace atelier {

namespace {

[[noreturn]] void fail(const std::string& what, int err = 0) {
  char text[AV_ERROR_MAX_STRING_SIZE] = {};
  if (err) av_strerror(err, text, sizeof text);
  throw Error(ErrorCode::kInternal, what + (err ? std::string(": ") + text : std::string()));
}

void check(int err, const char* what) {
  if (err < 0) fail(what, err);
}

struct FrameFree {
  void operator()(AVFrame* f) const { av_frame_free(&f); }
};
struct PacketFree {
  void operator()(AVPacket* p) const { av_packet_free(&p); }
};
struct CodecFree {
  void operator()(AVCodecContext* c) const { avcodec_free_context(&c); }
};
struct GraphFree {
  void operator()(AVFilterGraph* g) const { avfilter_graph_free(&g); }
};
using FramePtr = std::unique_ptr<AVFrame, FrameFree>;

// An RGB24 frame: the image composited on the matte (straight alpha).
FramePtr rgbFrame(const Image& image, const std::array<std::uint8_t, 3>& matte) {
  FramePtr f(av_frame_alloc());
  if (!f) throw std::bad_alloc();
  f->format = AV_PIX_FMT_RGB24;
  f->width = image.width;
  f->height = image.height;
  check(av_frame_get_buffer(f.get(), 0), "allocating a video frame");
  for (int y = 0; y < image.height; ++y) {
    std::uint8_t* row = f->data[0] + static_cast<std::ptrdiff_t>(y) * f->linesize[0];
    for (int x = 0; x < image.width; ++x) {
      const std::uint8_t* p = image.pixel(x, y);
      for (int c = 0; c < 3; ++c)
        row[x * 3 + c] =
            static_cast<std::uint8_t>((p[c] * p[3] + matte[c] * (255 - p[3]) + 127) / 255);
    }
  }
  return f;
}

// Sends one frame (or the end: null) to the encoder and writes what comes out.
void encode(AVCodecContext* codec, AVFrame* frame, AVFormatContext* out, AVStream* stream) {
  check(avcodec_send_frame(codec, frame), "encoding a frame");
  std::unique_ptr<AVPacket, PacketFree> packet(av_packet_alloc());
  for (;;) {
    const int r = avcodec_receive_packet(codec, packet.get());
    if (r == AVERROR(EAGAIN) || r == AVERROR_EOF) return;
    check(r, "encoding a frame");
    if (packet->duration == 0) packet->duration = 1;  // one frame: the last one lasts too
    av_packet_rescale_ts(packet.get(), codec->time_base, stream->time_base);
    packet->stream_index = stream->index;
    check(av_interleaved_write_frame(out, packet.get()), "writing the video");
  }
}

}  // namespace

}  // namespace atelier

// The module's one entry point, found by video_loader.cpp with dlsym (C linkage: an
// unmangled name); it throws atelier::Error as writeVideo documents.
namespace atelier {
namespace {

void writeVideoFile(const std::vector<Image>& frames, const std::filesystem::path& path,
                    const VideoOptions& o) {
  if (frames.empty()) throw Error(ErrorCode::kInvalidArgument, "a video needs frames");
  const int w = frames[0].width, h = frames[0].height;
  for (const Image& f : frames)
    if (f.width != w || f.height != h)
      throw Error(ErrorCode::kInvalidArgument, "video frames must have one size");
  const bool mp4 = o.format == VideoFormat::kMp4;
  if (mp4 && (w % 2 || h % 2))
    throw Error(ErrorCode::kInvalidArgument,
                "MP4 (H.264, 4:2:0) needs an even width and height, got " + std::to_string(w) +
                    "x" + std::to_string(h),
                "size");
  if (!(o.fps > 0 && o.fps <= 120))
    throw Error(ErrorCode::kInvalidArgument, "fps must be in (0, 120]", "fps");
  if (o.crf < 0 || o.crf > 51) throw Error(ErrorCode::kInvalidArgument, "crf must be in [0, 51]");
  av_log_set_level(AV_LOG_ERROR);

  // A rational frame rate: fps to 1/1000 of a frame per second.
  const AVRational rate{static_cast<int>(std::lround(o.fps * 1000)), 1000};
  const AVRational timeBase{rate.den, rate.num};
  const std::filesystem::path temp = path.string() + ".tmp" + std::to_string(::getpid());
  const char* muxer = mp4 ? "mp4" : "gif";

  AVFormatContext* rawOut = nullptr;
  check(avformat_alloc_output_context2(&rawOut, nullptr, muxer, temp.c_str()), "opening the muxer");
  std::unique_ptr<AVFormatContext, void (*)(AVFormatContext*)> out(rawOut, [](AVFormatContext* c) {
    if (c->pb) avio_closep(&c->pb);
    avformat_free_context(c);
  });
  const AVCodec* encoder =
      mp4 ? avcodec_find_encoder_by_name("libx264") : avcodec_find_encoder(AV_CODEC_ID_GIF);
  if (!encoder) fail(mp4 ? "this FFmpeg has no libx264 encoder" : "this FFmpeg has no GIF encoder");
  AVStream* stream = avformat_new_stream(out.get(), nullptr);
  if (!stream) fail("adding the video stream");
  std::unique_ptr<AVCodecContext, CodecFree> codec(avcodec_alloc_context3(encoder));
  codec->width = w;
  codec->height = h;
  codec->time_base = timeBase;
  codec->framerate = rate;
  codec->pix_fmt = mp4 ? AV_PIX_FMT_YUV420P : AV_PIX_FMT_PAL8;
  if (out->oformat->flags & AVFMT_GLOBALHEADER) codec->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  AVDictionary* opts = nullptr;
  if (mp4) {
    av_dict_set(&opts, "crf", std::to_string(o.crf).c_str(), 0);
    av_dict_set(&opts, "preset", "veryfast", 0);
    // No B-frames: with them the MP4 muxer starts the track with an edit list that players
    // apply by dropping the first frame (12 frames in, 11 shown). A turntable is short and
    // loops; B-frames would save little.
    av_dict_set(&opts, "bf", "0", 0);
  }
  const int opened = avcodec_open2(codec.get(), encoder, &opts);
  av_dict_free(&opts);
  check(opened, "opening the encoder");
  check(avcodec_parameters_from_context(stream->codecpar, codec.get()), "stream parameters");
  stream->time_base = timeBase;
  check(avio_open(&out->pb, temp.c_str(), AVIO_FLAG_WRITE), "creating the video file");
  AVDictionary* muxOpts = nullptr;
  if (mp4) av_dict_set(&muxOpts, "movflags", "+faststart", 0);  // playable while it loads
  if (!mp4) av_dict_set(&muxOpts, "loop", "0", 0);              // GIF: forever
  const int header = avformat_write_header(out.get(), &muxOpts);
  av_dict_free(&muxOpts);
  check(header, "writing the video header");

  try {
    if (mp4) {
      SwsContext* sws = sws_getContext(w, h, AV_PIX_FMT_RGB24, w, h, AV_PIX_FMT_YUV420P,
                                       SWS_BICUBIC, nullptr, nullptr, nullptr);
      if (!sws) fail("creating the colour converter");
      std::unique_ptr<SwsContext, void (*)(SwsContext*)> swsGuard(sws, sws_freeContext);
      for (std::size_t i = 0; i < frames.size(); ++i) {
        const FramePtr rgb = rgbFrame(frames[i], o.matte);
        FramePtr yuv(av_frame_alloc());
        yuv->format = AV_PIX_FMT_YUV420P;
        yuv->width = w;
        yuv->height = h;
        check(av_frame_get_buffer(yuv.get(), 0), "allocating a video frame");
        sws_scale(sws, rgb->data, rgb->linesize, 0, h, yuv->data, yuv->linesize);
        yuv->pts = static_cast<std::int64_t>(i);
        encode(codec.get(), yuv.get(), out.get(), stream);
      }
    } else {
      // palettegen sees every frame before paletteuse maps them: one palette for the whole
      // loop, chosen from its own colours.
      std::unique_ptr<AVFilterGraph, GraphFree> graph(avfilter_graph_alloc());
      AVFilterContext *src = nullptr, *sink = nullptr;
      const std::string args = "video_size=" + std::to_string(w) + "x" + std::to_string(h) +
                               ":pix_fmt=" + std::to_string(AV_PIX_FMT_RGB24) +
                               ":time_base=" + std::to_string(timeBase.num) + "/" +
                               std::to_string(timeBase.den);
      check(avfilter_graph_create_filter(&src, avfilter_get_by_name("buffer"), "in", args.c_str(),
                                         nullptr, graph.get()),
            "the GIF filter graph");
      check(avfilter_graph_create_filter(&sink, avfilter_get_by_name("buffersink"), "out", nullptr,
                                         nullptr, graph.get()),
            "the GIF filter graph");
      AVFilterInOut* outputs = avfilter_inout_alloc();
      AVFilterInOut* inputs = avfilter_inout_alloc();
      outputs->name = av_strdup("in");
      outputs->filter_ctx = src;
      inputs->name = av_strdup("out");
      inputs->filter_ctx = sink;
      const int parsed = avfilter_graph_parse_ptr(
          graph.get(),
          "split[a][b];[a]palettegen=stats_mode=full[p];[b][p]paletteuse=dither=sierra2_4a",
          &inputs, &outputs, nullptr);
      avfilter_inout_free(&inputs);
      avfilter_inout_free(&outputs);
      check(parsed, "the GIF filter graph");
      check(avfilter_graph_config(graph.get(), nullptr), "the GIF filter graph");
      FramePtr filtered(av_frame_alloc());
      const auto drain = [&] {
        for (;;) {
          const int r = av_buffersink_get_frame(sink, filtered.get());
          if (r == AVERROR(EAGAIN) || r == AVERROR_EOF) return;
          check(r, "filtering a frame");
          encode(codec.get(), filtered.get(), out.get(), stream);
          av_frame_unref(filtered.get());
        }
      };
      for (std::size_t i = 0; i < frames.size(); ++i) {
        FramePtr rgb = rgbFrame(frames[i], o.matte);
        rgb->pts = static_cast<std::int64_t>(i);
        check(av_buffersrc_add_frame(src, rgb.get()), "filtering a frame");
        drain();
      }
      check(av_buffersrc_add_frame(src, nullptr), "filtering the last frame");
      drain();
    }
    encode(codec.get(), nullptr, out.get(), stream);
    check(av_write_trailer(out.get()), "finishing the video");
    out.reset();
    std::error_code ec;
    std::filesystem::rename(temp, path, ec);
    if (ec) throw Error(ErrorCode::kIo, path.string() + ": " + ec.message());
  } catch (...) {
    out.reset();
    std::error_code ec;
    std::filesystem::remove(temp, ec);
    throw;
  }
}

void copyText(const std::string& text, char* out, std::size_t size) {
  const std::size_t n = std::min(text.size(), size - 1);
  std::memcpy(out, text.data(), n);
  out[n] = '\0';
}

}  // namespace
}  // namespace atelier

// The module's one entry point (video_module.hpp): every failure, FFmpeg's or std::bad_alloc,
// becomes a status; nothing is thrown across the C boundary.
extern "C" __attribute__((visibility("default"))) void atelierWriteVideo(
    const std::vector<atelier::Image>& frames, const std::filesystem::path& path,
    const atelier::VideoOptions& options, atelier::VideoWriteStatus& status) noexcept {
  using namespace atelier;
  status = VideoWriteStatus{};
  try {
    writeVideoFile(frames, path, options);
  } catch (const Error& e) {
    status.code = static_cast<int>(e.code());
    copyText(e.what(), status.message, sizeof status.message);
    copyText(e.field(), status.field, sizeof status.field);
  } catch (const std::bad_alloc&) {
    status.code = static_cast<int>(ErrorCode::kInternal);
    copyText("out of memory while writing the video", status.message, sizeof status.message);
  } catch (const std::exception& e) {
    status.code = static_cast<int>(ErrorCode::kInternal);
    copyText(std::string("writing the video: ") + e.what(), status.message, sizeof status.message);
  } catch (...) {
    status.code = static_cast<int>(ErrorCode::kInternal);
    copyText("writing the video failed", status.message, sizeof status.message);
  }
}
