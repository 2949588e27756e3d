#include "style_schema.hpp"

namespace atelier {

ParamSpec numberParam(std::string name, double def, double min, double max, std::string unit,
                      std::string description) {
  ParamSpec s{std::move(name), ParamType::kNumber,     def, min, max,
              std::move(unit), std::move(description), {},  0,   0};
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
  return {std::move(name), ParamType::kBoolean, def, 0, 1, "", std::move(description), {}, 0, 0};
}

ParamSpec colorParam(std::string name, glm::vec3 def, std::string description) {
  return {std::move(name), ParamType::kColor, def, 0, 1, "", std::move(description), {}, 0, 0};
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
          0};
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
          maxItems};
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
}

}  // namespace atelier
