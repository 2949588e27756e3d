#pragma once
// Still-image output formats: PNG (libpng), WebP lossless or lossy (libwebp) and JPEG
// (libjpeg-turbo), chosen by name or by a file's extension.
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "atelier/core/image.hpp"
#include "atelier/core/render_job.hpp"
#include "atelier/media/png.hpp"

namespace atelier {

enum class ImageFormat { kPng, kWebp, kJpeg };

// "png", "webp", "jpeg" / "jpg" (any case). Throws Error(kInvalidArgument, `field`) naming
// the accepted names for anything else.
ImageFormat imageFormatNamed(std::string_view name, const std::string& field = "format");
// The format a path's extension names (.png, .webp, .jpg, .jpeg). Throws
// Error(kInvalidArgument, "output") for a missing or unknown extension: writing PNG bytes into
// "x.tif" would lie about the file.
ImageFormat imageFormatOfPath(const std::filesystem::path& path);

const char* formatName(ImageFormat format);     // "png", "webp", "jpeg"
const char* mimeType(ImageFormat format);       // "image/png", ...
const char* fileExtension(ImageFormat format);  // "png", "webp", "jpg"

struct EncodeOptions {
  ImageFormat format = ImageFormat::kPng;
  // WebP: 0-100 lossy, -1 (the default) lossless with every pixel kept exactly, transparent
  // ones included. JPEG: 1-100, -1 = 90. Ignored for PNG.
  int quality = -1;
  PngOptions png;
  // JPEG has no alpha: pixels are composited on this colour (the job's background; white for a
  // transparent one).
  std::array<std::uint8_t, 3> matte{255, 255, 255};
};

// The JPEG matte for a job's background: its colour, white when transparent.
std::array<std::uint8_t, 3> matteOf(const Background& background);

// Checks the quality for the format: Error(kInvalidArgument, "quality") when out of range.
void validateEncodeOptions(const EncodeOptions& options);

// Decodes a PNG, JPEG (stb_image) or WebP (libwebp) still into RGBA, as an output of ours is
// read back (contact sheets). Throws Error(kInvalidArgument) for bytes that are none of them or
// an image with a side over kMaxImageSide.
Image decodeStill(std::span<const std::uint8_t> bytes);

// Encodes an RGBA image. Throws Error(kInvalidArgument) for an empty image or bad options and
// Error(kInternal) when the codec library fails.
std::vector<std::uint8_t> encodeImage(const Image& image, const EncodeOptions& options);

}  // namespace atelier
