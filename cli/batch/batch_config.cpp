#include "batch_config.hpp"

#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "atelier/core/error.hpp"

namespace atelier::cli {

namespace {

[[noreturn]] void bad(const std::string& file, const std::string& why) {
  throw Error(ErrorCode::kInvalidArgument, "--config " + file + ": " + why, "config");
}

std::vector<CLI::ConfigItem> jsonItems(const std::string& file, const std::string& text) {
  const nlohmann::json doc = nlohmann::json::parse(text, nullptr, false);
  if (doc.is_discarded() || !doc.is_object()) bad(file, "not valid JSON (an object of flags)");
  std::vector<CLI::ConfigItem> items;
  for (const auto& entry : doc.items()) {
    const std::string& key = entry.key();
    const nlohmann::json& value = entry.value();
    CLI::ConfigItem item;
    item.name = key;
    const auto add = [&](const nlohmann::json& v) {
      if (v.is_string())
        item.inputs.push_back(v.get<std::string>());
      else if (v.is_boolean() || v.is_number())
        item.inputs.push_back(v.dump());
      else
        bad(file, "\"" + key + "\" must be a string, number, boolean or a list of them");
    };
    if (value.is_array())
      for (const nlohmann::json& v : value) add(v);
    else
      add(value);
    items.push_back(std::move(item));
  }
  return items;
}

}  // namespace

void applyConfigFile(CLI::App& cmd, const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) bad(file, "cannot be read");
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  if (text.size() > (std::size_t{1} << 20)) bad(file, "is larger than 1 MiB");
  const auto first = text.find_first_not_of(" \t\r\n");
  std::vector<CLI::ConfigItem> items;
  if (first != std::string::npos && text[first] == '{') {
    items = jsonItems(file, text);
  } else {
    std::istringstream toml(text);
    try {
      items = CLI::ConfigTOML().from_config(toml);
    } catch (const CLI::Error& e) {
      bad(file, e.what());
    }
  }
  for (const CLI::ConfigItem& item : items) {
    // TOML sections give parents: top level or [batch] (the command's own) only.
    if (item.name == "++" || item.name == "--") continue;  // CLI11's section markers
    if (!item.parents.empty() && item.parents != std::vector<std::string>{cmd.get_name()})
      bad(file, "unknown section '" + item.fullname() + "'");
    CLI::Option* opt = nullptr;
    for (const std::string& name : {"--" + item.name, item.name}) {
      try {
        opt = cmd.get_option(name);
        break;
      } catch (const CLI::OptionNotFound&) {
      }
    }
    if (!opt || item.name == "config") bad(file, "unknown flag '" + item.name + "'");
    if (opt->count() > 0) continue;  // given on the command line: it wins
    try {
      for (const std::string& value : item.inputs) opt->add_result(value);
      opt->run_callback();
    } catch (const CLI::Error& e) {
      bad(file, item.name + ": " + e.what());
    }
  }
}

}  // namespace atelier::cli
