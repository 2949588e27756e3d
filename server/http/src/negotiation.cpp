#include "atelier/http/negotiation.hpp"

#include <cstdlib>

#include "field_text.hpp"

namespace atelier::http {

namespace {

// Splits on commas outside quoted strings.
std::vector<std::string_view> listItems(std::string_view field) {
  std::vector<std::string_view> items;
  bool quoted = false;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= field.size(); ++i) {
    if (i < field.size() && field[i] == '"') quoted = !quoted;
    if (i == field.size() || (field[i] == ',' && !quoted)) {
      const std::string_view item = trimOws(field.substr(start, i - start));
      if (!item.empty()) items.push_back(item);
      start = i + 1;
    }
  }
  return items;
}

// The q of one Accept item's parameters (1 when absent, 0 when unreadable or out of range).
double qualityOf(std::string_view params) {
  std::size_t at = 0;
  while ((at = params.find(';', at)) != std::string_view::npos) {
    std::string_view param = trimOws(params.substr(at + 1, params.find(';', at + 1) - at - 1));
    ++at;
    if (param.size() >= 2 && (param[0] == 'q' || param[0] == 'Q') && param[1] == '=') {
      const std::string value(trimOws(param.substr(2)));
      char* end = nullptr;
      const double q = std::strtod(value.c_str(), &end);
      if (end == value.c_str() || *end != '\0' || !(q >= 0 && q <= 1)) return 0;
      return q;
    }
  }
  return 1;
}

}  // namespace

bool ifNoneMatch(const std::optional<std::string>& field, const std::string& etag) {
  if (!field) return false;
  const std::string_view value = trimOws(*field);
  if (value == "*") return true;
  for (std::string_view tag : listItems(value)) {
    if (tag.size() > 2 && tag[0] == 'W' && tag[1] == '/') tag.remove_prefix(2);
    if (tag == etag) return true;
  }
  return false;
}

std::string negotiateMediaType(const std::optional<std::string>& accept,
                               const std::vector<std::string>& offered) {
  if (!accept || trimOws(*accept).empty()) return offered.front();
  std::string best = offered.front();
  double bestQ = 0;
  int bestSpecificity = -1;
  for (const std::string& type : offered) {
    const std::string_view major = std::string_view(type).substr(0, type.find('/'));
    // The most specific range that covers this type gives its q (RFC 9110 12.5.1).
    double q = 0;
    int specificity = -1;
    for (const std::string_view item : listItems(*accept)) {
      const std::size_t semicolon = item.find(';');
      const std::string_view range = trimOws(item.substr(0, semicolon));
      int s = -1;
      if (range == type)
        s = 2;
      else if (range.size() == major.size() + 2 && range.substr(0, major.size()) == major &&
               range.substr(major.size()) == "/*")
        s = 1;
      else if (range == "*/*")
        s = 0;
      if (s <= specificity) continue;
      specificity = s;
      q = semicolon == std::string_view::npos ? 1 : qualityOf(item.substr(semicolon));
    }
    if (q > bestQ || (q == bestQ && q > 0 && specificity > bestSpecificity)) {
      best = type;
      bestQ = q;
      bestSpecificity = specificity;
    }
  }
  return bestQ > 0 ? best : offered.front();
}

}  // namespace atelier::http
