#pragma once
// Conditional requests and content negotiation (RFC 9110 sections 13.1.2 and 12.5.1), as
// the image routes use them.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace atelier::http {

// Whether an If-None-Match field value matches `etag` (a strong tag, quoted): "*", or any tag
// in its comma-separated list by weak comparison (W/"x" matches "x"). An absent or malformed
// field matches nothing.
bool ifNoneMatch(const std::optional<std::string>& field, const std::string& etag);

// The media type of `offered` (in order of preference on ties) that an Accept field value
// ranks highest: by q, then by how specific the range that gave it is (type/subtype over
// type/* over */*). Types it gives q=0, or does not cover, are not chosen. Without the field
// (or with nothing acceptable) the first offered. `offered` must not be empty.
std::string negotiateMediaType(const std::optional<std::string>& accept,
                               const std::vector<std::string>& offered);

}  // namespace atelier::http
