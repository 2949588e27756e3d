// `atelier styles [--json]`: the styles (techniques), their parameters, and the presets.
#include <algorithm>
#include <cstdio>
#include <memory>

#include <nlohmann/json.hpp>

#include "atelier/core/param_json.hpp"
#include "atelier/core/style_schema.hpp"
#include "atelier/core/styles.hpp"
#include "commands.hpp"
#include "exit_codes.hpp"

namespace atelier::cli {

namespace {

std::string describe(const ParamSpec& s) {
  std::string text = paramValueToJson(s.defaultValue).dump();
  if (s.type == ParamType::kNumber || s.type == ParamType::kInteger)
    text += " in [" + nlohmann::json(s.min).dump() + ", " + nlohmann::json(s.max).dump() + "]" +
            (s.unit.empty() ? "" : " " + s.unit);
  if (s.type == ParamType::kEnum) {
    text += " of";
    for (const std::string& c : s.choices) text += " " + c;
  }
  if (s.type == ParamType::kNumberList)
    text += ", " + std::to_string(s.minItems) + "-" + std::to_string(s.maxItems) + " numbers";
  return text;
}

int run(bool json) {
  if (json) {
    std::puts(styleSchemaJson().c_str());
    return kExitOk;
  }
  std::puts("Styles (atelier render --style NAME --param key=value):");
  for (const StyleInfo& s : styleCatalogue()) {
    std::printf("\n  %s: %s\n    %s\n", s.name.c_str(), s.title.c_str(), s.description.c_str());
    // By group, in the order the groups first appear; the advanced ones are marked.
    std::vector<std::string> groups;
    for (const ParamSpec& p : s.params)
      if (std::find(groups.begin(), groups.end(), p.group) == groups.end())
        groups.push_back(p.group);
    for (const std::string& group : groups) {
      std::printf("    %s:\n", group.c_str());
      for (const ParamSpec& p : s.params)
        if (p.group == group) {
          std::printf("      %-18s %-8s %s%s\n        %s\n", p.name.c_str(), paramTypeName(p.type),
                      describe(p).c_str(), p.advanced ? " (advanced)" : "", p.description.c_str());
          if (!p.activeWhen.empty()) std::printf("        (%s)\n", activeWhenText(p).c_str());
        }
    }
  }
  std::puts("\nPresets (atelier render --style PRESET):");
  for (const Preset& p : presetCatalogue())
    std::printf("  %-20s %s (%s)\n    %s\n", p.name.c_str(), p.title.c_str(), p.style.c_str(),
                p.description.c_str());
  return kExitOk;
}

}  // namespace

Run addStylesCommand(CLI::App& app) {
  auto json = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand("styles", "List the styles, their parameters and the presets");
  cmd->add_flag("--json", *json,
                "The full machine-readable schema (the server publishes the same)");
  return [json] { return run(*json); };
}

}  // namespace atelier::cli
