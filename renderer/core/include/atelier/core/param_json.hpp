#pragma once
// Conversions between style parameters and JSON (presets, the --params file, the HTTP API).
#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "atelier/core/style_params.hpp"

namespace atelier {

// A JSON scalar or array of numbers as a ParamInput. Throws Error(kInvalidArgument) naming
// `name` for objects, null, or arrays with non-numbers.
ParamInput paramInputFromJson(const std::string& name, const nlohmann::json& value);

// A JSON object {"name": value, ...} as inputs. Throws Error(kInvalidArgument) when it is not
// an object or a value is unusable.
std::map<std::string, ParamInput> paramInputsFromJson(const nlohmann::json& object);

nlohmann::json paramValueToJson(const ParamValue& value);
nlohmann::json paramSpecToJson(const ParamSpec& spec);

}  // namespace atelier
