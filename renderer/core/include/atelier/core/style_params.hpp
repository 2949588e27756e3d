#pragma once
// Style parameters: the schema a style declares, the raw values a caller supplies, and the
// validated set a style renders with.
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include <glm/glm.hpp>

namespace atelier {

enum class ParamType { kNumber, kInteger, kBoolean, kColor, kEnum, kNumberList };

// Name of a type as published in the schema: "number", "integer", "boolean", "color", "enum",
// "number_list".
const char* paramTypeName(ParamType type);

// A value as a caller gives it, before validation: JSON scalars and arrays, or CLI text.
using ParamInput = std::variant<double, bool, std::string, std::vector<double>>;

// A validated value: numbers and integers are double, colours linear-free sRGB 0-1 triples,
// enums their choice string.
using ParamValue = std::variant<double, bool, glm::vec3, std::string, std::vector<double>>;

struct ParamSpec {
  std::string name;
  ParamType type = ParamType::kNumber;
  ParamValue defaultValue;
  double min = 0, max = 1;  // numbers, integers, list elements
  std::string unit;         // "px", "deg", "", ...
  std::string description;
  std::vector<std::string> choices;        // enums
  std::size_t minItems = 0, maxItems = 0;  // lists
  std::string group;      // what it acts on, for people: "Bands", "Lines", "Paper", ...
  bool advanced = false;  // fine-tuning most users leave alone (clients fold these away)
  // When the parameter has an effect: empty = always; else when any one alternative holds,
  // an alternative being enum parameters of the same style each at one of the listed choices
  // (line_color: line_mode is color). A value is accepted either way; clients grey it out.
  std::vector<std::map<std::string, std::vector<std::string>>> activeWhen;
};

// Validated parameters of one style: every declared parameter has a value.
class ParamSet {
 public:
  double number(const std::string& name) const;
  int integer(const std::string& name) const;
  bool boolean(const std::string& name) const;
  glm::vec3 color(const std::string& name) const;
  const std::string& choice(const std::string& name) const;
  const std::vector<double>& list(const std::string& name) const;

  std::map<std::string, ParamValue> values;
};

// Validates `inputs` against `specs`, filling defaults. Text inputs (from the CLI) are parsed by
// type: numbers, "true/false", "#rrggbb", a choice, "a,b,c". Throws Error(kInvalidArgument)
// naming the parameter and what it accepts (range, choices, item count); unknown names are
// errors too, listing the known ones.
ParamSet validateParams(const std::string& styleName, const std::vector<ParamSpec>& specs,
                        const std::map<std::string, ParamInput>& inputs);

}  // namespace atelier
