#include "atelier/core/style_params.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "atelier/core/colour.hpp"
#include "atelier/core/error.hpp"

namespace atelier {

namespace {

[[noreturn]] void invalid(const std::string& style, const ParamSpec& spec,
                          const std::string& what) {
  throw Error(ErrorCode::kInvalidArgument,
              "style '" + style + "' parameter '" + spec.name + "' " + what, "params." + spec.name);
}

std::string rangeText(const ParamSpec& s) {
  return "[" + numberText(s.min) + ", " + numberText(s.max) + "]" +
         (s.unit.empty() ? "" : " " + s.unit);
}

bool parseDouble(const std::string& text, double& out) {
  char* end = nullptr;
  out = std::strtod(text.c_str(), &end);
  return !text.empty() && end && *end == '\0' && std::isfinite(out);
}

double checkedNumber(const std::string& style, const ParamSpec& spec, const ParamInput& in) {
  double v = 0;
  if (const double* d = std::get_if<double>(&in)) {
    v = *d;
  } else if (const std::string* s = std::get_if<std::string>(&in); !(s && parseDouble(*s, v))) {
    invalid(style, spec, "must be a number in " + rangeText(spec));
  }
  if (!std::isfinite(v) || v < spec.min || v > spec.max)
    invalid(style, spec, "must be in " + rangeText(spec) + ", got " + numberText(v));
  if (spec.type == ParamType::kInteger && v != std::floor(v))
    invalid(style, spec, "must be an integer in " + rangeText(spec) + ", got " + numberText(v));
  return v;
}

ParamValue convert(const std::string& style, const ParamSpec& spec, const ParamInput& in) {
  switch (spec.type) {
    case ParamType::kNumber:
    case ParamType::kInteger: return checkedNumber(style, spec, in);
    case ParamType::kBoolean: {
      if (const bool* b = std::get_if<bool>(&in)) return *b;
      if (const std::string* s = std::get_if<std::string>(&in)) {
        if (*s == "true" || *s == "1" || *s == "on" || *s == "yes") return true;
        if (*s == "false" || *s == "0" || *s == "off" || *s == "no") return false;
      }
      invalid(style, spec, "must be true or false");
    }
    case ParamType::kColor: {
      const std::string* s = std::get_if<std::string>(&in);
      if (s)
        if (const std::optional<glm::vec3> colour = parseHexColour(*s)) return *colour;
      invalid(style, spec, "must be a colour '#rrggbb'");
    }
    case ParamType::kEnum: {
      const std::string* s = std::get_if<std::string>(&in);
      if (s)
        for (const std::string& c : spec.choices)
          if (c == *s) return c;
      std::string list;
      for (const std::string& c : spec.choices) list += (list.empty() ? "" : ", ") + c;
      invalid(style, spec, "must be one of: " + list);
    }
    case ParamType::kNumberList: {
      std::vector<double> values;
      if (const auto* v = std::get_if<std::vector<double>>(&in)) {
        values = *v;
      } else if (const std::string* s = std::get_if<std::string>(&in)) {
        // "" is the empty list: how a query (p.band_edges=) or a link writes [].
        size_t pos = 0;
        while (!s->empty() && pos <= s->size()) {
          const size_t comma = s->find(',', pos);
          const std::string item =
              s->substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
          double d = 0;
          if (!parseDouble(item, d)) invalid(style, spec, "must be a list of numbers like 0.2,0.5");
          values.push_back(d);
          if (comma == std::string::npos) break;
          pos = comma + 1;
        }
      } else if (const double* d = std::get_if<double>(&in)) {
        values = {*d};
      } else {
        invalid(style, spec, "must be a list of numbers");
      }
      if (values.size() < spec.minItems || values.size() > spec.maxItems)
        invalid(style, spec,
                "must have " + std::to_string(spec.minItems) + " to " +
                    std::to_string(spec.maxItems) + " numbers, got " +
                    std::to_string(values.size()));
      for (double d : values)
        if (!std::isfinite(d) || d < spec.min || d > spec.max)
          invalid(style, spec, "items must be in " + rangeText(spec) + ", got " + numberText(d));
      return values;
    }
  }
  invalid(style, spec, "has an unknown type");
}

template <typename T>
const T& get(const std::map<std::string, ParamValue>& values, const std::string& name) {
  const auto it = values.find(name);
  if (it == values.end() || !std::holds_alternative<T>(it->second))
    throw Error(ErrorCode::kInternal, "style parameter '" + name + "' missing or of another type");
  return std::get<T>(it->second);
}

}  // namespace

const char* paramTypeName(ParamType type) {
  switch (type) {
    case ParamType::kNumber: return "number";
    case ParamType::kInteger: return "integer";
    case ParamType::kBoolean: return "boolean";
    case ParamType::kColor: return "color";
    case ParamType::kEnum: return "enum";
    case ParamType::kNumberList: return "number_list";
  }
  return "number";
}

double ParamSet::number(const std::string& name) const {
  return get<double>(values, name);
}
int ParamSet::integer(const std::string& name) const {
  return static_cast<int>(get<double>(values, name));
}
bool ParamSet::boolean(const std::string& name) const {
  return get<bool>(values, name);
}
glm::vec3 ParamSet::color(const std::string& name) const {
  return get<glm::vec3>(values, name);
}
const std::string& ParamSet::choice(const std::string& name) const {
  return get<std::string>(values, name);
}
const std::vector<double>& ParamSet::list(const std::string& name) const {
  return get<std::vector<double>>(values, name);
}

ParamSet validateParams(const std::string& styleName, const std::vector<ParamSpec>& specs,
                        const std::map<std::string, ParamInput>& inputs) {
  ParamSet set;
  for (const auto& [name, input] : inputs) {
    const ParamSpec* spec = nullptr;
    for (const ParamSpec& s : specs)
      if (s.name == name) spec = &s;
    if (!spec) {
      std::string known;
      for (const ParamSpec& s : specs) known += (known.empty() ? "" : ", ") + s.name;
      throw Error(ErrorCode::kInvalidArgument,
                  std::string("style '")
                      .append(styleName)
                      .append("' has no parameter '")
                      .append(name)
                      .append("' (it has: ")
                      .append(known)
                      .append(")"),
                  "params." + name);
    }
    set.values[name] = convert(styleName, *spec, input);
  }
  for (const ParamSpec& s : specs)
    if (!set.values.count(s.name)) set.values[s.name] = s.defaultValue;
  return set;
}

}  // namespace atelier
