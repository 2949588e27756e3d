#pragma once
// What a batch writes besides its images: a sidecar per output (--sidecar), a static index
// page of the lot (--index) and one contact sheet image (--contact-sheet).
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "atelier/core/scene.hpp"
#include "atelier/service/render_service.hpp"
#include "batch_plan.hpp"
#include "batch_reporter.hpp"
#include "batch_runner.hpp"

namespace atelier::batch {

// Where an output's sidecar goes: "NAME.json" beside it (thumb.webp -> thumb.webp.json: two
// outputs of one stem in two formats keep theirs apart).
std::filesystem::path sidecarJsonOf(const std::filesystem::path& output);

// The sidecar: {"atelier": version, "output": {path, format, bytes}, "job": the canonical job,
// "model": {path, and describeScene's format, triangles, bounds, materials, textures
// found/missing, warnings, files, content_key}, "timings": {import_ms, queue_ms, render_ms,
// readback_ms, encode_ms}, "time"}.
// With passes, "passes": [{pass, path, bytes, and their text: near and far for depth, the
// legend (value, colour, instances or materials) for id and material}].
nlohmann::json sidecarDocument(const BatchJob& job, const Scene& scene, const JobTimes& times,
                               double importMs, std::size_t bytes,
                               const std::vector<engine::EncodedPass>& passes = {});

// A static HTML page (no script, nothing fetched from elsewhere) at `file`: every output of
// `jobs` that exists as a thumbnail, grouped by model, with each model's warnings and every
// failure listed; image paths relative to the page. Written atomically. Throws Error(kIo).
void writeIndexPage(const std::filesystem::path& file, const std::vector<BatchJob>& jobs,
                    const Summary& summary);

// One image of every output that exists (read back: PNG, WebP or JPEG), each shrunk into a
// cell (at most 256 px; smaller for many, so that the sheet stays within 4096 x 4096) and
// labelled with its model, style and view, in the format of `file`'s extension. Outputs that
// cannot be read are left out and counted in the return value. Throws Error(kInvalidArgument)
// when no output exists or more than 16384 do, Error(kIo) when it cannot be written.
std::size_t writeContactSheet(const std::filesystem::path& file, const std::vector<BatchJob>& jobs,
                              const Summary& summary);

}  // namespace atelier::batch
