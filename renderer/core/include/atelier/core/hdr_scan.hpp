#pragma once
// A guard for stb_image's Radiance (.hdr) reader. Debian's stb (git 2022-09-08) loops forever
// when run-length-encoded scanlines end before the image does: past the end its byte reader
// returns 0, a run of length 0, again and again. A few truncated bytes would hang a decoder
// thread, so callers check first.
#include <cstdint>
#include <span>

namespace atelier {

// True when `bytes` are a Radiance file whose RLE scanlines stop before the image's last pixel
// (stb would hang on them). False for anything else: other formats, flat pixel data, complete
// RLE data, and headers or runs that stb itself refuses. Walks the bytes once, as stb does.
bool hdrRunsTruncated(std::span<const std::uint8_t> bytes);

}  // namespace atelier
