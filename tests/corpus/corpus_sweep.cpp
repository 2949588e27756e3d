// Renders every file under a directory (Debian's assimp-testmodels) with `atelier render` in a
// child process. Each must either render a non-empty image (exit 0) or fail cleanly: exit 3
// (invalid model) or 5 (limit), with one "atelier: error:" line naming the file. A crash, a
// hang past the time bound, any other exit or an empty image fails the sweep.
//
//   atelier_corpus_sweep MODELS_DIR OUTPUT_DIR
#include <algorithm>
#include <array>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "image_compare.hpp"
#include "run_process.hpp"
#include "test_paths.hpp"

namespace fs = std::filesystem;
using atelier::test::ProcessResult;

namespace {

constexpr double kSecondsPerFile = 60;  // the slowest valid file takes ~1.5 s here

struct Outcome {
  fs::path file;
  std::string format;
  enum { kRendered, kRejected, kFailed } kind;
  std::string detail;
};

std::string formatOf(const fs::path& p) {
  std::string e = p.extension().string();
  if (!e.empty()) e.erase(0, 1);
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e.empty() ? "(none)" : e;
}

Outcome sweepOne(const fs::path& file, const fs::path& outDir, size_t index) {
  Outcome o{file, formatOf(file), Outcome::kFailed, ""};
  const fs::path png = outDir / (std::to_string(index) + ".png");
  const ProcessResult r = atelier::test::runProcess(
      {atelier::test::atelierBinary().string(), "render", file.string(), "-o", png.string(),
       "--size", "96x96", "--samples", "1", "--background", "transparent", "--quiet"},
      kSecondsPerFile);
  const std::string firstLine = r.err.substr(0, r.err.find('\n'));
  if (r.timedOut) {
    o.detail = "hung (killed after " + std::to_string(static_cast<int>(kSecondsPerFile)) + " s)";
  } else if (r.signaled) {
    o.detail = "crashed with signal " + std::to_string(r.signal);
  } else if (r.exitCode == 0) {
    try {
      const atelier::Image img = atelier::test::readPng(png);
      size_t drawn = 0;
      for (size_t i = 3; i < img.rgba.size(); i += 4) drawn += img.rgba[i] > 0;
      if (drawn > 0) {
        o.kind = Outcome::kRendered;
        o.detail = std::to_string(drawn) + " pixels drawn";
      } else {
        o.detail = "rendered an empty image";
      }
    } catch (const std::exception& e) {
      o.detail = std::string("exit 0 but unreadable PNG: ") + e.what();
    }
    fs::remove(png);
  } else if ((r.exitCode == 3 || r.exitCode == 5) && r.err.rfind("atelier: error: ", 0) == 0 &&
             std::count(r.err.begin(), r.err.end(), '\n') == 1 &&
             r.err.find(file.string()) != std::string::npos) {
    o.kind = Outcome::kRejected;
    o.detail = firstLine.substr(16 + file.string().size());
    if (fs::exists(png)) {
      o.kind = Outcome::kFailed;
      o.detail = "failed but left an output file";
    }
  } else {
    o.detail = "exit " + std::to_string(r.exitCode) + ": " + firstLine;
  }
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: atelier_corpus_sweep MODELS_DIR OUTPUT_DIR\n");
    return 2;
  }
  const fs::path root = argv[1], outDir = argv[2];
  if (!fs::is_directory(root)) {
    std::fprintf(stderr, "%s is missing: install assimp-testmodels (scripts/install-deps.sh)\n",
                 argv[1]);
    return 1;
  }
  fs::create_directories(outDir);
  std::vector<fs::path> files;
  for (const auto& e : fs::recursive_directory_iterator(root))
    if (e.is_regular_file()) files.push_back(e.path());
  std::sort(files.begin(), files.end());

  std::vector<Outcome> outcomes(files.size());
  std::atomic<size_t> next{0};
  const unsigned workers = std::max(2u, std::thread::hardware_concurrency());
  std::vector<std::thread> pool;
  for (unsigned w = 0; w < workers; ++w)
    pool.emplace_back([&] {
      for (size_t i; (i = next++) < files.size();) outcomes[i] = sweepOne(files[i], outDir, i);
    });
  for (auto& t : pool) t.join();

  std::map<std::string, std::array<int, 3>> byFormat;
  int totals[3] = {0, 0, 0};
  FILE* log = std::fopen((outDir / "results.tsv").c_str(), "w");
  for (const Outcome& o : outcomes) {
    ++byFormat[o.format][o.kind];
    ++totals[o.kind];
    static const char* names[] = {"rendered", "rejected", "FAILED"};
    if (log) std::fprintf(log, "%s\t%s\t%s\n", names[o.kind], o.file.c_str(), o.detail.c_str());
    if (o.kind == Outcome::kFailed)
      std::printf("FAILED %s: %s\n", o.file.c_str(), o.detail.c_str());
  }
  if (log) std::fclose(log);
  std::printf("%-10s %9s %9s %7s\n", "format", "rendered", "rejected", "failed");
  for (const auto& [format, c] : byFormat)
    std::printf("%-10s %9d %9d %7d\n", format.c_str(), c[0], c[1], c[2]);
  std::printf("%-10s %9d %9d %7d   (%zu files; details in %s)\n", "total", totals[0], totals[1],
              totals[2], files.size(), (outDir / "results.tsv").c_str());
  return totals[2] == 0 ? 0 : 1;
}
