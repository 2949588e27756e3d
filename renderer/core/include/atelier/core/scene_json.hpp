#pragma once
// The one JSON description of an imported scene, for `atelier info --json` and
// GET /api/v1/models/{id} alike (each adds where the file is, in its own terms).
#include <nlohmann/json.hpp>

#include "atelier/core/scene.hpp"

namespace atelier {

// {"format", "meshes", "instances", "triangles", "skipped_primitives", "materials": [{"name",
// "base_color", "textured"}], "textures": {"found", "missing", "list": [{"reference",
// "found"}]}, "bounds": {"min", "max", "center", "radius"}, "warnings"}. Names and references
// are the file's bytes: dump with error_handler_t::replace. No paths of this machine.
nlohmann::json describeScene(const Scene& scene);

}  // namespace atelier
