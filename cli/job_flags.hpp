#pragma once
// The flags that describe one render job (style and parameters, size, camera, light,
// background, samples, seed), shared by `atelier render` and `atelier turntable`.
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "atelier/render_job.hpp"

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
  RenderJob job;
};

// Registers the job's flags on `cmd`; `fit` is the default --fit ("box" for stills).
void addJobFlags(CLI::App* cmd, JobFlags& flags, const std::string& fit);

// The job the flags describe, validated (camera, light, size, parameters read). The style is
// not resolved here (a sheet resolves each of its own). Throws Error(kInvalidArgument).
RenderJob jobFromFlags(const JobFlags& flags);

}  // namespace atelier::cli
