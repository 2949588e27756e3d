#pragma once
// The one JSON description of an imported scene, for `atelier info --json` and
// GET /api/v1/models/{id} alike (each adds where the file is, in its own terms).
#include <nlohmann/json.hpp>

#include "atelier/core/scene.hpp"

namespace atelier {

// {"format", "meshes", "instances", "triangles", "skipped_primitives", "materials": [one
// describeMaterial each], "textures": {"found", "missing", "list": [{"reference",
// "found"}]}, "bounds": {"min", "max", "center", "radius"}, "warnings", "files": [{"path",
// "found", "bytes", "sha256"}] (what the import read, relative to the model), "content_key",
// "animations": [{"name", "duration_s", "channels", "morph_channels", "keys"}] (the clips the
// file holds; renders show the rest pose), "unlisted_animations" (clips past the listed
// bound), "skins": {"meshes", "joints"}, "morph_targets"}.
// Names and references are the file's bytes: dump with error_handler_t::replace. No paths of
// this machine.
nlohmann::json describeScene(const Scene& scene);

// {"name", "model" ("metallic-roughness", "specular-glossiness", "phong": what the file wrote),
// "base_color" (linear RGBA), "metallic", "roughness", "emissive" (linear RGB), "maps" (the
// MapKind names the material has: "base_color", "normal", ...), "alpha_mode" ("opaque", "mask",
// "blend"), "alpha_cutoff" (mask only), "double_sided", "unlit", "textured" (has a base colour
// map; kept for clients of version 1)}.
nlohmann::json describeMaterial(const Material& material);

}  // namespace atelier
