#pragma once
// An HTTP-level failure: what a handler or a parser throws to answer with a JSON error.
#include <stdexcept>
#include <string>

namespace atelier::http {

class HttpError : public std::runtime_error {
 public:
  // `code` is the stable machine name ("invalid_utf8", "too_large", ...), `field` the request
  // field at fault ("path", "query.model", "header.user-agent", ...) or empty.
  HttpError(int status, std::string code, const std::string& message, std::string field = {})
      : std::runtime_error(message),
        status_(status),
        code_(std::move(code)),
        field_(std::move(field)) {}
  int status() const { return status_; }
  const std::string& code() const { return code_; }
  const std::string& field() const { return field_; }

 private:
  int status_;
  std::string code_;
  std::string field_;
};

}  // namespace atelier::http
