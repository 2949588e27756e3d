#pragma once
// `atelier batch`'s plan: the jobs of a catalogue (a cartesian product of model globs, styles
// and views, or a JSON Lines manifest), their output paths from a template, shards, and the
// hash that tells an output already made from an unchanged job. Pure: no GL, no rendering.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <istream>
#include <map>
#include <string>
#include <vector>

#include "atelier/core/render_job.hpp"
#include "atelier/core/render_passes.hpp"
#include "atelier/media/image_format.hpp"

namespace atelier::batch {

struct BatchJob {
  std::size_t index = 0;        // in the whole batch, before sharding
  std::filesystem::path model;  // the model file
  std::string modelKey;         // {model}: the path relative to the glob's root, no extension
  std::string view;             // the named view, "" when the job gives its own angles
  RenderJob job;                // job.model is the file's path
  EncodeOptions encoding;
  std::filesystem::path output;
  // One PNG per pass of job.passes, in passesOf order: the template with {pass} set to the
  // pass's name (and the extension .png), or NAME.PASS.png beside the output.
  std::vector<std::pair<RenderPass, std::filesystem::path>> passOutputs;
};

// The pass outputs of `job` (passOutputs above); `withPass` expands the output template for a
// pass name, or is empty when the template has no {pass}.
std::vector<std::pair<RenderPass, std::filesystem::path>> passOutputsOf(
    const BatchJob& job, const std::function<std::string(const std::string&)>& withPass);

struct CartesianSpec {
  std::vector<std::string> modelGlobs;  // "assets/**/*.glb": ** crosses directories
  std::vector<std::string> styles;      // style or preset names
  std::vector<std::string> views;       // named views (camera.hpp); empty: the job's angles
  RenderJob base;                       // size, camera, light, background, samples, seed
  std::string format;                   // empty: from the template's extension ({ext}: png)
  int quality = -1;
  std::string outputTemplate;  // {model} {name} {source_ext} {style} {view} {azimuth} {width}
                               // {height} {seed} {ext} {index} {pass}
  // Which files are models (scene_import's isModelFile in the CLI); unset: every file.
  std::function<bool(const std::filesystem::path&)> isModel;
};

// What planning noticed without failing: globs that matched nothing (while others did) and
// files the globs matched that are not models.
struct PlanNotes {
  std::vector<std::string> warnings;
  std::size_t notModels = 0;
};

// What one --models glob names.
struct GlobMatch {
  std::filesystem::path file;
  std::filesystem::path root;  // the directory before the first wildcard segment: {model} is
                               // the file's path below it
};
struct GlobResult {
  std::vector<GlobMatch> files;  // sorted, each once
  std::size_t notModels = 0;     // files the glob matched that `isModel` refused
};

// The files a glob names. Brace alternatives ("*.{glb,fbx}", nested too) are expanded first,
// each globbed with its own root; "**" crosses directories; names match case-insensitively
// (*.3ds finds DUCK.3DS); a directory means every file below it. Files that `isModel`
// refuses (a glTF's .bin and textures, notes) are skipped and counted, unless the pattern
// names the file itself. Nothing matched is an empty result, not an error.
GlobResult expandModelGlob(const std::string& pattern,
                           const std::function<bool(const std::filesystem::path&)>& isModel);

// Replaces each {name} (or {name:0N}: zero-padded to N digits) from `values`. Throws
// Error(kInvalidArgument, "output") for an unknown or unclosed placeholder.
std::string expandTemplate(const std::string& pattern,
                           const std::map<std::string, std::string>& values);

// Every model x style x view, in that order. Throws Error(kInvalidArgument, field) for a bad
// style, view, size, format or template, when two jobs would write one path, or when no glob
// matches a model (one empty glob among others is a warning in `notes`).
std::vector<BatchJob> planCartesian(const CartesianSpec& spec, PlanNotes* notes = nullptr);

// One job a line: the job document of POST /api/v1/render plus "output" (and optionally
// "format", "quality", "view"); relative model, output and "environment" paths are taken from
// `baseDir` (each environment file is read once). Blank lines and lines starting with '#' are
// skipped. Throws Error(kInvalidArgument / kLimitExceeded) naming the line, or when two jobs
// would write one path.
std::vector<BatchJob> planManifest(std::istream& in, const std::filesystem::path& baseDir);

// Two jobs writing one path: Error(kInvalidArgument, "output") naming both, before any work.
void checkCollisions(const std::vector<BatchJob>& jobs);

// Shard `k` of `n` (0-based): by a hash of the model's key, so a model's jobs stay on one
// machine (imported once) and the split is the same everywhere, whatever the file order.
bool inShard(const BatchJob& job, int k, int n);

// A digest of everything the output depends on but the model: the canonical job without the
// model's path, the environment's pixels, the encoding. The model's content key (every file
// it reads) is compared apart, from the sidecar. Throws like canonicalJob().
std::string jobHash(const BatchJob& job);

// Where what made `output` is kept: ".NAME.atelier-job" beside it (batch_runner.cpp: the
// job's hash, the model's content key and the files it read).
std::filesystem::path sidecarOf(const std::filesystem::path& output);

}  // namespace atelier::batch
