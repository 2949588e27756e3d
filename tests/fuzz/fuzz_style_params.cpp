// Parameter validation: any JSON object of overrides against every style and preset.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "atelier/core/error.hpp"
#include "atelier/core/param_json.hpp"
#include "atelier/core/styles.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  static const std::vector<std::string> names = atelier::styleAndPresetNames();
  const std::string& name = names[data[0] % names.size()];
  const nlohmann::json params = nlohmann::json::parse(data + 1, data + size, nullptr, false);
  if (params.is_discarded()) return 0;
  try {
    (void)atelier::resolveStyle(name, atelier::paramInputsFromJson(params));
  } catch (const atelier::Error&) {
  }
  return 0;
}
