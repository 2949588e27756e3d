#pragma once
// Assimp's material properties -> Atelier's one metallic-roughness Material. Every format's
// terms (glTF metallic-roughness or specular-glossiness, OBJ/FBX/COLLADA Phong) are mapped here,
// in one place.
#include <functional>
#include <string>

#include "atelier/core/scene.hpp"

struct aiMaterial;

namespace atelier {

// Loads (once) the texture a material names and returns its index in Scene::textures, or -1
// (the loader records why). `srgb`: colour data (base colour, emissive) or linear data.
using TextureLoader = std::function<int(const std::string& reference, bool srgb)>;

// The material as authored. `format` is the file's lower-case extension ("gltf", "glb", "obj",
// ...): glTF's defaults (metallic 1, single-sided) differ from the Phong formats'. Never throws
// for odd values: non-finite or out-of-range numbers fall back to the defaults.
Material materialFromAssimp(const aiMaterial& m, const std::string& format,
                            const TextureLoader& loadTexture);

}  // namespace atelier
