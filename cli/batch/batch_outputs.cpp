#include "batch_outputs.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <map>
#include <sstream>

#include "atelier/core/error.hpp"
#include "atelier/core/image_fit.hpp"
#include "atelier/core/job_json.hpp"
#include "atelier/core/scene_json.hpp"
#include "atelier/core/sheet.hpp"
#include "atelier/core/utc_time.hpp"
#include "atelier/core/version.hpp"
#include "atelier/media/image_format.hpp"

namespace atelier::batch {

namespace fs = std::filesystem;

namespace {

double rounded(double ms) {
  return std::round(ms * 100) / 100;
}

std::string html(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

// A relative path as a URL: each byte outside the unreserved set and '/' percent-encoded (a
// file named "a #1.png" must not become a fragment).
std::string urlPath(const fs::path& p) {
  static const char* hex = "0123456789ABCDEF";
  std::string out;
  for (const unsigned char c : p.generic_string()) {
    if (std::isalnum(c) || c == '-' || c == '_' || c == '.' || c == '~' || c == '/') {
      out += static_cast<char>(c);
    } else {
      out += '%';
      out += hex[c >> 4];
      out += hex[c & 15];
    }
  }
  return out;
}

void writeText(const fs::path& file, const std::string& text) {
  if (file.has_parent_path()) fs::create_directories(file.parent_path());
  writeFileAtomic(file, std::span<const std::uint8_t>(
                            reinterpret_cast<const std::uint8_t*>(text.data()), text.size()));
}

std::string labelOf(const BatchJob& b) {
  return b.modelKey + " " + b.job.style + (b.view.empty() ? "" : " " + b.view);
}

}  // namespace

fs::path sidecarJsonOf(const fs::path& output) {
  return output.parent_path() / (output.filename().string() + ".json");
}

nlohmann::json sidecarDocument(const BatchJob& b, const Scene& scene, const JobTimes& t,
                               double importMs, std::size_t bytes,
                               const std::vector<engine::EncodedPass>& passes) {
  nlohmann::json model = describeScene(scene);
  model["path"] = b.model.string();
  nlohmann::json passList = nlohmann::json::array();
  for (std::size_t i = 0; i < passes.size() && i < b.passOutputs.size(); ++i) {
    nlohmann::json p = {{"pass", passName(passes[i].pass)},
                        {"path", b.passOutputs[i].second.string()},
                        {"bytes", passes[i].png.size()}};
    for (const auto& [key, value] : passes[i].text) {
      if (key.rfind("atelier:", 0) != 0 || key == "atelier:pass") continue;
      const std::string name = key.substr(8);
      if (name == "legend")
        p[name] = nlohmann::json::parse(value, nullptr, false);
      else if (name == "near" || name == "far")
        p[name] = std::strtod(value.c_str(), nullptr);
      else
        p[name] = value;
    }
    passList.push_back(std::move(p));
  }
  nlohmann::json doc = {
      {"atelier", kVersion},
      {"output",
       {{"path", b.output.string()}, {"format", formatName(b.encoding.format)}, {"bytes", bytes}}},
      {"job", canonicalJob(b.job)},
      {"model", model},
      {"timings",
       {{"import_ms", rounded(importMs)},
        {"queue_ms", rounded(t.queueMs)},
        {"render_ms", rounded(t.renderMs)},
        {"readback_ms", rounded(t.readbackMs)},
        {"encode_ms", rounded(t.encodeMs)}}},
      {"time", utcNowIso()}};
  if (!passList.empty()) doc["passes"] = passList;
  return doc;
}

void writeIndexPage(const fs::path& file, const std::vector<BatchJob>& jobs,
                    const Summary& summary) {
  const fs::path base = fs::absolute(file).parent_path();
  // Models in first-appearance order, each with its jobs.
  std::vector<std::string> order;
  std::map<std::string, std::vector<const BatchJob*>> byModel;
  for (const BatchJob& b : jobs) {
    auto& list = byModel[b.model.string()];
    if (list.empty()) order.push_back(b.model.string());
    list.push_back(&b);
  }
  std::ostringstream page;
  page << "<!doctype html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n"
       << "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
       << "<title>Atelier batch: " << jobs.size() << " images</title>\n<style>\n"
       << "body{font:14px/1.4 system-ui,sans-serif;margin:1.5rem;color:#222;background:#fafafa}\n"
       << "h1{font-size:1.3rem}h2{font-size:1.05rem;margin:1.6rem 0 .4rem;word-break:break-all}\n"
       << ".grid{display:flex;flex-wrap:wrap;gap:10px}\n"
       << "figure{margin:0;background:#fff;border:1px solid #ddd;padding:6px;width:200px}\n"
       << "figure img{width:200px;height:200px;object-fit:contain;display:block;"
       << "background:repeating-conic-gradient(#eee 0 25%,#fff 0 50%) 0 0/16px 16px}\n"
       << "figcaption{font-size:12px;color:#555;margin-top:4px;word-break:break-all}\n"
       << ".failed{border-color:#c33;color:#a00}.warn{color:#8a5a00}\n"
       << "ul{margin:.3rem 0 .6rem 1.2rem;padding:0}</style></head><body>\n";
  page << "<h1>Atelier batch</h1>\n<p>" << summary.total << " jobs: " << summary.done
       << " rendered, " << summary.skipped << " already made, " << summary.failed << " failed"
       << (summary.warned ? ", " + std::to_string(summary.warned) + " with import warnings" : "")
       << (summary.interrupted ? " (interrupted)" : "") << ". Written " << utcNowIso()
       << " by atelier " << kVersion << ".</p>\n";
  std::vector<const BatchJob*> failures;
  for (const std::string& model : order) {
    const auto& list = byModel[model];
    page << "<section>\n<h2>" << html(list.front()->modelKey) << "</h2>\n";
    std::vector<std::string> warnings;
    for (const BatchJob* b : list)
      if (auto it = summary.jobs.find(b->index); it != summary.jobs.end() && warnings.empty())
        warnings = it->second.warnings;
    if (!warnings.empty()) {
      page << "<ul class=\"warn\">\n";
      for (const std::string& w : warnings) page << "<li>" << html(w) << "</li>\n";
      page << "</ul>\n";
    }
    page << "<div class=\"grid\">\n";
    for (const BatchJob* b : list) {
      const auto it = summary.jobs.find(b->index);
      const std::string status = it == summary.jobs.end() ? "not run" : it->second.status;
      const std::string caption =
          b->job.style + (b->view.empty() ? "" : " &middot; " + html(b->view));
      if (status == "failed") {
        failures.push_back(b);
        page << "<figure class=\"failed\"><figcaption>" << caption
             << ": failed: " << html(it->second.error) << "</figcaption></figure>\n";
        continue;
      }
      std::error_code ec;
      if (!fs::is_regular_file(b->output, ec)) continue;
      const fs::path rel = fs::absolute(b->output).lexically_normal().lexically_relative(base);
      page << "<figure><a href=\"" << urlPath(rel) << "\"><img loading=\"lazy\" src=\""
           << urlPath(rel) << "\" alt=\"" << html(labelOf(*b)) << "\"></a><figcaption>" << caption
           << "</figcaption></figure>\n";
    }
    page << "</div>\n</section>\n";
  }
  if (!failures.empty()) {
    page << "<h2>Failures</h2>\n<ul class=\"failed\">\n";
    for (const BatchJob* b : failures)
      page << "<li>" << html(labelOf(*b)) << " &rarr; " << html(b->output.string()) << ": "
           << html(summary.jobs.at(b->index).error) << "</li>\n";
    page << "</ul>\n";
  }
  page << "</body></html>\n";
  writeText(file, page.str());
}

std::size_t writeContactSheet(const fs::path& file, const std::vector<BatchJob>& jobs,
                              const Summary& summary) {
  EncodeOptions encoding;
  encoding.format = imageFormatOfPath(file);
  std::vector<const BatchJob*> made;
  for (const BatchJob& b : jobs) {
    const auto it = summary.jobs.find(b.index);
    std::error_code ec;
    if (it != summary.jobs.end() && it->second.status != "failed" &&
        fs::is_regular_file(b.output, ec))
      made.push_back(&b);
  }
  constexpr std::size_t kMaxCells = 16384;
  if (made.empty())
    throw Error(ErrorCode::kInvalidArgument, "no output to put on the contact sheet",
                "contact-sheet");
  if (made.size() > kMaxCells)
    throw Error(ErrorCode::kInvalidArgument,
                std::to_string(made.size()) +
                    " outputs are too many for one contact sheet (at most " +
                    std::to_string(kMaxCells) + ")",
                "contact-sheet");
  // The largest cell (256 px at most) whose sheet fits 4096 x 4096: 64 MiB of pixels, and as
  // much again for the cells while it is laid out.
  int cell = 16;  // the largest output's side, at most 256: small thumbnails are not enlarged
  for (const BatchJob* b : made) cell = std::max({cell, b->job.width, b->job.height});
  cell = std::min(cell, 256);
  while (cell > 16) {
    const SheetSize size = sheetSize(cell, cell, static_cast<int>(made.size()), 0);
    if (size.width <= 4096 && size.height <= 4096) break;
    cell = cell * 3 / 4;
  }
  std::vector<SheetCell> cells;
  std::size_t unreadable = 0;
  for (const BatchJob* b : made) {
    try {
      std::error_code ec;
      // Ours are far smaller; a file put in an output's place is not read whole.
      if (fs::file_size(b->output, ec) > (std::uintmax_t{256} << 20) || ec) {
        ++unreadable;
        continue;
      }
      std::ifstream in(b->output, std::ios::binary);
      const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), {});
      const Image image = decodeStill(bytes);
      cells.push_back({labelOf(*b), fitImage(image, cell, cell, {255, 255, 255, 255})});
    } catch (const Error&) {
      ++unreadable;
    }
  }
  if (cells.empty())
    throw Error(ErrorCode::kInvalidArgument, "no output could be read back for the contact sheet",
                "contact-sheet");
  Background white;
  white.color = glm::vec3(1.0f);
  const Image sheet = composeSheet(cells, 0, white);
  cells.clear();
  if (file.has_parent_path()) fs::create_directories(file.parent_path());
  writeFileAtomic(file, encodeImage(sheet, encoding));
  return unreadable;
}

}  // namespace atelier::batch
