#pragma once
// What a model's file holds for motion, as its importer reports it: the clips (their names,
// lengths and channels), skins and morph targets. Renders show the rest pose; the summary is
// listed by `atelier info` and the model descriptions so a pipeline knows what a file carries.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace atelier {

struct AnimationClip {
  std::string name;                 // printable (printableName); empty when the file names none
  double durationSeconds = 0;       // finite, 0 to kMaxClipSeconds
  std::uint64_t channels = 0;       // node channels (translation, rotation, scale of one node)
  std::uint64_t morphChannels = 0;  // morph-target weight channels
  std::uint64_t keys = 0;           // keyframes over all of the clip's channels
};

struct AnimationSummary {
  std::vector<AnimationClip> clips;  // at most kMaxListedClips, in the file's order
  std::uint64_t unlistedClips = 0;   // clips past kMaxListedClips (counted, not listed)
  std::uint64_t skinnedMeshes = 0;   // meshes with joints (bones)
  std::uint64_t joints = 0;          // distinct joints over every skin
  std::uint64_t morphTargets = 0;    // over every mesh
  bool empty() const { return clips.empty() && !unlistedClips && !skinnedMeshes && !morphTargets; }
};

inline constexpr std::size_t kMaxListedClips = 1024;
inline constexpr std::size_t kMaxClipNameBytes = 256;
inline constexpr double kMaxClipSeconds = 1e7;  // ~4 months: longer is a broken file's number

// `name` cut to kMaxClipNameBytes with every control character (C0, DEL, and C1 as UTF-8)
// replaced by '?': a name from a file never reaches a terminal as an escape sequence.
std::string printableName(const std::string& name, std::size_t maxBytes = kMaxClipNameBytes);

// True when printableName(name, maxBytes) == name.
bool isPrintableName(const std::string& name, std::size_t maxBytes = kMaxClipNameBytes);

}  // namespace atelier
