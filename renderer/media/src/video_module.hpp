#pragma once
// The boundary between writeVideo (video_loader.cpp) and the FFmpeg module
// (libatelier_video_ffmpeg.so, ffmpeg_video.cpp), which the loader finds by name with dlsym:
// hence one extern "C" entry point, through which no exception may pass. The module catches
// everything and answers in a VideoWriteStatus; the loader turns that back into an Error.
#include <cstddef>
#include <filesystem>
#include <vector>

#include "atelier/core/image.hpp"
#include "atelier/media/video.hpp"

namespace atelier {

struct VideoWriteStatus {
  int code = 0;            // 0: written; else an ErrorCode's value
  char message[512] = {};  // one line, NUL-terminated (cut at the end when longer)
  char field[32] = {};     // Error::field(), when the error names one
};

// The module's entry point: writes the video as writeVideo says; never throws.
using WriteVideoEntry = void (*)(const std::vector<Image>& frames,
                                 const std::filesystem::path& path, const VideoOptions& options,
                                 VideoWriteStatus& status) noexcept;
constexpr const char* kWriteVideoSymbol = "atelierWriteVideo";

}  // namespace atelier
