#pragma once
// Errors are values with a code and a one-line message. The library throws atelier::Error;
// the CLI maps the code to an exit status and the server maps it to an HTTP status.
#include <stdexcept>
#include <string>

namespace atelier {

enum class ErrorCode {
  kInvalidArgument,  // a parameter is malformed or out of range (usage error)
  kInvalidModel,     // the model file cannot be read, parsed or has nothing to draw
  kGlUnavailable,    // no usable EGL display / OpenGL 3.3 context (missing or broken driver)
  kLimitExceeded,    // a request is larger than the driver or a configured limit allows
  kNotFound,         // a named model or style does not exist
  kTimeout,          // work passed its deadline and was stopped
  kIo,               // a file could not be written
  kNoSpace,          // a file could not be written: the disk (or a quota) is full
  kInternal,         // a bug: GL error, failed invariant
};

// A number as error messages show it ("%g": 8192, 0.25, 1e-06).
std::string numberText(double value);

// Short stable name of a code ("invalid_model", ...), used in messages and JSON.
const char* errorCodeName(ErrorCode code);

class Error : public std::runtime_error {
 public:
  Error(ErrorCode code, const std::string& message, std::string field = {}, std::string detail = {})
      : std::runtime_error(message),
        code_(code),
        field_(std::move(field)),
        detail_(std::move(detail)) {}
  ErrorCode code() const { return code_; }
  // The request field at fault ("width", "params.line_width", ...), empty when none.
  const std::string& field() const { return field_; }
  // Words for developers behind the message, e.g. Assimp's own ("aiScene::mNumMeshes is 0");
  // empty when none. The message never needs it to be understood.
  const std::string& detail() const { return detail_; }

 private:
  ErrorCode code_;
  std::string field_;
  std::string detail_;
};

}  // namespace atelier
