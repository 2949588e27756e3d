#pragma once
// PNG encoding (libpng) and decoding (stb_image), and atomic file writes.
#include <cstdint>
#include <filesystem>
#include <span>
#include <vector>

#include "atelier/core/image.hpp"
#include "atelier/core/render_passes.hpp"

namespace atelier {

struct PngOptions {
  // zlib level 0-9. Encoding dominates a small model's render cost, so the default favours
  // speed: level 1 + SUB takes ~10 ms for a 1024x1024 render here, level 6 + SUB 26-42 ms and
  // libpng's default (level 6, adaptive filters) ~53 ms; files are 15-60% larger than level 6.
  int compressionLevel = 1;
  bool subFilter = true;  // false: no filter (fastest, larger files)
};

// Encodes an RGBA image as an 8-bit RGBA PNG. Throws Error(kInternal) if libpng fails and
// Error(kInvalidArgument) for an empty image.
std::vector<std::uint8_t> encodePng(const Image& image, const PngOptions& options = {});

// Encodes a pass (render_passes.hpp) as a grey or RGB PNG of 8 or 16 bits with its text chunks
// (no sRGB chunk: depths and ids are data, not colour). Throws Error(kInvalidArgument) for an
// inconsistent pass and Error(kInternal) if libpng fails.
std::vector<std::uint8_t> encodePassPng(const PassImage& pass);

// Decodes PNG (or any format stb_image reads) bytes into RGBA.
// Throws Error(kInvalidArgument) naming stb's reason when the bytes are not a readable image.
Image decodeImage(std::span<const std::uint8_t> bytes);

// Writes bytes to a temporary file beside `path` and renames it over `path`, so a failure never
// leaves a partial file. Throws Error(kIo) naming the path and the OS reason.
void writeFileAtomic(const std::filesystem::path& path, std::span<const std::uint8_t> bytes);

}  // namespace atelier
