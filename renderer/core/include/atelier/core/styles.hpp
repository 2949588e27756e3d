#pragma once
// The catalogue of styles (techniques, in code) and presets (data: styles/*.json, embedded at
// build time), and resolution of a style-or-preset name plus overrides into validated params.
#include <map>
#include <string>
#include <vector>

#include "atelier/core/style_params.hpp"

namespace atelier {

struct StyleInfo {
  std::string name;
  std::string title;  // for people: "Cel / toon"
  std::string description;
  std::vector<ParamSpec> params;
};

struct Preset {
  std::string name;
  std::string title;  // for people: "Pencil cross-hatching"
  std::string style;
  std::string description;
  std::map<std::string, ParamInput> params;
};

struct ResolvedStyle {
  std::string style;   // technique name
  std::string preset;  // empty when a style was named directly
  ParamSet params;
};

// Every registered style, in display order.
const std::vector<StyleInfo>& styleCatalogue();
// Every preset, in display order.
const std::vector<Preset>& presetCatalogue();
// The names of every style, then every preset, in display order (what resolveStyle accepts).
std::vector<std::string> styleAndPresetNames();

// Resolves a style or preset name: the preset's values first, then `overrides` on top, all
// validated against the style's schema. Throws Error(kNotFound, field "style") for an unknown
// name (listing the known ones) and Error(kInvalidArgument, field "params.NAME") for an
// invalid parameter.
ResolvedStyle resolveStyle(const std::string& name,
                           const std::map<std::string, ParamInput>& overrides);

// The machine-readable catalogue: {"styles": [...], "presets": [...]} with every parameter's
// name, type, default, range, unit, description and choices. Stable key order.
std::string styleSchemaJson();

}  // namespace atelier
