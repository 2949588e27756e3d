#pragma once
// RenderJob <-> JSON: the API's job document and the canonical serialisation that keys caches.
#include <nlohmann/json.hpp>

#include "atelier/core/render_job.hpp"

namespace atelier {

// Parses the job document {"model": "...", "style": "cel", "params": {...}, "camera":
// {"azimuth", "elevation", "distance", "absolute_distance", "fov", "ortho", "eye", "target",
// "up"}, "light": {"azimuth", "elevation", "intensity", "ambient"}, "width", "height",
// "background": "#rrggbb" | "transparent", "samples", "seed", "environment"}. Every field but
// model is optional. "environment" names an environment image file; this sets only
// job.environment.name (what reads the file decides where it may be: the server's models
// folder, a manifest's folder). Throws Error(kInvalidArgument, message, field) for a wrong type, an
// unknown field or a value out of range (validateJob), naming the field.
RenderJob jobFromJson(const nlohmann::json& document);

// The job with every default filled in and its style resolved (a preset becomes its style
// and values), keys in a fixed order: equal renders give equal documents. Throws like
// resolveStyle for an unknown style or invalid parameter. "environment" is there when the job
// names one (its name; callers add the file's version to their cache keys).
nlohmann::json canonicalJob(const RenderJob& job);

}  // namespace atelier
