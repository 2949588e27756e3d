#pragma once
// Between a fuzz target and replay_isolated_main.cpp: the part of an input that runs
// uninstrumented third-party code (Debian's Assimp) is handed to runIsolated, which the forking
// replay defines; there it runs in a child confined like the import worker's child, so that a
// crash inside it is reported instead of ending the replay. Under libFuzzer it is undefined
// (null) and the target runs the body itself.
#include <filesystem>
#include <functional>

namespace atelier::fuzz {

[[gnu::weak]] void runIsolated(const std::filesystem::path& readRoot,
                               const std::function<void()>& body);

}  // namespace atelier::fuzz
