// stb_image's Radiance reading replayed on bytes, without decoding: the header's lines as
// stbi__hdr_gettoken reads them, then the run-length scanlines as stbi__hdr_load walks them.
#include "atelier/core/hdr_scan.hpp"

#include <cstdlib>
#include <cstring>
#include <string>

namespace atelier {

namespace {

class Reader {
 public:
  explicit Reader(std::span<const std::uint8_t> bytes) : bytes_(bytes) {}
  bool atEnd() const { return pos_ >= bytes_.size(); }
  // 0 past the end, as stbi__get8.
  int next() { return atEnd() ? 0 : bytes_[pos_++]; }
  void skip(std::size_t n) { pos_ = n < bytes_.size() - pos_ ? pos_ + n : bytes_.size(); }

  // One header line as stbi__hdr_gettoken returns it (1023 characters at most; the last byte
  // of the file is never part of a token).
  std::string token() {
    std::string line;
    char c = static_cast<char>(next());
    while (!atEnd() && c != '\n') {
      line += c;
      if (line.size() == 1023) {
        while (!atEnd() && next() != '\n') {
        }
        break;
      }
      c = static_cast<char>(next());
    }
    return line;
  }

 private:
  std::span<const std::uint8_t> bytes_;
  std::size_t pos_ = 0;
};

}  // namespace

bool hdrRunsTruncated(std::span<const std::uint8_t> bytes) {
  Reader in(bytes);
  // Tokens compare as C strings, as stb's do: a NUL byte ends them.
  const std::string magic = in.token();
  if (std::strcmp(magic.c_str(), "#?RADIANCE") != 0 && std::strcmp(magic.c_str(), "#?RGBE") != 0)
    return false;
  bool valid = false;
  for (std::string line = in.token(); line.c_str()[0] != '\0'; line = in.token())
    if (std::strcmp(line.c_str(), "FORMAT=32-bit_rle_rgbe") == 0) valid = true;
  if (!valid) return false;
  const std::string size = in.token();
  if (std::strncmp(size.c_str(), "-Y ", 3) != 0) return false;
  char* end = nullptr;
  // (int) as stb casts strtol's long: "-Y 4294967297" is a height of 1 to it.
  const int height = static_cast<int>(std::strtol(size.c_str() + 3, &end, 10));
  while (*end == ' ') ++end;
  if (std::strncmp(end, "+X ", 3) != 0) return false;
  const int width = static_cast<int>(std::strtol(end + 3, nullptr, 10));
  // stb reads flat pixels outside this range (and refuses sizes past 1 << 24): no loop there.
  if (width < 8 || width >= 32768 || height <= 0 || height > (1 << 24)) return false;

  for (int y = 0; y < height; ++y) {
    const int c1 = in.next(), c2 = in.next(), high = in.next();
    if (c1 != 2 || c2 != 2 || (high & 0x80)) return false;  // stb goes on with flat pixels
    if (((high << 8) | in.next()) != width) return false;   // stb refuses the scanline
    for (int channel = 0; channel < 4; ++channel)
      for (int x = 0; x < width;) {
        if (in.atEnd()) return true;  // stb would read a count of 0 here for ever
        int count = in.next();
        if (count > 128) {
          count -= 128;
          in.next();  // the run's value
        } else {
          in.skip(static_cast<std::size_t>(count));  // literal bytes (zeros past the end)
        }
        if (count > width - x) return false;  // stb refuses the run
        x += count;
      }
  }
  return false;
}

}  // namespace atelier
