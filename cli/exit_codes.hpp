#pragma once
// The CLI's documented exit statuses (README "Exit codes").
#include "atelier/core/error.hpp"

namespace atelier::cli {

enum ExitCode : int {
  kExitOk = 0,
  kExitInternal = 1,       // a bug or unexpected GL failure
  kExitUsage = 2,          // bad flags or parameter values
  kExitInvalidModel = 3,   // model missing, unreadable, malformed or empty
  kExitNoGl = 4,           // no usable EGL/OpenGL 3.3 driver
  kExitLimit = 5,          // size, samples or triangles beyond a limit
  kExitIo = 6,             // the output file cannot be written
  kExitSomeFailed = 7,     // batch: it ran to the end, but some jobs failed (see the report)
  kExitInterrupted = 130,  // batch: stopped by SIGINT/SIGTERM after the images in flight
};

inline int exitCodeFor(ErrorCode code) {
  switch (code) {
    case ErrorCode::kInvalidArgument: return kExitUsage;
    case ErrorCode::kInvalidModel: return kExitInvalidModel;
    case ErrorCode::kGlUnavailable: return kExitNoGl;
    case ErrorCode::kLimitExceeded:
    case ErrorCode::kTimeout: return kExitLimit;
    case ErrorCode::kNotFound: return kExitUsage;
    case ErrorCode::kIo:
    case ErrorCode::kNoSpace: return kExitIo;
    case ErrorCode::kInternal: return kExitInternal;
  }
  return kExitInternal;
}

}  // namespace atelier::cli
