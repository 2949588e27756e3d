#pragma once
// Animations as video files through FFmpeg's libraries: MP4 (H.264 by libx264, yuv420p,
// faststart for the web) and GIF (a palette generated from the frames, palettegen +
// paletteuse, not a fixed one). Frames are composited on a matte: neither format keeps alpha.
#include <array>
#include <cstdint>
#include <filesystem>
#include <vector>

#include "atelier/core/image.hpp"

namespace atelier {

enum class VideoFormat { kMp4, kGif };

struct VideoOptions {
  VideoFormat format = VideoFormat::kMp4;
  double fps = 12;
  int crf = 20;  // H.264 quality: 0 lossless .. 51; 18-23 looks clean
  std::array<std::uint8_t, 3> matte{255, 255, 255};
};

// The format a path's extension names (.mp4, .gif), or nullopt.
bool videoFormatOfPath(const std::filesystem::path& path, VideoFormat& format);

// Writes the frames (one size; MP4 needs even sides) to `path`, through a temporary file
// renamed at the end: a failure leaves nothing. Throws Error(kInvalidArgument) for bad frames or
// options, Error(kIo) when the file cannot be written and Error(kInternal) when FFmpeg fails.
void writeVideo(const std::vector<Image>& frames, const std::filesystem::path& path,
                const VideoOptions& options);

}  // namespace atelier
