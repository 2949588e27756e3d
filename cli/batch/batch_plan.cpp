#include "batch_plan.hpp"

#include <fnmatch.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>

#include "atelier/core/camera.hpp"
#include "atelier/core/error.hpp"
#include "atelier/core/file_extension.hpp"
#include "atelier/core/job_json.hpp"
#include "atelier/core/sha256.hpp"
#include "atelier/core/styles.hpp"
#include "atelier/media/environment_decode.hpp"
#include "split_list.hpp"

namespace atelier::batch {

namespace fs = std::filesystem;

namespace {

[[noreturn]] void invalid(const std::string& message, const std::string& field) {
  throw Error(ErrorCode::kInvalidArgument, message, field);
}

bool hasWildcard(const std::string& s) {
  return s.find_first_of("*?[") != std::string::npos;
}

std::vector<std::string> segments(const std::string& path) {
  return cli::splitList(path, '/');
}

// Matches path segments against pattern segments; "**" takes zero or more segments.
bool matchSegments(const std::vector<std::string>& pat, std::size_t p,
                   const std::vector<std::string>& name, std::size_t n) {
  if (p == pat.size()) return n == name.size();
  if (pat[p] == "**") {
    for (std::size_t skip = n; skip <= name.size(); ++skip)
      if (matchSegments(pat, p + 1, name, skip)) return true;
    return false;
  }
  return n < name.size() &&
         fnmatch(pat[p].c_str(), name[n].c_str(), FNM_PERIOD | FNM_CASEFOLD) == 0 &&
         matchSegments(pat, p + 1, name, n + 1);
}

std::string formatNumber(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

// FNV-1a, 64 bits: stable across machines and runs (std::hash is not).
std::uint64_t fnv1a(const std::string& s) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
  return h;
}

}  // namespace

namespace {

// "a{b,c{d,e}}f" -> abf, acdf, acef: the first top-level group expanded, then the rest in
// turn. A '{' without its '}' is literal. At most 256 alternatives (a glob, not a program).
void expandBraces(const std::string& pattern, std::vector<std::string>& out) {
  std::size_t open = std::string::npos, close = std::string::npos;
  std::vector<std::size_t> commas;
  int depth = 0;
  for (std::size_t i = 0; i < pattern.size(); ++i) {
    if (pattern[i] == '{') {
      if (depth++ == 0) {
        open = i;
        commas.clear();
      }
    } else if (pattern[i] == '}' && depth > 0) {
      if (--depth == 0) {
        close = i;
        break;
      }
    } else if (pattern[i] == ',' && depth == 1) {
      commas.push_back(i);
    }
  }
  if (close == std::string::npos || commas.empty()) {
    out.push_back(pattern);
    return;
  }
  std::size_t from = open + 1;
  commas.push_back(close);
  for (std::size_t comma : commas) {
    if (out.size() >= 256) invalid("'" + pattern + "' has more than 256 alternatives", "models");
    expandBraces(
        pattern.substr(0, open) + pattern.substr(from, comma - from) + pattern.substr(close + 1),
        out);
    from = comma + 1;
  }
}

}  // namespace

GlobResult expandModelGlob(const std::string& pattern,
                           const std::function<bool(const fs::path&)>& isModel) {
  GlobResult result;
  std::set<fs::path> seen;
  const auto add = [&](const fs::path& file, const fs::path& root, bool named) {
    if (!named && isModel && !isModel(file)) {
      ++result.notModels;
      return;
    }
    if (seen.insert(file).second) result.files.push_back({file, root});
  };
  std::vector<std::string> alternatives;
  expandBraces(pattern, alternatives);
  for (std::string alternative : alternatives) {
    std::error_code ec;
    // A directory: every model below it.
    if (!hasWildcard(alternative) && fs::is_directory(alternative, ec))
      alternative = (fs::path(alternative) / "**" / "*").string();
    const bool absolute = !alternative.empty() && alternative[0] == '/';
    const std::vector<std::string> parts = segments(alternative);
    std::size_t fixed = 0;
    while (fixed < parts.size() && !hasWildcard(parts[fixed])) ++fixed;
    fs::path root = absolute ? fs::path("/") : fs::path(".");
    for (std::size_t i = 0; i < fixed && i + 1 < parts.size(); ++i) root /= parts[i];
    if (fixed == parts.size()) {  // no wildcard: the file it names, model or not
      const fs::path file(alternative);
      if (fs::is_regular_file(file, ec))
        add(file, file.parent_path().empty() ? fs::path(".") : file.parent_path(), true);
      continue;
    }
    const std::vector<std::string> rest(parts.begin() + static_cast<long>(fixed), parts.end());
    for (fs::recursive_directory_iterator
             it(root, fs::directory_options::skip_permission_denied, ec),
         end;
         !ec && it != end; it.increment(ec)) {
      if (!it->is_regular_file()) continue;
      const std::vector<std::string> rel = segments(fs::relative(it->path(), root).string());
      if (matchSegments(rest, 0, rel, 0)) add(it->path(), root, false);
    }
  }
  std::sort(result.files.begin(), result.files.end(),
            [](const GlobMatch& a, const GlobMatch& b) { return a.file < b.file; });
  return result;
}

std::string expandTemplate(const std::string& pattern,
                           const std::map<std::string, std::string>& values) {
  std::string out;
  for (std::size_t i = 0; i < pattern.size(); ++i) {
    if (pattern[i] != '{') {
      out += pattern[i];
      continue;
    }
    const std::size_t close = pattern.find('}', i);
    if (close == std::string::npos) invalid("unclosed '{' in the output template", "output");
    std::string name = pattern.substr(i + 1, close - i - 1);
    int width = 0;
    if (const std::size_t colon = name.find(':'); colon != std::string::npos) {
      const std::string spec = name.substr(colon + 1);
      if (spec.size() < 2 || spec[0] != '0' ||
          spec.find_first_not_of("0123456789") != std::string::npos)
        invalid("'{" + name + "}': the format after ':' must be 0N (zero-padded digits)", "output");
      width = std::stoi(spec.substr(1));
      name = name.substr(0, colon);
    }
    const auto found = values.find(name);
    if (found == values.end()) {
      std::string known;
      for (const auto& [k, v] : values)
        known.append(known.empty() ? "" : ", ").append("{" + k + "}");
      invalid(std::string("unknown placeholder '{")
                  .append(name)
                  .append("}' in the output template (")
                  .append(known)
                  .append(")"),
              "output");
    }
    std::string value = found->second;
    if (width > 0 && static_cast<int>(value.size()) < width)
      value.insert(0, static_cast<std::size_t>(width) - value.size(), '0');
    out += value;
    i = close;
  }
  return out;
}

std::vector<BatchJob> planCartesian(const CartesianSpec& spec, PlanNotes* notes) {
  if (spec.modelGlobs.empty()) invalid("--models is required (or a manifest)", "models");
  if (spec.outputTemplate.empty()) invalid("-o/--output is required (a template)", "output");
  const std::vector<std::string> styles =
      spec.styles.empty() ? std::vector<std::string>{spec.base.style} : spec.styles;
  for (const std::string& s : styles) resolveStyle(s, spec.base.params);  // unknown: fail now
  std::vector<std::string> views = spec.views;
  if (views.empty()) views.emplace_back();
  for (const std::string& v : views)
    if (!v.empty()) namedView(v, "views");
  std::vector<BatchJob> jobs;
  std::set<fs::path> seen;
  std::vector<std::string> empty;
  for (const std::string& pattern : spec.modelGlobs) {
    const GlobResult matched = expandModelGlob(pattern, spec.isModel);
    if (notes) notes->notModels += matched.notModels;
    if (matched.files.empty()) empty.push_back(pattern);
    for (const auto& [model, root] : matched.files) {
      if (!seen.insert(fs::weakly_canonical(model)).second) continue;  // two globs, one file
      fs::path rel = fs::relative(model, root);
      const std::string key = (rel.parent_path() / rel.stem()).generic_string();
      for (const std::string& style : styles)
        for (const std::string& view : views) {
          BatchJob b;
          b.index = jobs.size();
          b.model = model;
          b.modelKey = key;
          b.view = view;
          b.job = spec.base;
          b.job.model = model.string();
          b.job.style = style;
          if (!view.empty()) {
            const NamedView v = namedView(view, "views");
            b.job.camera.azimuth = v.azimuth;
            b.job.camera.elevation = v.elevation;
          }
          const std::string ext = spec.format.empty()
                                      ? std::string("png")
                                      : fileExtension(imageFormatNamed(spec.format, "format"));
          std::map<std::string, std::string> values = {
              {"pass", "beauty"},
              {"model", key},
              {"name", model.stem().string()},
              {"source_ext", lowerExtension(model)},
              {"style", style},
              {"view", view.empty() ? "default" : view},
              {"azimuth", formatNumber(b.job.camera.azimuth)},
              {"width", std::to_string(b.job.width)},
              {"height", std::to_string(b.job.height)},
              {"seed", std::to_string(b.job.seed)},
              {"ext", ext},
              {"index", std::to_string(b.index)}};
          b.output = expandTemplate(spec.outputTemplate, values);
          const bool hasPass = spec.outputTemplate.find("{pass}") != std::string::npos;
          b.passOutputs =
              passOutputsOf(b, hasPass ? std::function([&](const std::string& pass) {
                              values["pass"] = pass;
                              return expandTemplate(spec.outputTemplate, values);
                            })
                                       : std::function<std::string(const std::string&)>());
          b.encoding.format = spec.format.empty() ? imageFormatOfPath(b.output)
                                                  : imageFormatNamed(spec.format, "format");
          b.encoding.quality = spec.quality;
          b.encoding.matte = matteOf(b.job.background);
          validateEncodeOptions(b.encoding);
          jobs.push_back(std::move(b));
        }
    }
  }
  if (jobs.empty())
    invalid(spec.modelGlobs.size() == 1
                ? "no model file matches '" + spec.modelGlobs.front() + "'"
                : "no model file matches any of the " + std::to_string(spec.modelGlobs.size()) +
                      " --models globs",
            "models");
  if (notes)
    for (const std::string& pattern : empty)
      notes->warnings.push_back("no model file matches '" + pattern + "'");
  validateJob(jobs.front().job);
  checkCollisions(jobs);
  return jobs;
}

std::vector<BatchJob> planManifest(std::istream& in, const fs::path& baseDir) {
  std::vector<BatchJob> jobs;
  std::map<std::string, JobEnvironment> environments;  // each file read once per manifest
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    const std::size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    const std::string where = "manifest line " + std::to_string(number);
    try {
      nlohmann::json doc = nlohmann::json::parse(line);
      if (!doc.is_object()) invalid("must be a JSON object", "");
      if (!doc.contains("output") || !doc["output"].is_string())
        invalid("needs \"output\": a path", "output");
      BatchJob b;
      b.index = jobs.size();
      b.output = doc["output"].get<std::string>();
      if (b.output.is_relative()) b.output = baseDir / b.output;
      std::string format;
      if (doc.contains("format")) {
        if (!doc["format"].is_string()) invalid("format must be png, webp or jpeg", "format");
        format = doc["format"].get<std::string>();
      }
      if (doc.contains("quality")) {
        if (!doc["quality"].is_number_integer()) invalid("quality must be an integer", "quality");
        b.encoding.quality = doc["quality"].get<int>();
      }
      for (const char* k : {"output", "format", "quality"}) doc.erase(k);
      b.job = jobFromJson(doc);
      if (b.job.model.empty()) invalid("needs \"model\"", "model");
      b.model = fs::path(b.job.model).is_relative() ? baseDir / b.job.model : fs::path(b.job.model);
      b.job.model = b.model.string();
      if (!b.job.environment.name.empty()) {
        fs::path file(b.job.environment.name);
        if (file.is_relative()) file = baseDir / file;
        const std::string path = file.lexically_normal().string();
        auto& env = environments[path];
        if (!env.image)
          env = readJobEnvironment(path, b.job.environment.name,
                                   "environment " + b.job.environment.name);
        b.job.environment = env;
      }
      b.modelKey = fs::path(b.job.model).lexically_normal().generic_string();
      b.passOutputs = passOutputsOf(b, {});
      b.encoding.format =
          format.empty() ? imageFormatOfPath(b.output) : imageFormatNamed(format, "format");
      b.encoding.matte = matteOf(b.job.background);
      validateEncodeOptions(b.encoding);
      resolveStyle(b.job.style, b.job.params);
      jobs.push_back(std::move(b));
    } catch (const nlohmann::json::exception& e) {
      invalid(where + ": not valid JSON (" + e.what() + ")", "manifest");
    } catch (const Error& e) {
      throw Error(e.code(), where + ": " + e.what(), e.field());
    }
  }
  if (jobs.empty()) invalid("the manifest has no jobs", "manifest");
  checkCollisions(jobs);
  return jobs;
}

void checkCollisions(const std::vector<BatchJob>& jobs) {
  std::map<std::string, std::size_t> owner;
  for (const BatchJob& b : jobs) {
    std::vector<fs::path> files = {b.output};
    for (const auto& [pass, file] : b.passOutputs) files.push_back(file);
    for (const fs::path& file : files) {
      const std::string key = fs::absolute(file).lexically_normal().string();
      const auto [it, fresh] = owner.emplace(key, b.index);
      if (!fresh)
        invalid(it->second == b.index
                    ? "job " + std::to_string(b.index) + " would write " + file.string() +
                          " twice (put {pass} in the output template, or leave it out)"
                    : "jobs " + std::to_string(it->second) + " and " + std::to_string(b.index) +
                          " would both write " + file.string() +
                          " (add {style}, {view} or {model} to the output template)",
                "output");
    }
  }
}

std::vector<std::pair<RenderPass, fs::path>> passOutputsOf(
    const BatchJob& b, const std::function<std::string(const std::string&)>& withPass) {
  std::vector<std::pair<RenderPass, fs::path>> out;
  for (const RenderPass pass : passesOf(b.job.passes)) {
    fs::path file = withPass ? fs::path(withPass(passName(pass)))
                             : b.output.parent_path() /
                                   (b.output.stem().string() + "." + passName(pass) + ".png");
    file.replace_extension(".png");  // a pass is PNG whatever the beauty's format
    out.emplace_back(pass, std::move(file));
  }
  return out;
}

bool inShard(const BatchJob& job, int k, int n) {
  return n <= 1 ||
         fnv1a(job.modelKey) % static_cast<std::uint64_t>(n) == static_cast<std::uint64_t>(k);
}

std::string jobHash(const BatchJob& b) {
  nlohmann::json doc = canonicalJob(b.job);
  // Not the model's path nor the environment's as spelt: the same job from another folder or
  // a fresh clone is the same job. The model's content is compared apart (sidecars); the
  // environment's decoded pixels are keyed here.
  doc.erase("model");
  doc.erase("environment");
  if (b.job.environment.image) doc["environment_key"] = b.job.environment.key;
  doc["output"] = {{"format", formatName(b.encoding.format)},
                   {"quality", b.encoding.quality},
                   {"matte", {b.encoding.matte[0], b.encoding.matte[1], b.encoding.matte[2]}}};
  return sha256Hex(doc.dump());
}

fs::path sidecarOf(const fs::path& output) {
  return output.parent_path() / ("." + output.filename().string() + ".atelier-job");
}

}  // namespace atelier::batch
