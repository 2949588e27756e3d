#pragma once
// Declaring a style's parameters, GL-free (atelier_core): the helpers, and each technique's
// schema (styles/*_info.cpp), which the catalogue lists and the GL styles take as their info.
#include <initializer_list>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

#include "atelier/core/styles.hpp"

namespace atelier {

ParamSpec numberParam(std::string name, double def, double min, double max, std::string unit,
                      std::string description);
ParamSpec integerParam(std::string name, int def, int min, int max, std::string unit,
                       std::string description);
ParamSpec boolParam(std::string name, bool def, std::string description);
ParamSpec colorParam(std::string name, glm::vec3 def, std::string description);
ParamSpec enumParam(std::string name, std::string def, std::vector<std::string> choices,
                    std::string description);
ParamSpec listParam(std::string name, std::vector<double> def, double min, double max,
                    std::size_t minItems, std::size_t maxItems, std::string description);

// Puts the named parameters in `group`, the `advanced` ones marked so (clients fold them away).
// Throws Error(kInternal) for a name not in `params`: a typo must not leave one ungrouped.
void groupParams(std::vector<ParamSpec>& params, const std::string& group,
                 std::initializer_list<std::string_view> basic,
                 std::initializer_list<std::string_view> advanced = {});

// Sets ParamSpec::activeWhen of each named parameter. Throws Error(kInternal) for a name not
// in `params`.
void activeWhen(std::vector<ParamSpec>& params, std::initializer_list<std::string_view> names,
                const std::vector<std::map<std::string, std::vector<std::string>>>& alternatives);

// ParamSpec::activeWhen in words: "used when line_mode is color", "used when outline is
// facing, or when outline is band, depth or gbuffer and line_mode is color"; "" when always.
std::string activeWhenText(const ParamSpec& spec);

// Declares the common line parameters (line_width, line_min_width, line_color, line_mode,
// line_darken) into `params`; outline_pass.hpp's lineSettings reads them for a frame.
void addLineParams(std::vector<ParamSpec>& params, double width, const std::string& mode,
                   glm::vec3 color);

// The techniques' schemas (styles/<name>_info.cpp).
StyleInfo phongStyleInfo();
StyleInfo celStyleInfo();
StyleInfo pencilStyleInfo();
StyleInfo watercolorStyleInfo();
StyleInfo goochStyleInfo();
StyleInfo pbrStyleInfo();

}  // namespace atelier
