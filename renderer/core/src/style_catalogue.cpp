// The style catalogue (GL-free): the techniques' schemas, presets parsed from the embedded
// styles/*.json, name resolution and the published JSON schema.
#include <algorithm>
#include <cmath>

#include "atelier/core/embedded_files.hpp"
#include "atelier/core/error.hpp"
#include "atelier/core/param_json.hpp"
#include "atelier/core/style_schema.hpp"
#include "atelier/core/styles.hpp"

namespace atelier {

using nlohmann::json;

namespace {

// The technique of that name in the catalogue, or nullptr.
const StyleInfo* findStyleInfo(const std::string& name) {
  for (const StyleInfo& s : styleCatalogue())
    if (s.name == name) return &s;
  return nullptr;
}

}  // namespace

ParamInput paramInputFromJson(const std::string& name, const json& v) {
  if (v.is_boolean()) return v.get<bool>();
  if (v.is_number()) return v.get<double>();
  if (v.is_string()) return v.get<std::string>();
  if (v.is_array()) {
    std::vector<double> out;
    for (const json& item : v) {
      if (!item.is_number())
        throw Error(ErrorCode::kInvalidArgument,
                    "parameter '" + name + "' must be a list of numbers", "params." + name);
      out.push_back(item.get<double>());
    }
    return out;
  }
  throw Error(ErrorCode::kInvalidArgument,
              "parameter '" + name + "' must be a number, boolean, string or list of numbers",
              "params." + name);
}

std::map<std::string, ParamInput> paramInputsFromJson(const json& object) {
  if (!object.is_object())
    throw Error(ErrorCode::kInvalidArgument, "params must be a JSON object {\"name\": value}");
  std::map<std::string, ParamInput> out;
  for (const auto& [k, v] : object.items()) out[k] = paramInputFromJson(k, v);
  return out;
}

json paramValueToJson(const ParamValue& value) {
  return std::visit(
      [](const auto& v) -> json {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, glm::vec3>) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "#%02x%02x%02x", static_cast<int>(std::lround(v.r * 255)),
                        static_cast<int>(std::lround(v.g * 255)),
                        static_cast<int>(std::lround(v.b * 255)));
          return std::string(buf);
        } else {
          return v;
        }
      },
      value);
}

json paramSpecToJson(const ParamSpec& s) {
  json j = {{"name", s.name},
            {"type", paramTypeName(s.type)},
            {"default", paramValueToJson(s.defaultValue)},
            {"description", s.description}};
  if (s.type == ParamType::kNumber || s.type == ParamType::kInteger ||
      s.type == ParamType::kNumberList) {
    j["min"] = s.min;
    j["max"] = s.max;
  }
  if (!s.unit.empty()) j["unit"] = s.unit;
  j["group"] = s.group;
  j["advanced"] = s.advanced;
  if (s.type == ParamType::kEnum) j["choices"] = s.choices;
  if (!s.activeWhen.empty()) j["active_when"] = s.activeWhen;  // [{"line_mode": ["color"]}, ...]
  if (s.type == ParamType::kNumberList) {
    j["min_items"] = s.minItems;
    j["max_items"] = s.maxItems;
  }
  return j;
}

// The techniques, one line each, in display order (their GL side: style_registry.cpp).
const std::vector<StyleInfo>& styleCatalogue() {
  static const std::vector<StyleInfo> catalogue = {phongStyleInfo(),  celStyleInfo(),
                                                   pencilStyleInfo(), watercolorStyleInfo(),
                                                   goochStyleInfo(),  pbrStyleInfo()};
  return catalogue;
}

std::vector<std::string> styleAndPresetNames() {
  std::vector<std::string> names;
  for (const StyleInfo& s : styleCatalogue()) names.push_back(s.name);
  for (const Preset& p : presetCatalogue()) names.push_back(p.name);
  return names;
}

const std::vector<Preset>& presetCatalogue() {
  static const std::vector<Preset> catalogue = [] {
    std::vector<Preset> out;
    for (std::string_view file : presets::names()) {
      const json j = json::parse(presets::find(file));
      Preset p;
      p.name = j.at("name").get<std::string>();
      p.title = j.at("title").get<std::string>();
      p.style = j.at("style").get<std::string>();
      p.description = j.at("description").get<std::string>();
      p.params = paramInputsFromJson(j.value("params", json::object()));
      if (p.name + ".json" != file)
        throw Error(ErrorCode::kInternal,
                    "preset " + std::string(file) + " is named '" + p.name + "'");
      out.push_back(std::move(p));
    }
    // Display order: by style (catalogue order), then name.
    const auto rank = [](const std::string& style) {
      const auto& styles = styleCatalogue();
      for (size_t i = 0; i < styles.size(); ++i)
        if (styles[i].name == style) return i;
      return styles.size();
    };
    std::stable_sort(out.begin(), out.end(), [&](const Preset& a, const Preset& b) {
      return rank(a.style) != rank(b.style) ? rank(a.style) < rank(b.style) : a.name < b.name;
    });
    return out;
  }();
  return catalogue;
}

ResolvedStyle resolveStyle(const std::string& name,
                           const std::map<std::string, ParamInput>& overrides) {
  ResolvedStyle r;
  std::map<std::string, ParamInput> inputs;
  if (findStyleInfo(name)) {
    r.style = name;
  } else {
    for (const Preset& p : presetCatalogue())
      if (p.name == name) {
        r.style = p.style;
        r.preset = p.name;
        inputs = p.params;
      }
  }
  const StyleInfo* style = findStyleInfo(r.style);
  if (!style) {
    std::string known;
    for (const std::string& n : styleAndPresetNames()) known += (known.empty() ? "" : ", ") + n;
    throw Error(ErrorCode::kNotFound, "unknown style '" + name + "' (available: " + known + ")",
                "style");
  }
  for (const auto& [k, v] : overrides) inputs[k] = v;
  r.params = validateParams(r.style, style->params, inputs);
  return r;
}

std::string styleSchemaJson() {
  json styles = json::array();
  for (const StyleInfo& s : styleCatalogue()) {
    json params = json::array();
    for (const ParamSpec& p : s.params) params.push_back(paramSpecToJson(p));
    styles.push_back(
        {{"name", s.name}, {"title", s.title}, {"description", s.description}, {"params", params}});
  }
  json presets = json::array();
  for (const Preset& p : presetCatalogue()) {
    json values = json::object();
    const ResolvedStyle r = resolveStyle(p.name, {});
    for (const auto& [k, v] : p.params) values[k] = paramValueToJson(r.params.values.at(k));
    presets.push_back({{"name", p.name},
                       {"title", p.title},
                       {"style", p.style},
                       {"description", p.description},
                       {"params", values}});
  }
  return json{{"version", 1}, {"styles", styles}, {"presets", presets}}.dump(2);
}

}  // namespace atelier
