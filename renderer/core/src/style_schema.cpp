#include "atelier/core/style_schema.hpp"

#include <algorithm>

#include "atelier/core/error.hpp"

namespace atelier {

ParamSpec numberParam(std::string name, double def, double min, double max, std::string unit,
                      std::string description) {
  ParamSpec s{std::move(name),
              ParamType::kNumber,
              def,
              min,
              max,
              std::move(unit),
              std::move(description),
              {},
              0,
              0,
              "",
              false,
              {}};
  return s;
}

ParamSpec integerParam(std::string name, int def, int min, int max, std::string unit,
                       std::string description) {
  ParamSpec s =
      numberParam(std::move(name), def, min, max, std::move(unit), std::move(description));
  s.type = ParamType::kInteger;
  return s;
}

ParamSpec boolParam(std::string name, bool def, std::string description) {
  return {std::move(name),
          ParamType::kBoolean,
          def,
          0,
          1,
          "",
          std::move(description),
          {},
          0,
          0,
          "",
          false,
          {}};
}

ParamSpec colorParam(std::string name, glm::vec3 def, std::string description) {
  return {std::move(name),
          ParamType::kColor,
          def,
          0,
          1,
          "",
          std::move(description),
          {},
          0,
          0,
          "",
          false,
          {}};
}

ParamSpec enumParam(std::string name, std::string def, std::vector<std::string> choices,
                    std::string description) {
  return {std::move(name),
          ParamType::kEnum,
          std::move(def),
          0,
          0,
          "",
          std::move(description),
          std::move(choices),
          0,
          0,
          "",
          false,
          {}};
}

ParamSpec listParam(std::string name, std::vector<double> def, double min, double max,
                    std::size_t minItems, std::size_t maxItems, std::string description) {
  return {std::move(name),
          ParamType::kNumberList,
          std::move(def),
          min,
          max,
          "",
          std::move(description),
          {},
          minItems,
          maxItems,
          "",
          false,
          {}};
}

namespace {

// The parameter called `name`; Error(kInternal) naming `caller` when there is none: a typo in a
// schema must fail at once, not leave a parameter ungrouped or always active.
ParamSpec& paramNamed(std::vector<ParamSpec>& params, std::string_view name, const char* caller) {
  const auto it = std::find_if(params.begin(), params.end(),
                               [&](const ParamSpec& p) { return p.name == name; });
  if (it == params.end())
    throw Error(ErrorCode::kInternal,
                std::string(caller) + ": no parameter '" + std::string(name) + "'");
  return *it;
}

}  // namespace

void groupParams(std::vector<ParamSpec>& params, const std::string& group,
                 std::initializer_list<std::string_view> basic,
                 std::initializer_list<std::string_view> advanced) {
  const auto set = [&](std::string_view name, bool isAdvanced) {
    ParamSpec& p = paramNamed(params, name, "groupParams");
    p.group = group;
    p.advanced = isAdvanced;
  };
  for (std::string_view name : basic) set(name, false);
  for (std::string_view name : advanced) set(name, true);
}

void activeWhen(std::vector<ParamSpec>& params, std::initializer_list<std::string_view> names,
                const std::vector<std::map<std::string, std::vector<std::string>>>& alternatives) {
  for (std::string_view name : names)
    paramNamed(params, name, "activeWhen").activeWhen = alternatives;
}

std::string activeWhenText(const ParamSpec& spec) {
  std::string text;
  for (const auto& alternative : spec.activeWhen) {
    text += text.empty() ? "used when " : ", or when ";
    bool first = true;
    for (const auto& [param, values] : alternative) {
      if (!first) text += " and ";
      first = false;
      text += param + " is ";
      for (std::size_t i = 0; i < values.size(); ++i)
        text += (i == 0 ? "" : i + 1 == values.size() ? " or " : ", ") + values[i];
    }
  }
  return text;
}

void addLineParams(std::vector<ParamSpec>& params, double width, const std::string& mode,
                   glm::vec3 color) {
  params.push_back(numberParam(
      "line_width", width, 0, 24, "px",
      "Line width in pixels at a 1080-pixel-high image; scales with the output height"));
  params.push_back(numberParam("line_min_width", 1.0, 0.5, 8, "px",
                               "Lines are never thinner than this, however small the image"));
  params.push_back(
      enumParam("line_mode", mode, {"color", "darker"},
                "color: lines in line_color; darker: a darker shade of the region they border"));
  params.push_back(colorParam("line_color", color, "Line colour (line_mode color)"));
  params.push_back(
      numberParam("line_darken", 0.35, 0, 1, "",
                  "Brightness of the darker shade relative to the region (line_mode darker)"));
  params.push_back(numberParam("line_crease_weight", 0.6, 0.1, 1, "",
                               "Width of creases and material boundaries, relative to the "
                               "silhouette's"));
  params.push_back(numberParam("line_depth_weight", 0.7, 0.1, 1, "",
                               "Width of contours over nearby surfaces (small depth steps), "
                               "relative to the outer silhouette's"));
  params.push_back(numberParam("line_taper", 0, 0, 1, "",
                               "How much lines thin toward their ends, over four line widths "
                               "(0 = full width to the end; 1 = down to line_min_width)"));
  activeWhen(params, {"line_color"}, {{{"line_mode", {"color"}}}});
  activeWhen(params, {"line_darken"}, {{{"line_mode", {"darker"}}}});
  groupParams(
      params, "Lines", {"line_width", "line_mode", "line_color"},
      {"line_min_width", "line_darken", "line_crease_weight", "line_depth_weight", "line_taper"});
}

}  // namespace atelier
