#pragma once
// The flags that describe one render job (style and parameters, size, camera, light,
// background, samples, seed), shared by `atelier render`, `atelier turntable` and `atelier batch`.
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "atelier/core/render_job.hpp"

namespace atelier::cli {

struct JobFlags {
  std::string size = "800x600";
  std::string background = "#ffffff";
  std::string eye, target, up;
  bool absoluteDistance = false;
  std::string fit = "box";
  std::string view;                 // a named view, instead of --azimuth/--elevation
  std::vector<std::string> params;  // key=value
  std::string paramsFile;
  std::string environment;   // an environment image file for the pbr style
  std::string upAxis = "y";  // the model's axis that points up
  std::string passes;        // comma list of passes beside the image (render_passes.hpp)
  RenderJob job;
};

// kOneJob registers --style and --view too; kEveryJob leaves them out, for a command that
// takes lists of styles and views and applies the other flags to every job (batch).
enum class JobFlagScope { kOneJob, kEveryJob };

// Registers the job's flags on `cmd`; `fit` is the default --fit ("box" for stills). The
// defaults shown are those already in `o` (set o.size first for another default).
void addJobFlags(CLI::App* cmd, JobFlags& o, const std::string& fit,
                 JobFlagScope scope = JobFlagScope::kOneJob);

// The job the flags describe, validated (camera, light, size, parameters read). The style is
// not resolved here (a sheet resolves each of its own). Throws Error(kInvalidArgument).
RenderJob jobFromFlags(const JobFlags& o);

// An environment image file (--environment), decoded and keyed. Throws
// Error(kInvalidArgument, "--environment FILE: reason") for a missing, unreadable, oversized or
// undecodable file.
JobEnvironment loadEnvironmentFile(const std::string& file);

}  // namespace atelier::cli
