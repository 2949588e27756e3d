#pragma once
// Silences the process's stderr while it lives. Some importers inside Assimp (OpenGEX's DDL
// parser, ...) print straight to stderr; the CLI's contract is one error line of its own.
// Only for single-threaded stretches of the CLI: it swaps file descriptor 2 process-wide.
#include <fcntl.h>
#include <unistd.h>

namespace atelier::cli {

class QuietStderr {
 public:
  QuietStderr() {
    saved_ = dup(2);
    const int devNull = open("/dev/null", O_WRONLY | O_CLOEXEC);
    if (saved_ >= 0 && devNull >= 0) dup2(devNull, 2);
    if (devNull >= 0) close(devNull);
  }
  ~QuietStderr() {
    if (saved_ >= 0) {
      dup2(saved_, 2);
      close(saved_);
    }
  }
  QuietStderr(const QuietStderr&) = delete;
  QuietStderr& operator=(const QuietStderr&) = delete;

 private:
  int saved_ = -1;
};

}  // namespace atelier::cli
