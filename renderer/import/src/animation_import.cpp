#include "animation_import.hpp"

#include <algorithm>
#include <cmath>
#include <set>

namespace atelier {

namespace {

// Assimp: "ticks per second, 0 if not specified in the imported file"; its own default is 25.
constexpr double kDefaultTicksPerSecond = 25.0;

AnimationClip clipOf(const aiAnimation& a, std::vector<std::string>* warnings) {
  AnimationClip c;
  c.name = printableName(a.mName.C_Str());
  const double tps = a.mTicksPerSecond > 0 ? a.mTicksPerSecond : kDefaultTicksPerSecond;
  const double seconds = a.mDuration / tps;
  if (!std::isfinite(seconds) || seconds < 0) {
    warnings->push_back("animation '" + c.name + "' has no usable length: listed as 0 s");
  } else {
    c.durationSeconds = std::min(seconds, kMaxClipSeconds);
  }
  for (unsigned i = 0; a.mChannels && i < a.mNumChannels; ++i)
    if (const aiNodeAnim* n = a.mChannels[i]) {
      ++c.channels;
      c.keys += std::uint64_t{n->mNumPositionKeys} + n->mNumRotationKeys + n->mNumScalingKeys;
    }
  for (unsigned i = 0; a.mMeshChannels && i < a.mNumMeshChannels; ++i)
    if (const aiMeshAnim* m = a.mMeshChannels[i]) {
      ++c.channels;
      c.keys += m->mNumKeys;
    }
  for (unsigned i = 0; a.mMorphMeshChannels && i < a.mNumMorphMeshChannels; ++i)
    if (const aiMeshMorphAnim* m = a.mMorphMeshChannels[i]) {
      ++c.morphChannels;
      c.keys += m->mNumKeys;
    }
  return c;
}

}  // namespace

AnimationSummary summarizeAnimations(const aiScene& ai, std::vector<std::string>* warnings) {
  AnimationSummary s;
  for (unsigned i = 0; ai.mAnimations && i < ai.mNumAnimations; ++i) {
    if (!ai.mAnimations[i]) continue;
    if (s.clips.size() == kMaxListedClips) {
      ++s.unlistedClips;
      continue;
    }
    s.clips.push_back(clipOf(*ai.mAnimations[i], warnings));
  }
  if (s.unlistedClips)
    warnings->push_back(std::to_string(s.unlistedClips) + " animations past the first " +
                        std::to_string(kMaxListedClips) + " are counted, not listed");
  std::set<std::string> joints;
  for (unsigned i = 0; ai.mMeshes && i < ai.mNumMeshes; ++i) {
    const aiMesh* m = ai.mMeshes[i];
    if (!m) continue;
    s.morphTargets += m->mNumAnimMeshes;
    if (m->mNumBones == 0 || !m->mBones) continue;
    ++s.skinnedMeshes;
    for (unsigned b = 0; b < m->mNumBones; ++b)
      if (m->mBones[b]) joints.insert(m->mBones[b]->mName.C_Str());
  }
  s.joints = joints.size();
  return s;
}

}  // namespace atelier
