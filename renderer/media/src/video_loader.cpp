// writeVideo: FFmpeg's part is a module, libatelier_video_ffmpeg.so (video.cpp), loaded on the
// first video. FFmpeg's libraries and their codecs are ~200 MB of a 500 MB runtime image;
// without them (the slim image, docs/DEPLOY.md) everything else runs and a video is a clear
// error naming what is missing.
#include <dlfcn.h>

#include <cctype>
#include <mutex>
#include <string>

#include "atelier/core/error.hpp"
#include "atelier/media/video.hpp"
#include "video_module.hpp"

namespace atelier {

namespace {

using WriteVideo = WriteVideoEntry;

// ATELIER_VIDEO_PLUGIN, else beside the executable (the build tree), else ../lib/atelier/
// (an installation: /usr/local/bin/atelier-bin, /usr/local/lib/atelier/).
std::vector<std::filesystem::path> candidates() {
  if (const char* path = std::getenv("ATELIER_VIDEO_PLUGIN")) return {path};
  std::error_code ec;
  const std::filesystem::path dir =
      std::filesystem::read_symlink("/proc/self/exe", ec).parent_path();
  const char* name = "libatelier_video_ffmpeg.so";
  return {dir / name, dir / ".." / "lib" / "atelier" / name};
}

WriteVideo loadWriter(std::string& why) {
  for (const std::filesystem::path& p : candidates()) {
    void* module = dlopen(p.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!module) {
      // Keep the most telling reason: a module that is there but lacks FFmpeg's libraries.
      const std::string error = dlerror();
      if (why.empty() || std::filesystem::exists(p)) why = error;
      continue;
    }
    if (auto* f = reinterpret_cast<WriteVideo>(dlsym(module, kWriteVideoSymbol))) return f;
    why = dlerror();
  }
  return nullptr;
}

}  // namespace

bool videoFormatOfPath(const std::filesystem::path& path, VideoFormat& format) {
  std::string ext = path.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".mp4")
    format = VideoFormat::kMp4;
  else if (ext == ".gif")
    format = VideoFormat::kGif;
  else
    return false;
  return true;
}

void writeVideo(const std::vector<Image>& frames, const std::filesystem::path& path,
                const VideoOptions& options) {
  static std::once_flag once;
  static WriteVideo writer = nullptr;
  static std::string why;
  std::call_once(once, [] { writer = loadWriter(why); });
  if (!writer)
    throw Error(ErrorCode::kInvalidArgument,
                "MP4 and GIF need FFmpeg's libraries, which this installation lacks (" + why +
                    "); animated WebP (.webp) and numbered PNG frames work without them",
                "output");
  VideoWriteStatus status;
  writer(frames, path, options, status);
  if (status.code != 0)
    throw Error(static_cast<ErrorCode>(status.code), status.message, status.field);
}

}  // namespace atelier
