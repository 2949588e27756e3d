// The pbr style's name, description and parameter schema (GL-free: atelier_core).
#include "atelier/core/style_schema.hpp"

namespace atelier {

StyleInfo pbrStyleInfo() {
  StyleInfo info{"pbr",
                 "Physically based",
                 "Cook-Torrance (GGX, Smith-GGX, Schlick) lit by an environment and the key light, "
                 "tone mapped: the reference every other style is compared against",
                 {}};
  auto& p = info.params;
  p.push_back(enumParam("environment", "studio", {"studio", "white"},
                        "Image-based lighting when the job names no environment file: a "
                        "neutral studio (soft boxes in a grey room) or a uniform white"));
  p.push_back(
      numberParam("environment_intensity", 0.5, 0, 16, "", "Multiplies the environment's light"));
  p.push_back(numberParam("exposure", -0.5, -8, 8, "EV",
                          "Exposure in stops before tone mapping (the key light and the "
                          "environment together: -0.5 keeps white surfaces off white)"));
  p.push_back(enumParam("tone_mapping", "neutral", {"neutral", "aces", "none"},
                        "Khronos PBR Neutral (keeps base colours), ACES filmic, or none (clip)"));
  p.push_back(boolParam("ground_shadow", false,
                        "A soft contact shadow of the model's footprint on the ground below it"));
  p.push_back(numberParam("shadow_strength", 0.45, 0, 1, "", "Darkness of the ground shadow"));
  groupParams(p, "Lighting", {"environment", "environment_intensity", "exposure"},
              {"tone_mapping"});
  groupParams(p, "Ground", {"ground_shadow"}, {"shadow_strength"});
  return info;
}

}  // namespace atelier
