#pragma once
// The animation summary of an Assimp scene: its clips (aiAnimation), skins (aiMesh bones) and
// morph targets (aiAnimMesh), bounded and with printable names.
#include <string>
#include <vector>

#include <assimp/scene.h>

#include "atelier/core/animation_summary.hpp"

namespace atelier {

// What `ai` holds for motion. A clip whose length is not a finite, non-negative number of
// seconds is listed as 0 s with a line in `warnings`; clips past kMaxListedClips are counted in
// unlistedClips (and warned of); names are printableName's.
AnimationSummary summarizeAnimations(const aiScene& ai, std::vector<std::string>* warnings);

}  // namespace atelier
