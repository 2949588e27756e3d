#include <png.h>
#include <stb/stb_image.h>
#include <zlib.h>

#include <unistd.h>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>
#include <string>

#include "atelier/core/error.hpp"
#include "atelier/core/hdr_scan.hpp"
#include "atelier/media/png.hpp"

namespace atelier {

namespace {

void appendBytes(png_structp png, png_bytep data, png_size_t length) {
  auto* out = static_cast<std::vector<std::uint8_t>*>(png_get_io_ptr(png));
  out->insert(out->end(), data, data + length);
}

void flushNothing(png_structp) {}

}  // namespace

std::vector<std::uint8_t> encodePng(const Image& image, const PngOptions& options) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgba.size() != static_cast<size_t>(image.width) * image.height * 4)
    throw Error(ErrorCode::kInvalidArgument, "cannot encode an empty or inconsistent image");
  std::vector<std::uint8_t> out;
  out.reserve(image.rgba.size() / 4 + 1024);

  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  if (!png) throw Error(ErrorCode::kInternal, "png_create_write_struct failed");
  png_infop info = png_create_info_struct(png);
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    throw Error(ErrorCode::kInternal, "png_create_info_struct failed");
  }
  // libpng reports errors by longjmp; nothing with a destructor is created below this point
  // before png_write_end, so jumping back here is safe.
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw Error(ErrorCode::kInternal, "libpng failed while encoding");
  }
  png_set_write_fn(png, &out, appendBytes, flushNothing);
  png_set_IHDR(png, info, image.width, image.height, 8, PNG_COLOR_TYPE_RGBA, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_compression_level(png, options.compressionLevel);
  png_set_filter(png, PNG_FILTER_TYPE_BASE, options.subFilter ? PNG_FILTER_SUB : PNG_FILTER_NONE);
  // The pixels are sRGB: say so (sRGB, with the gAMA and cHRM it implies for readers that know
  // only those), so that viewers and browsers do not guess.
  png_set_sRGB_gAMA_and_cHRM(png, info, PNG_sRGB_INTENT_PERCEPTUAL);
  png_write_info(png, info);
  const size_t stride = static_cast<size_t>(image.width) * 4;
  for (int y = 0; y < image.height; ++y)
    png_write_row(png, const_cast<png_bytep>(image.rgba.data() + stride * y));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return out;
}

namespace {

static_assert(sizeof(png_color) == 3, "PassImage::palette is passed to libpng as png_color");

// libpng's part of encodePassPng, apart so that nothing with a destructor lives in the frame
// its longjmp returns to. False when libpng failed.
bool writePassPng(std::vector<std::uint8_t>* out, const PassImage& pass, std::size_t rowBytes,
                  png_text* texts, int textCount) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  if (!png) return false;
  png_infop info = png_create_info_struct(png);
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    return false;
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_set_write_fn(png, out, appendBytes, flushNothing);
  const bool indexed = !pass.palette.empty();
  png_set_IHDR(png, info, pass.width, pass.height, pass.bitDepth,
               indexed              ? PNG_COLOR_TYPE_PALETTE
               : pass.channels == 1 ? PNG_COLOR_TYPE_GRAY
                                    : PNG_COLOR_TYPE_RGB,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  if (indexed)
    png_set_PLTE(png, info, reinterpret_cast<png_const_colorp>(pass.palette.data()),
                 static_cast<int>(pass.palette.size()));
  // Run-length zlib: flat id and mask regions shrink as well as with deflate's matches, at a
  // fraction of the time (five passes beside every image).
  png_set_compression_level(png, 1);
  png_set_compression_strategy(png, Z_RLE);
  // Indices are not magnitudes: a difference filter only scatters an id map's runs.
  png_set_filter(png, PNG_FILTER_TYPE_BASE, indexed ? PNG_FILTER_NONE : PNG_FILTER_SUB);
  // Data, not colour: no sRGB chunk (a depth or an id is not to be colour managed).
  if (textCount > 0) png_set_text(png, info, texts, textCount);
  png_write_info(png, info);
  for (int y = 0; y < pass.height; ++y)
    png_write_row(png, const_cast<png_bytep>(pass.data.data() + rowBytes * y));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

}  // namespace

std::vector<std::uint8_t> encodePassPng(const PassImage& pass) {
  const std::size_t rowBytes =
      static_cast<std::size_t>(pass.width) * pass.channels * (pass.bitDepth / 8);
  if (pass.width <= 0 || pass.height <= 0 || (pass.channels != 1 && pass.channels != 3) ||
      (pass.bitDepth != 8 && pass.bitDepth != 16) || pass.data.size() != rowBytes * pass.height ||
      (!pass.palette.empty() &&
       (pass.channels != 1 || pass.bitDepth != 8 || pass.palette.size() > 256)))
    throw Error(ErrorCode::kInvalidArgument, "cannot encode an empty or inconsistent pass");
  std::vector<std::uint8_t> out;
  out.reserve(pass.data.size() / 4 + 1024);
  std::vector<png_text> texts(pass.text.size());
  for (std::size_t i = 0; i < pass.text.size(); ++i) {
    texts[i].compression = PNG_TEXT_COMPRESSION_NONE;
    texts[i].key = const_cast<char*>(pass.text[i].first.c_str());
    texts[i].text = const_cast<char*>(pass.text[i].second.c_str());
    texts[i].text_length = pass.text[i].second.size();
  }
  if (!writePassPng(&out, pass, rowBytes, texts.data(), static_cast<int>(texts.size())))
    throw Error(ErrorCode::kInternal, "libpng failed while encoding a pass");
  return out;
}

Image decodeImage(std::span<const std::uint8_t> bytes) {
  int w = 0, h = 0, channels = 0;
  // Debian's stb loops for ever on a Radiance file whose run-length data ends early.
  if (hdrRunsTruncated(bytes))
    throw Error(ErrorCode::kInvalidArgument,
                "cannot decode image: a Radiance (.hdr) file whose pixel data ends early");
  stbi_uc* data =
      stbi_load_from_memory(bytes.data(), static_cast<int>(bytes.size()), &w, &h, &channels, 4);
  if (!data)
    throw Error(ErrorCode::kInvalidArgument,
                std::string("cannot decode image: ") + stbi_failure_reason());
  Image image(w, h);
  std::memcpy(image.rgba.data(), data, image.rgba.size());
  stbi_image_free(data);
  return image;
}

void writeFileAtomic(const std::filesystem::path& path, std::span<const std::uint8_t> bytes) {
  std::filesystem::path dir = path.parent_path();
  if (dir.empty()) dir = ".";
  std::random_device rd;
  const std::filesystem::path tmp = dir / ("." + path.filename().string() + ".tmp" +
                                           std::to_string(getpid()) + "-" + std::to_string(rd()));
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f)
    throw Error(ErrorCode::kIo, "cannot write " + path.string() + ": " + std::strerror(errno));
  const bool written = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
  const int writeErrno = errno;
  const bool closed = std::fclose(f) == 0;
  if (!written || !closed) {
    std::filesystem::remove(tmp);
    throw Error(ErrorCode::kIo, "cannot write " + path.string() + ": " +
                                    std::strerror(written ? errno : writeErrno));
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp);
    throw Error(ErrorCode::kIo, "cannot write " + path.string() + ": " + ec.message());
  }
}

}  // namespace atelier
