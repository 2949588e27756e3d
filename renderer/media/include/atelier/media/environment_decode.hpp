#pragma once
// Environment maps from files: equirectangular Radiance .hdr (RGBE), PNG or JPEG.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>

#include "atelier/core/environment.hpp"
#include "atelier/core/render_job.hpp"

namespace atelier {

// The largest environment decodeEnvironment returns: prefiltering reads every texel, and
// 1024 x 512 is finer than its sharpest level needs.
inline constexpr int kMaxEnvironmentWidth = 1024;
inline constexpr int kMaxEnvironmentHeight = 512;

// Decodes an equirectangular environment to linear RGB: .hdr as stored (linear), 8-bit images
// as sRGB. The dimensions are read from the header before any pixel is decoded. A source
// larger than kMaxEnvironmentWidth x kMaxEnvironmentHeight is box-filtered down by the smallest
// integer factor that fits. Values go through sanitizeRadiance (finite, 0 to 65504).
// Throws Error(kInvalidArgument, "<name>: <reason>") when the bytes are not a readable image,
// when it has more than maxPixels pixels, when its aspect is not 2:1 within 1%, or when it is
// a .hdr whose run-length data ends early (see hdr_scan.hpp).
EnvironmentImage decodeEnvironment(std::span<const std::uint8_t> bytes, const std::string& name,
                                   std::size_t maxPixels = std::size_t{4096} * 2048);

// The largest environment file readEnvironmentFile reads: a 4096 x 2048 .hdr is about 32 MiB.
inline constexpr std::size_t kMaxEnvironmentFileBytes = std::size_t{64} << 20;

// Reads at most maxBytes of `file` (counted while reading, so a file that grows meanwhile is
// still bounded) and decodes it as decodeEnvironment does. `name` is what messages call it.
// Throws Error(kLimitExceeded, "<name>: larger than N MiB"), Error(kInvalidArgument,
// "<name>: <reason>") for a file that cannot be opened or read, and decodeEnvironment's errors.
EnvironmentImage readEnvironmentFile(const std::filesystem::path& file, const std::string& name,
                                     std::size_t maxBytes = kMaxEnvironmentFileBytes);

// readEnvironmentFile's image as a job's environment called `jobName`, keyed by its content
// (environmentKey). Throws as readEnvironmentFile does, its messages naming `name`.
JobEnvironment readJobEnvironment(const std::filesystem::path& file, const std::string& jobName,
                                  const std::string& name,
                                  std::size_t maxBytes = kMaxEnvironmentFileBytes);

}  // namespace atelier
