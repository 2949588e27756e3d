#pragma once
// multipart/form-data bodies (RFC 7578), as browsers and curl -F send uploads.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace atelier::http {

struct FormPart {
  std::string name;      // the form field, valid UTF-8
  std::string filename;  // valid UTF-8, empty when the part is not a file
  std::string contentType;
  std::string_view content;  // points into the body passed to parseMultipart
};

// The boundary of a "multipart/form-data; boundary=..." content type, nullopt for any other
// type. Throws HttpError(400) for a multipart type without a usable boundary.
std::optional<std::string> multipartBoundary(std::string_view contentType);

// Splits `body` into its parts (at most `maxParts`). Throws HttpError(400, field "body" or
// "multipart.NAME") for a missing boundary line, a part without Content-Disposition or its
// name, an unterminated body, too many parts, or a name or filename that is not UTF-8.
std::vector<FormPart> parseMultipart(std::string_view body, const std::string& boundary,
                                     std::size_t maxParts = 16);

}  // namespace atelier::http
