#pragma once
// Why a model failed to import, in words for the people who made the file: Assimp's own
// messages are written for its developers ("Validation failed: aiScene::mNumMeshes is 0").
#include <string>

namespace atelier {

// A sentence naming what is wrong with the file, from Assimp's error text: empty or cut short,
// a file it references that is missing (named), nothing to draw, faces that name vertices it
// does not have, a kind of file no importer reads; else "it is corrupt, truncated or not in
// the format its name says". Never quotes Assimp's internals.
std::string importFailureReason(const std::string& assimpMessage);

}  // namespace atelier
