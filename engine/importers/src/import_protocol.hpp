#pragma once
// Frames between the server and an import worker, over pipes: a kind byte, a 64-bit length,
// the payload. Request 'Q' (JSON: file, root, display, max_triangles, max_memory,
// cpu_seconds); answers 'S' (a scene blob), 'E' (JSON: code, message, detail: the
// import's own error), 'C' (JSON: signal or exit status: the importer died).
#include <chrono>
#include <cstdint>
#include <string>

namespace atelier::engine::import {

struct Frame {
  char kind = 0;
  std::string payload;
};

// Writes a frame to `fd`; false when the other end is gone.
bool writeFrame(int fd, char kind, const std::string& payload);

enum class ReadStatus { kOk, kClosed, kTimeout, kTooLarge };

// Reads one frame from `fd`, waiting until `deadline`; payloads above `maxBytes` are refused.
ReadStatus readFrame(int fd, Frame& frame, std::chrono::steady_clock::time_point deadline,
                     std::size_t maxBytes);

}  // namespace atelier::engine::import
