#include "atelier/media/animated_webp.hpp"

#include <webp/encode.h>
#include <webp/mux.h>

#include <cmath>
#include <memory>
#include <string>

#include "atelier/core/error.hpp"
#include "colour_profile.hpp"

namespace atelier {

std::vector<std::uint8_t> encodeAnimatedWebp(const std::vector<Image>& frames,
                                             const AnimationOptions& o) {
  if (frames.empty()) throw Error(ErrorCode::kInvalidArgument, "an animation needs frames");
  if (!(o.fps > 0 && o.fps <= 120))
    throw Error(ErrorCode::kInvalidArgument, "fps must be in (0, 120]", "fps");
  if (o.quality < -1 || o.quality > 100)
    throw Error(ErrorCode::kInvalidArgument, "quality must be in [0, 100]", "quality");
  const int w = frames[0].width, h = frames[0].height;
  WebPAnimEncoderOptions ao;
  if (!WebPAnimEncoderOptionsInit(&ao)) throw Error(ErrorCode::kInternal, "libwebp mismatch");
  ao.anim_params.loop_count = o.loops;
  ao.allow_mixed = 0;
  std::unique_ptr<WebPAnimEncoder, void (*)(WebPAnimEncoder*)> enc(WebPAnimEncoderNew(w, h, &ao),
                                                                   WebPAnimEncoderDelete);
  if (!enc) throw Error(ErrorCode::kInternal, "cannot start the WebP animation encoder");
  WebPConfig config;
  if (!WebPConfigInit(&config)) throw Error(ErrorCode::kInternal, "libwebp mismatch");
  if (o.quality < 0) {
    WebPConfigLosslessPreset(&config, 1);  // speed over size, as for stills
    config.exact = 1;
  } else {
    config.quality = static_cast<float>(o.quality);
    config.method = 2;
  }
  const double frameMs = 1000.0 / o.fps;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const Image& f = frames[i];
    if (f.width != w || f.height != h)
      throw Error(ErrorCode::kInvalidArgument, "animation frames must have one size");
    WebPPicture pic;
    if (!WebPPictureInit(&pic)) throw Error(ErrorCode::kInternal, "libwebp mismatch");
    pic.use_argb = 1;
    pic.width = w;
    pic.height = h;
    const bool ok =
        WebPPictureImportRGBA(&pic, f.rgba.data(), w * 4) &&
        WebPAnimEncoderAdd(enc.get(), &pic, static_cast<int>(std::lround(i * frameMs)), &config);
    WebPPictureFree(&pic);
    if (!ok)
      throw Error(ErrorCode::kInternal, std::string("WebP animation encoding failed: ") +
                                            WebPAnimEncoderGetError(enc.get()));
  }
  // The end timestamp gives the last frame its duration.
  WebPAnimEncoderAdd(enc.get(), nullptr, static_cast<int>(std::lround(frames.size() * frameMs)),
                     nullptr);
  WebPData data;
  WebPDataInit(&data);
  if (!WebPAnimEncoderAssemble(enc.get(), &data))
    throw Error(ErrorCode::kInternal, std::string("WebP animation assembly failed: ") +
                                          WebPAnimEncoderGetError(enc.get()));
  struct Clear {
    WebPData& d;
    ~Clear() { WebPDataClear(&d); }
  } clear{data};
  return withSrgbProfile(data.bytes, data.size);
}

}  // namespace atelier
