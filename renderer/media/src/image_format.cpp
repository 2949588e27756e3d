#include "atelier/media/image_format.hpp"

#include <jpeglib.h>
#include <webp/decode.h>
#include <webp/encode.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <csetjmp>
#include <cstdio>
#include <cstdlib>

#include "atelier/core/error.hpp"
#include "colour_profile.hpp"

namespace atelier {

namespace {

std::string lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

std::vector<std::uint8_t> encodeWebp(const Image& image, int quality) {
  WebPConfig config;
  if (!WebPConfigInit(&config)) throw Error(ErrorCode::kInternal, "libwebp version mismatch");
  if (quality < 0) {
    // Level 1 of 9: speed over size, as for PNG; `exact` keeps the colour under alpha 0.
    WebPConfigLosslessPreset(&config, 1);
    config.exact = 1;
  } else {
    config.quality = static_cast<float>(quality);
    config.method = 2;
  }
  WebPPicture picture;
  if (!WebPPictureInit(&picture)) throw Error(ErrorCode::kInternal, "libwebp version mismatch");
  picture.use_argb = 1;
  picture.width = image.width;
  picture.height = image.height;
  WebPMemoryWriter writer;
  WebPMemoryWriterInit(&writer);
  picture.writer = WebPMemoryWrite;
  picture.custom_ptr = &writer;
  struct Cleanup {
    WebPPicture& p;
    WebPMemoryWriter& w;
    ~Cleanup() {
      WebPPictureFree(&p);
      WebPMemoryWriterClear(&w);
    }
  } cleanup{picture, writer};
  if (!WebPPictureImportRGBA(&picture, image.rgba.data(), image.width * 4) ||
      !WebPEncode(&config, &picture))
    throw Error(ErrorCode::kInternal,
                "WebP encoding failed (libwebp error " + std::to_string(picture.error_code) + ")");
  return withSrgbProfile(writer.mem, writer.size);
}

struct JpegError {
  jpeg_error_mgr mgr;
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX];
};

[[noreturn]] void onJpegError(j_common_ptr info) {
  auto* e = reinterpret_cast<JpegError*>(info->err);
  (*info->err->format_message)(info, e->message);
  std::longjmp(e->jump, 1);
}

std::vector<std::uint8_t> encodeJpeg(const Image& image, int quality,
                                     const std::array<std::uint8_t, 3>& matte) {
  // Straight alpha composited on the matte, row by row (RGB).
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(image.width) * image.height * 3);
  for (std::size_t i = 0, n = static_cast<std::size_t>(image.width) * image.height; i < n; ++i) {
    const std::uint8_t* p = &image.rgba[i * 4];
    for (int c = 0; c < 3; ++c)
      rgb[i * 3 + c] =
          static_cast<std::uint8_t>((p[c] * p[3] + matte[c] * (255 - p[3]) + 127) / 255);
  }
  jpeg_compress_struct info{};
  JpegError error{};
  info.err = jpeg_std_error(&error.mgr);
  error.mgr.error_exit = onJpegError;
  unsigned char* out = nullptr;
  unsigned long size = 0;
  // libjpeg reports errors by longjmp: nothing with a destructor lives between here and there.
  if (setjmp(error.jump)) {
    jpeg_destroy_compress(&info);
    std::free(out);
    throw Error(ErrorCode::kInternal, std::string("JPEG encoding failed: ") + error.message);
  }
  jpeg_create_compress(&info);
  jpeg_mem_dest(&info, &out, &size);
  info.image_width = static_cast<JDIMENSION>(image.width);
  info.image_height = static_cast<JDIMENSION>(image.height);
  info.input_components = 3;
  info.in_color_space = JCS_RGB;
  jpeg_set_defaults(&info);
  jpeg_set_quality(&info, quality < 0 ? 90 : quality, TRUE);
  jpeg_start_compress(&info, TRUE);
  // JFIF says nothing of the primaries: an APP2 ICC profile says sRGB.
  const std::vector<std::uint8_t>& icc = srgbIccProfile();
  jpeg_write_icc_profile(&info, icc.data(), static_cast<unsigned>(icc.size()));
  while (info.next_scanline < info.image_height) {
    JSAMPROW row = &rgb[static_cast<std::size_t>(info.next_scanline) * image.width * 3];
    jpeg_write_scanlines(&info, &row, 1);
  }
  jpeg_finish_compress(&info);
  jpeg_destroy_compress(&info);
  std::vector<std::uint8_t> bytes(out, out + size);
  std::free(out);
  return bytes;
}

}  // namespace

ImageFormat imageFormatNamed(std::string_view name, const std::string& field) {
  const std::string n = lower(name);
  if (n == "png") return ImageFormat::kPng;
  if (n == "webp") return ImageFormat::kWebp;
  if (n == "jpeg" || n == "jpg") return ImageFormat::kJpeg;
  throw Error(ErrorCode::kInvalidArgument,
              "unknown image format '" + std::string(name) + "' (png, webp, jpeg)", field);
}

ImageFormat imageFormatOfPath(const std::filesystem::path& path) {
  const std::string ext = path.extension().string();
  if (ext.empty())
    throw Error(ErrorCode::kInvalidArgument,
                path.string() +
                    ": no file extension to tell the image format (.png, .webp, "
                    ".jpg; or give --format)",
                "output");
  try {
    return imageFormatNamed(ext.substr(1), "output");
  } catch (const Error&) {
    throw Error(ErrorCode::kInvalidArgument,
                path.string() + ": unknown image extension '" + ext + "' (.png, .webp, .jpg)",
                "output");
  }
}

const char* formatName(ImageFormat format) {
  switch (format) {
    case ImageFormat::kWebp: return "webp";
    case ImageFormat::kJpeg: return "jpeg";
    default: return "png";
  }
}

const char* mimeType(ImageFormat format) {
  switch (format) {
    case ImageFormat::kWebp: return "image/webp";
    case ImageFormat::kJpeg: return "image/jpeg";
    default: return "image/png";
  }
}

const char* fileExtension(ImageFormat format) {
  switch (format) {
    case ImageFormat::kWebp: return "webp";
    case ImageFormat::kJpeg: return "jpg";
    default: return "png";
  }
}

std::array<std::uint8_t, 3> matteOf(const Background& background) {
  std::array<std::uint8_t, 3> matte{255, 255, 255};
  if (!background.transparent)
    for (int c = 0; c < 3; ++c)
      matte[c] = static_cast<std::uint8_t>(
          std::lround(std::clamp(background.color[c], 0.0f, 1.0f) * 255.0f));
  return matte;
}

void validateEncodeOptions(const EncodeOptions& o) {
  if (o.quality == -1) return;
  const int low = o.format == ImageFormat::kJpeg ? 1 : 0;
  if (o.format == ImageFormat::kPng || o.quality < low || o.quality > 100)
    throw Error(ErrorCode::kInvalidArgument,
                o.format == ImageFormat::kPng
                    ? std::string("quality applies to webp and jpeg, not png")
                    : "quality " + std::to_string(o.quality) + " is out of range [" +
                          std::to_string(low) + ", 100]",
                "quality");
}

std::vector<std::uint8_t> encodeImage(const Image& image, const EncodeOptions& options) {
  validateEncodeOptions(options);
  if (image.width <= 0 || image.height <= 0)
    throw Error(ErrorCode::kInvalidArgument, "cannot encode an empty image");
  switch (options.format) {
    case ImageFormat::kWebp: return encodeWebp(image, options.quality);
    case ImageFormat::kJpeg: return encodeJpeg(image, options.quality, options.matte);
    default: return encodePng(image, options.png);
  }
}

Image decodeStill(std::span<const std::uint8_t> bytes) {
  int width = 0, height = 0;
  const bool webp = bytes.size() >= 12 && std::equal(bytes.begin(), bytes.begin() + 4, "RIFF") &&
                    std::equal(bytes.begin() + 8, bytes.begin() + 12, "WEBP");
  if (!webp) {
    Image img = decodeImage(bytes);
    if (img.width > kMaxImageSide || img.height > kMaxImageSide)
      throw Error(ErrorCode::kInvalidArgument,
                  "the image is larger than " + std::to_string(kMaxImageSide) + " a side");
    return img;
  }
  if (!WebPGetInfo(bytes.data(), bytes.size(), &width, &height))
    throw Error(ErrorCode::kInvalidArgument, "not a readable WebP image");
  if (width > kMaxImageSide || height > kMaxImageSide)
    throw Error(ErrorCode::kInvalidArgument,
                "the image is larger than " + std::to_string(kMaxImageSide) + " a side");
  Image img(width, height);
  if (!WebPDecodeRGBAInto(bytes.data(), bytes.size(), img.rgba.data(), img.rgba.size(), width * 4))
    throw Error(ErrorCode::kInvalidArgument, "not a readable WebP image");
  return img;
}

}  // namespace atelier
