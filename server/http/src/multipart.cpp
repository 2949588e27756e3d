#include "atelier/http/multipart.hpp"

#include "atelier/http/http_error.hpp"
#include "atelier/http/message.hpp"
#include "atelier/http/utf8.hpp"
#include "field_text.hpp"

namespace atelier::http {

namespace {

[[noreturn]] void malformed(const std::string& why, const std::string& field = "body") {
  throw HttpError(400, "bad_request", "malformed multipart body: " + why, field);
}

// The value of `key` in a header's "; key=value" list (quoted or not), nullopt when absent.
std::optional<std::string> attribute(std::string_view header, std::string_view key) {
  std::size_t pos = header.find(';');
  while (pos != std::string_view::npos) {
    std::string_view rest = trimOws(header.substr(pos + 1));
    const std::size_t eq = rest.find('=');
    if (eq == std::string_view::npos) return std::nullopt;
    const std::string name = lowerAscii(trimOws(rest.substr(0, eq)));
    rest = trimOws(rest.substr(eq + 1));
    std::string value;
    std::size_t consumed = 0;
    if (!rest.empty() && rest[0] == '"') {
      std::size_t i = 1;
      for (; i < rest.size() && rest[i] != '"'; ++i) {
        if (rest[i] == '\\' && i + 1 < rest.size()) ++i;
        value += rest[i];
      }
      if (i >= rest.size()) return std::nullopt;  // unterminated quote
      consumed = i + 1;
    } else {
      consumed = std::min(rest.find(';'), rest.size());
      value = std::string(trimOws(rest.substr(0, consumed)));
    }
    if (name == key) return value;
    const std::size_t next = rest.find(';', consumed);
    if (next == std::string_view::npos) return std::nullopt;
    pos = static_cast<std::size_t>(rest.data() + next - header.data());
  }
  return std::nullopt;
}

}  // namespace

std::optional<std::string> multipartBoundary(std::string_view contentType) {
  const std::string type = lowerAscii(trimOws(contentType.substr(0, contentType.find(';'))));
  if (type != "multipart/form-data") return std::nullopt;
  auto boundary = attribute(contentType, "boundary");
  if (!boundary || boundary->empty() || boundary->size() > 70)
    throw HttpError(400, "bad_request",
                    "multipart/form-data needs a boundary of 1 to 70 characters", "content-type");
  return boundary;
}

std::vector<FormPart> parseMultipart(std::string_view body, const std::string& boundary,
                                     std::size_t maxParts) {
  const std::string delimiter = "--" + boundary;
  std::size_t pos = body.find(delimiter);
  if (pos == std::string_view::npos) malformed("no boundary line");
  pos += delimiter.size();
  std::vector<FormPart> parts;
  for (;;) {
    if (body.substr(pos, 2) == "--") return parts;  // closing delimiter
    if (body.substr(pos, 2) != "\r\n") malformed("a boundary line is not followed by CRLF");
    pos += 2;
    const std::size_t headEnd = body.find("\r\n\r\n", pos);
    if (headEnd == std::string_view::npos || headEnd - pos > 8192)
      malformed("a part's headers do not end");
    FormPart part;
    bool disposition = false;
    for (std::string_view head = body.substr(pos, headEnd - pos); !head.empty();) {
      const std::size_t eol = head.find("\r\n");
      const std::string_view line = head.substr(0, eol);
      head = eol == std::string_view::npos ? "" : head.substr(eol + 2);
      const std::size_t colon = line.find(':');
      if (colon == std::string_view::npos) malformed("a part header has no ':'");
      const std::string name = lowerAscii(trimOws(line.substr(0, colon)));
      const std::string_view value = trimOws(line.substr(colon + 1));
      if (name == "content-disposition") {
        disposition = true;
        part.name = attribute(value, "name").value_or("");
        part.filename = attribute(value, "filename").value_or("");
      } else if (name == "content-type") {
        part.contentType = std::string(value);
      }
    }
    if (!disposition || part.name.empty()) malformed("a part has no Content-Disposition name");
    if (!isValidUtf8(part.name)) malformed("a part's name is not valid UTF-8", "multipart");
    if (!isValidUtf8(part.filename))
      throw HttpError(400, "invalid_utf8",
                      "the filename of part '" + printable(part.name) + "' is not valid UTF-8",
                      "multipart." + printable(part.name));
    const std::size_t contentStart = headEnd + 4;
    const std::size_t next = body.find("\r\n" + delimiter, contentStart);
    if (next == std::string_view::npos) malformed("the body ends inside a part");
    part.content = body.substr(contentStart, next - contentStart);
    if (parts.size() >= maxParts) malformed("more than " + std::to_string(maxParts) + " parts");
    parts.push_back(std::move(part));
    pos = next + 2 + delimiter.size();
  }
}

}  // namespace atelier::http
