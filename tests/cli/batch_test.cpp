// `atelier batch` as a pipeline runs it: faults reported and the batch goes on, resume without
// redoing anything, --force, SIGINT leaving no partial file, shards that split a catalogue
// exactly, the JSON event stream, progress lines, and template collisions refused up front.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "atelier/media/png.hpp"
#include "cli_fixture.hpp"
#include "hdr_writer.hpp"
#include "image_compare.hpp"
#include "slow_import.hpp"

namespace atelier::test {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

class Batch : public CliFixture {
 protected:
  Batch() { timeoutSeconds = 300; }  // whole batches
  // The --json stream: job events and the summary.
  static std::vector<json> events(const std::string& out, json* summary = nullptr) {
    std::vector<json> e;
    std::istringstream in(out);
    for (std::string line; std::getline(in, line);) {
      if (line.empty()) continue;
      json j = json::parse(line);  // every line is one JSON document
      if (j.contains("summary")) {
        if (summary) *summary = j["summary"];
      } else {
        e.push_back(j);
      }
    }
    return e;
  }
  // Every image and sidecar under `root`; no temporary file may be left.
  static std::set<std::string> files(const fs::path& root) {
    std::set<std::string> out;
    if (!fs::exists(root)) return out;
    for (const auto& e : fs::recursive_directory_iterator(root))
      if (e.is_regular_file()) {
        EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
        out.insert(fs::relative(e.path(), root).string());
      }
    return out;
  }
  std::vector<std::string> cartesian(const std::string& out) {
    return {"batch",
            "--models",
            (sourceDir() / "samples").string() + "/*.obj",
            "--models",
            (sourceDir() / "samples").string() + "/*.gltf",
            "--styles",
            "phong,cel",
            "--views",
            "front,iso",
            "--size",
            "96x96",
            "-o",
            (dir / out).string() + "/{model}/{style}-{view}.{ext}",
            "--json"};
  }
};

TEST_F(Batch, FaultsAreReportedAndTheBatchGoesOn) {
  std::ofstream(dir / "broken.obj") << "v 1 2\nf 1 2 3 4 5\nthis is not an obj\n";
  std::ofstream manifest(dir / "jobs.jsonl");
  const std::string knot = samplePath("knot.obj").string(), gear = samplePath("gear.obj").string();
  manifest << json{{"model", knot},
                   {"style", "cel"},
                   {"width", 64},
                   {"height", 64},
                   {"output", "out/knot-cel.png"}}
                  .dump()
           << "\n# a comment\n\n"
           << json{{"model", "broken.obj"}, {"output", "out/broken.png"}}.dump() << "\n"
           << json{{"model", "missing.glb"}, {"output", "out/missing.webp"}}.dump() << "\n"
           << json{{"model", gear},
                   {"width", 64},
                   {"height", 48},
                   {"output", "out/gear.webp"},
                   {"camera", {{"view", "top"}}}}
                  .dump()
           << "\n";
  manifest.close();
  const ProcessResult r = atelier({"batch", (dir / "jobs.jsonl").string(), "--json"});
  EXPECT_EQ(r.exitCode, 7) << r.err;  // ran to the end, some failed
  json summary;
  const std::vector<json> e = events(r.out, &summary);
  ASSERT_EQ(e.size(), 4u) << r.out;
  std::map<std::string, json> byOutput;
  for (const json& j : e) byOutput[fs::path(j["output"].get<std::string>()).filename()] = j;
  EXPECT_EQ(byOutput["knot-cel.png"]["status"], "done");
  EXPECT_EQ(byOutput["gear.webp"]["status"], "done");
  EXPECT_EQ(byOutput["broken.png"]["status"], "failed");
  EXPECT_EQ(byOutput["missing.webp"]["status"], "failed");
  EXPECT_NE(byOutput["missing.webp"]["error"].get<std::string>().find("missing.glb"),
            std::string::npos);
  EXPECT_EQ(summary["done"], 2);
  EXPECT_EQ(summary["failed"], 2);
  EXPECT_EQ(decodeImage(fileBytes(dir / "out/knot-cel.png")).width, 64);
  EXPECT_FALSE(fs::exists(dir / "out/broken.png"));
  // --fail-fast stops at the first failure: the gear after it is never rendered.
  const ProcessResult fast = atelier({"batch", (dir / "jobs.jsonl").string(), "--json",
                                      "--fail-fast", "--force", "--workers", "1"});
  EXPECT_EQ(fast.exitCode, 7);
  EXPECT_LT(events(fast.out).size(), 4u) << fast.out;
}

TEST_F(Batch, ResumesWithoutRedoingAndForceRedoes) {
  const ProcessResult first = atelier(cartesian("out"));
  ASSERT_EQ(first.exitCode, 0) << first.err;
  json s1;
  events(first.out, &s1);
  EXPECT_EQ(s1["done"], 12);  // 3 models x 2 styles x 2 views
  const std::set<std::string> made = files(dir / "out");
  EXPECT_EQ(made.size(), 24u);  // an image and its sidecar each
  const auto stamp = fs::last_write_time(dir / "out/knot/cel-iso.png");
  const ProcessResult again = atelier(cartesian("out"));
  json s2;
  events(again.out, &s2);
  EXPECT_EQ(s2["skipped"], 12);
  EXPECT_EQ(s2["done"], 0);
  EXPECT_EQ(fs::last_write_time(dir / "out/knot/cel-iso.png"), stamp) << "an output was redone";
  // A changed job is redone: another seed is another image.
  std::vector<std::string> seeded = cartesian("out");
  seeded.insert(seeded.end(), {"--seed", "7"});
  json s3;
  events(atelier(seeded).out, &s3);
  EXPECT_EQ(s3["done"], 12);
  std::vector<std::string> forced = cartesian("out");
  forced.insert(forced.end(), {"--seed", "7", "--force"});
  json s4;
  events(atelier(forced).out, &s4);
  EXPECT_EQ(s4["done"], 12);
}

// Resume keys a model by the bytes of every file it reads (before, only the main file's size and
// date: a replaced texture kept its stale thumbnail, and a fresh clone re-rendered everything).
TEST_F(Batch, ResumeKeysModelsByTheContentOfEveryFileTheyRead) {
  const fs::path tree = dir / "project";
  fs::create_directories(tree / "assets/crate");
  for (const char* f : {"crate.gltf", "crate.bin", "crate.png"})
    fs::copy_file(samplePath(f), tree / "assets/crate" / f);
  fs::copy_file(samplePath("knot.obj"), tree / "assets/knot.obj");
  std::ofstream(tree / "jobs.jsonl") << json{{"model", "assets/crate/crate.gltf"},
                                             {"width", 64},
                                             {"height", 64},
                                             {"output", "out/crate.png"}}
                                            .dump()
                                     << "\n"
                                     << json{{"model", "assets/knot.obj"},
                                             {"width", 64},
                                             {"height", 64},
                                             {"output", "out/knot.png"}}
                                            .dump()
                                     << "\n";
  const auto run = [&](const fs::path& root) {
    json summary;
    const ProcessResult r = atelier({"batch", (root / "jobs.jsonl").string(), "--json"});
    EXPECT_EQ(r.exitCode, 0) << r.err;
    events(r.out, &summary);
    return std::pair<int, int>(summary["done"].get<int>(), summary["skipped"].get<int>());
  };
  EXPECT_EQ(run(tree), std::make_pair(2, 0));
  EXPECT_EQ(run(tree), std::make_pair(0, 2));
  const std::vector<std::uint8_t> before = fileBytes(tree / "out/crate.png");

  // The crate's texture replaced (the .gltf untouched): its job alone is redone, and shows it.
  const Image red = solidImage(64, 64, {230, 20, 20, 255});
  writeFileAtomic(tree / "assets/crate/crate.png", encodePng(red));
  EXPECT_EQ(run(tree), std::make_pair(1, 1));
  EXPECT_NE(fileBytes(tree / "out/crate.png"), before);

  // A fresh clone elsewhere: new paths, every file newer, the same bytes: nothing to redo.
  const fs::path clone = dir / "elsewhere/clone";
  fs::create_directories(clone.parent_path());
  fs::copy(tree, clone, fs::copy_options::recursive);
  for (const auto& e : fs::recursive_directory_iterator(clone))
    if (e.is_regular_file())
      fs::last_write_time(e.path(), fs::file_time_type::clock::now() + std::chrono::hours(1));
  EXPECT_EQ(run(clone), std::make_pair(0, 2));
}

// --dry-run plans without rendering: every job as a "planned" event with whether it is made
// already, and the counts; no output, no sidecar.
TEST_F(Batch, DryRunPlansWithoutRendering) {
  std::vector<std::string> args = cartesian("out");
  args.emplace_back("--dry-run");
  json summary;
  const ProcessResult plan = atelier(args);
  ASSERT_EQ(plan.exitCode, 0) << plan.err;
  const std::vector<json> planned = events(plan.out, &summary);
  ASSERT_EQ(planned.size(), 12u);
  for (const json& e : planned) {
    EXPECT_EQ(e["status"], "planned");
    EXPECT_FALSE(e["up_to_date"].get<bool>());
  }
  EXPECT_EQ(summary["planned"], 12);
  EXPECT_EQ(summary["to_render"], 12);
  EXPECT_FALSE(fs::exists(dir / "out")) << "a dry run wrote something";
  ASSERT_EQ(atelier(cartesian("out")).exitCode, 0);
  events(atelier(args).out, &summary);
  EXPECT_EQ(summary["up_to_date"], 12);
  EXPECT_EQ(summary["to_render"], 0);
}

// --sidecar writes NAME.json beside each output (job, model, files, timings, version), and an
// output without one is redone; --index writes a page of every output grouped by model with
// the failures; --contact-sheet one labelled image of them all.
TEST_F(Batch, SidecarsIndexPageAndContactSheet) {
  std::ofstream(dir / "broken.obj") << "this is not an obj\n";
  std::vector<std::string> args = cartesian("out");
  args.insert(args.end(), {"--models", (dir / "broken.obj").string(), "--sidecar", "--index",
                           (dir / "out/index.html").string(), "--contact-sheet",
                           (dir / "out/sheet.png").string()});
  const ProcessResult r = atelier(args);
  EXPECT_EQ(r.exitCode, 7) << r.err;  // the broken model's jobs failed, the others are made
  const json side = json::parse(std::ifstream(dir / "out/crate/cel-iso.png.json"), nullptr, false);
  ASSERT_TRUE(side.is_object());
  EXPECT_FALSE(side["atelier"].get<std::string>().empty());
  EXPECT_EQ(side["output"]["format"], "png");
  EXPECT_EQ(side["output"]["bytes"], fs::file_size(dir / "out/crate/cel-iso.png"));
  EXPECT_EQ(side["job"]["style"], "cel");
  EXPECT_EQ(side["model"]["format"], "gltf");
  EXPECT_EQ(side["model"]["triangles"], 12);
  EXPECT_EQ(side["model"]["textures"]["found"], 1);
  EXPECT_EQ(side["model"]["files"].size(), 3u);  // .gltf, .bin, .png
  EXPECT_EQ(side["model"]["content_key"].get<std::string>().size(), 64u);
  EXPECT_GT(side["timings"]["render_ms"].get<double>(), 0.0);
  EXPECT_GT(side["timings"]["import_ms"].get<double>(), 0.0);

  std::ifstream pageIn(dir / "out/index.html");
  const std::string page((std::istreambuf_iterator<char>(pageIn)), {});
  EXPECT_EQ(page.find("<script"), std::string::npos) << "the page runs nothing";
  EXPECT_EQ(page.find("http"), std::string::npos) << "the page fetches nothing from elsewhere";
  for (const char* img :
       {"src=\"knot/cel-iso.png\"", "src=\"crate/phong-front.png\"", "src=\"gear/phong-iso.png\""})
    EXPECT_NE(page.find(img), std::string::npos) << img;
  EXPECT_NE(page.find("<h2>broken</h2>"), std::string::npos);
  EXPECT_NE(page.find("<h2>Failures</h2>"), std::string::npos);
  EXPECT_NE(page.find("could not be read as OBJ"), std::string::npos);

  // 12 cells of 96 px (the outputs' size) with their labels: 4 x 3.
  const Image sheet = readPng(dir / "out/sheet.png");
  EXPECT_GT(sheet.width, 4 * 96);
  EXPECT_LT(sheet.width, 4 * 96 + 40);
  EXPECT_GT(sheet.height, 3 * 96);

  // A sidecar removed: that output is redone, the others skipped.
  fs::remove(dir / "out/knot/phong-front.png.json");
  json s2;
  std::vector<std::string> again = cartesian("out");
  again.emplace_back("--sidecar");
  events(atelier(again).out, &s2);
  EXPECT_EQ(s2["done"], 1);
  EXPECT_EQ(s2["skipped"], 11);
  EXPECT_TRUE(fs::exists(dir / "out/knot/phong-front.png.json"));
}

// --config holds the flags (TOML or JSON, by the first character); the command line wins.
TEST_F(Batch, ConfigFilesHoldTheFlagsAndTheCommandLineWins) {
  const std::string samples = (sourceDir() / "samples").string();
  std::ofstream(dir / "atelier.toml")
      << "# a catalogue\nmodels = [\"" << samples << "/knot.obj\", \"" << samples
      << "/gear.obj\"]\n"
      << "styles = \"gooch\"\nsize = \"64x48\"\njson = true\n"
      << "output = \"" << (dir / "toml").string() << "/{model}.png\"\n";
  json summary;
  const ProcessResult toml =
      atelier({"batch", "--config", (dir / "atelier.toml").string(), "--size", "80x60"});
  ASSERT_EQ(toml.exitCode, 0) << toml.err;
  events(toml.out, &summary);
  EXPECT_EQ(summary["done"], 2);
  const Image knot = readPng(dir / "toml/knot.png");
  EXPECT_EQ(knot.width, 80) << "the command line's --size wins";
  EXPECT_EQ(knot.height, 60);

  std::ofstream(dir / "atelier.json") << json{
      {"models", {samples + "/knot.obj"}},
      {"styles", "phong,cel"},
      {"size", "32x32"},
      {"json", true},
      {"output", (dir / "json").string() +
                     "/{style}.png"}}.dump();
  const ProcessResult js = atelier({"batch", "--config", (dir / "atelier.json").string()});
  ASSERT_EQ(js.exitCode, 0) << js.err;
  events(js.out, &summary);
  EXPECT_EQ(summary["done"], 2);
  EXPECT_EQ(readPng(dir / "json/cel.png").width, 32);

  std::ofstream(dir / "typo.toml") << "stylez = \"cel\"\n";
  const ProcessResult typo = atelier({"batch", "--config", (dir / "typo.toml").string()});
  EXPECT_EQ(typo.exitCode, 2);
  EXPECT_NE(typo.err.find("unknown flag 'stylez'"), std::string::npos) << typo.err;
  EXPECT_EQ(std::count(typo.err.begin(), typo.err.end(), '\n'), 1) << typo.err;
}

// --passes writes one PNG per pass beside each image ({pass} in the template names them, else
// NAME.PASS.png), lists them with their near, far and legend in the sidecar, and a rerun
// redoes a job whose pass file is gone.
TEST_F(Batch, PassesAreWrittenBesideEachImage) {
  const std::string samples = (sourceDir() / "samples").string();
  json summary;
  const ProcessResult r =
      atelier({"batch", "--models", samples + "/knot.obj", "--styles", "cel", "--size", "64x64",
               "--passes", "depth,normal,mask,id,material", "--sidecar", "--json", "-o",
               (dir / "t").string() + "/{model}-{pass}.webp"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  for (const char* f : {"knot-beauty.webp", "knot-depth.png", "knot-normal.png", "knot-mask.png",
                        "knot-id.png", "knot-material.png"})
    EXPECT_TRUE(fs::exists(dir / "t" / f)) << f;
  // 16-bit grey depth: the PNG header's bit depth and colour type.
  const std::vector<std::uint8_t> depth = fileBytes(dir / "t/knot-depth.png");
  ASSERT_GT(depth.size(), 26u);
  EXPECT_EQ(depth[24], 16);
  EXPECT_EQ(depth[25], 0);
  const json side = json::parse(std::ifstream(dir / "t/knot-beauty.webp.json"), nullptr, false);
  ASSERT_TRUE(side.contains("passes")) << side.dump();
  ASSERT_EQ(side["passes"].size(), 5u);
  EXPECT_EQ(side["passes"][0]["pass"], "depth");
  EXPECT_LT(side["passes"][0]["near"].get<double>(), side["passes"][0]["far"].get<double>());
  EXPECT_EQ(side["passes"][3]["pass"], "id");
  EXPECT_EQ(side["passes"][3]["legend"][0]["value"], 1);

  // Without {pass}: NAME.PASS.png beside the image.
  const ProcessResult beside =
      atelier({"batch", "--models", samples + "/gear.obj", "--size", "48x48", "--passes", "depth",
               "-o", (dir / "b").string() + "/{model}.jpg"});
  ASSERT_EQ(beside.exitCode, 0) << beside.err;
  EXPECT_TRUE(fs::exists(dir / "b/gear.jpg"));
  EXPECT_TRUE(fs::exists(dir / "b/gear.depth.png"));
  fs::remove(dir / "b/gear.depth.png");
  const ProcessResult again =
      atelier({"batch", "--models", samples + "/gear.obj", "--size", "48x48", "--passes", "depth",
               "-o", (dir / "b").string() + "/{model}.jpg", "--json"});
  events(again.out, &summary);
  EXPECT_EQ(summary["done"], 1) << "a missing pass file redoes its job";
  EXPECT_TRUE(fs::exists(dir / "b/gear.depth.png"));
  const ProcessResult bad = atelier({"batch", "--models", samples + "/gear.obj", "--passes",
                                     "depht", "-o", (dir / "x").string() + "/{model}.png"});
  EXPECT_EQ(bad.exitCode, 2);
  EXPECT_NE(bad.err.find("unknown pass 'depht'"), std::string::npos) << bad.err;
}

// `atelier ARGS` started in the background with stdout to `out` and stderr to `err`.
pid_t spawnAtelier(std::vector<std::string> args, const fs::path& out, const fs::path& err) {
  args.insert(args.begin(), atelierBinary().string());
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  posix_spawn_file_actions_addopen(&files, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&files, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0], &files, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&files);
  return rc == 0 ? pid : -1;
}

// The summaries a --json run has printed so far.
std::vector<json> summariesIn(const fs::path& events) {
  std::vector<json> out;
  std::ifstream in(events);
  for (std::string line; std::getline(in, line);) {
    const json j = json::parse(line, nullptr, false);
    if (j.is_object() && j.contains("summary")) out.push_back(j["summary"]);
  }
  return out;
}

// --watch runs, waits for a change in the models' folders, and runs again: a replaced texture
// redoes that model's job alone, a new model file is picked up, its own outputs never start a
// run, and SIGINT while waiting ends it with status 0.
TEST_F(Batch, WatchRunsAgainWhenAModelsFilesChange) {
  fs::create_directories(dir / "assets");
  for (const char* f : {"crate.gltf", "crate.bin", "crate.png", "knot.obj"})
    fs::copy_file(samplePath(f), dir / "assets" / f);
  const pid_t pid = spawnAtelier({"batch", "--models", (dir / "assets").string(), "--size", "48x48",
                                  "-o", (dir / "assets/out").string() + "/{model}.png", "--sidecar",
                                  "--watch", "--watch-quiet-ms", "200", "--json"},
                                 dir / "events.jsonl", dir / "err.txt");
  ASSERT_GT(pid, 0);
  const auto waitFor = [&](std::size_t runs) {
    for (int i = 0; i < 600 && summariesIn(dir / "events.jsonl").size() < runs; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    return summariesIn(dir / "events.jsonl");
  };
  ASSERT_EQ(waitFor(1).size(), 1u);
  EXPECT_EQ(summariesIn(dir / "events.jsonl")[0]["done"], 2);
  // Its outputs (inside the watched folder) did not start another run.
  std::this_thread::sleep_for(std::chrono::milliseconds(800));
  EXPECT_EQ(summariesIn(dir / "events.jsonl").size(), 1u) << "the batch's own files re-ran it";

  const Image red = solidImage(32, 32, {230, 0, 0, 255});
  writeFileAtomic(dir / "assets/crate.png", encodePng(red));
  std::vector<json> runs = waitFor(2);
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[1]["done"], 1) << "the crate alone";
  EXPECT_EQ(runs[1]["skipped"], 1);

  fs::copy_file(samplePath("gear.obj"), dir / "assets/gear.obj");
  runs = waitFor(3);
  ASSERT_EQ(runs.size(), 3u);
  EXPECT_EQ(runs[2]["total"], 3) << "the new model is planned";
  EXPECT_EQ(runs[2]["done"], 1);
  EXPECT_TRUE(fs::exists(dir / "assets/out/gear.png"));

  kill(pid, SIGINT);
  int status = 0;
  for (int i = 0; i < 100 && waitpid(pid, &status, WNOHANG) == 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  ASSERT_TRUE(WIFEXITED(status)) << "still running or killed";
  EXPECT_EQ(WEXITSTATUS(status), 0);
}

TEST_F(Batch, AnInterruptLeavesNoPartialFileAndARerunFinishes) {
  // Many jobs, SIGINT once a few are done: the images in flight finish, the rest wait.
  const std::string cmd =
      atelierBinary().string() + " batch --models '" + (sourceDir() / "samples").string() +
      "/*.obj' --styles phong,cel,pencil,watercolor,gooch --views front,back,left,right,top,"
      "bottom,iso,iso-back --size 256x256 -o '" +
      (dir / "out").string() + "/{model}/{style}-{view}.png' --json --workers 1 > '" +
      (dir / "events").string() + "' 2>/dev/null & pid=$!; for i in $(seq 600); do [ $(wc -l < '" +
      (dir / "events").string() +
      "') -ge 3 ] && break; sleep 0.05; done; kill -INT $pid; wait $pid; echo $?";
  const ProcessResult r = runProcess({"/bin/bash", "-c", cmd}, 300);
  EXPECT_EQ(r.out, "130\n") << r.err;
  std::ifstream in(dir / "events");
  const std::vector<json> e = events(std::string(std::istreambuf_iterator<char>(in), {}));
  std::size_t done = 0;
  for (const json& j : e) done += j["status"] == "done";
  EXPECT_GE(done, 3u);
  EXPECT_LT(done, 80u) << "the interrupt did not stop the batch";
  // Every image there is whole (decodes) and has its sidecar; nothing half-written.
  std::size_t images = 0;
  for (const std::string& f : files(dir / "out")) {
    if (fs::path(f).extension() != ".png") continue;
    ++images;
    EXPECT_NO_THROW(decodeImage(fileBytes(dir / "out" / f))) << f;
  }
  EXPECT_EQ(images, done);
  // The rerun does the rest and redoes none of them.
  const ProcessResult rest =
      atelier({"batch", "--models", (sourceDir() / "samples").string() + "/*.obj", "--styles",
               "phong,cel,pencil,watercolor,gooch", "--views",
               "front,back,left,right,top,bottom,iso,iso-back", "--size", "256x256", "-o",
               (dir / "out").string() + "/{model}/{style}-{view}.png", "--json"});
  EXPECT_EQ(rest.exitCode, 0) << rest.err;
  json summary;
  events(rest.out, &summary);
  EXPECT_EQ(summary["skipped"], done);
  EXPECT_EQ(summary["done"], 80 - done);
}

TEST_F(Batch, ShardsAreDisjointAndTheirUnionIsTheBatch) {
  std::set<std::string> all, seen;
  const ProcessResult whole = atelier(cartesian("whole"));
  for (const json& j : events(whole.out))
    all.insert(fs::relative(j["output"].get<std::string>(), dir / "whole"));
  ASSERT_EQ(all.size(), 12u);
  for (int k = 1; k <= 3; ++k) {  // --shard counts from 1, as Playwright's and Jest's do
    std::vector<std::string> args = cartesian("sharded");
    args.insert(args.end(), {"--shard", std::to_string(k) + "/3"});
    const ProcessResult r = atelier(args);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    for (const json& j : events(r.out)) {
      const std::string out = fs::relative(j["output"].get<std::string>(), dir / "sharded");
      EXPECT_TRUE(seen.insert(out).second) << out << " is in two shards";
    }
  }
  EXPECT_EQ(seen, all);
  // 0/3 and 4/3 are refused, naming the 1-based range.
  for (const char* bad : {"0/3", "4/3", "1/0"}) {
    std::vector<std::string> args = cartesian("bad");
    args.insert(args.end(), {"--shard", bad});
    const ProcessResult r = atelier(args);
    EXPECT_EQ(r.exitCode, 2) << bad;
    EXPECT_NE(r.err.find("counts from 1"), std::string::npos) << bad << ": " << r.err;
  }
  // A Kubernetes Indexed Job's JOB_COMPLETION_INDEX (from 0) picks the shard: index 1 is 2/3.
  std::vector<std::string> args = cartesian("indexed");
  args.insert(args.end(), {"--shard-count", "3"});
  args.insert(args.begin(), {"/usr/bin/env", "JOB_COMPLETION_INDEX=1"});
  args.insert(args.begin() + 2, atelierBinary().string());
  const ProcessResult indexed = runProcess(args, 300);
  std::vector<std::string> shard1 = cartesian("indexed2");
  shard1.insert(shard1.end(), {"--shard", "2/3"});
  EXPECT_EQ(events(indexed.out).size(), events(atelier(shard1).out).size());
}

// "ms" is the job's own cost (render, readback, encode: each given too), not the time since the
// batch began: the jobs' costs cannot add up to more than the workers' time (before: 12 jobs
// summed to several times the run's length). Every event says when it ended (UTC, ISO 8601).
TEST_F(Batch, EventsCarryEachJobsOwnCostAndATimestamp) {
  std::vector<std::string> args = cartesian("timed");
  args.insert(args.end(), {"--workers", "1"});
  const ProcessResult r = atelier(args);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  json summary;
  const std::vector<json> e = events(r.out, &summary);
  ASSERT_EQ(e.size(), 12u);
  double sum = 0;
  for (const json& j : e) {
    ASSERT_TRUE(j["ms"].is_number()) << j;
    EXPECT_GT(j["render_ms"].get<double>(), 0) << j;
    EXPECT_NEAR(j["ms"].get<double>(),
                j["render_ms"].get<double>() + j["readback_ms"].get<double>() +
                    j["encode_ms"].get<double>(),
                0.05)
        << j;
    EXPECT_GE(j["queue_ms"].get<double>(), 0) << j;
    const std::string time = j["time"].get<std::string>();
    EXPECT_EQ(time.size(), 24u) << time;  // 2026-12-20T00:21:07.123Z
    EXPECT_EQ(time.substr(10, 1), "T") << time;
    EXPECT_EQ(time.back(), 'Z') << time;
    sum += j["ms"].get<double>();
  }
  // One worker: its jobs' own costs fit in the run's wall time (the encoder overlaps renders,
  // so allow the encode time twice over).
  EXPECT_LT(sum, summary["seconds"].get<double>() * 1000 * 2) << r.out;
}

// Globs as a catalogue needs them: a folder means every model below it, names match in any
// case, braces give alternatives, files that are not models (a glTF's .bin and textures,
// notes) are skipped and counted instead of imported (before, `assets/**/*` tried to import
// them, and a .bin hung the batch), a glob that matches nothing among others is a warning,
// and {source_ext} tells duck.dae from duck.zae.
TEST_F(Batch, GlobsSkipWhatIsNotAModelAndMatchLikeAShell) {
  const fs::path assets = dir / "assets";
  fs::create_directories(assets / "sub");
  fs::copy_file(samplePath("knot.obj"), assets / "KNOT.OBJ");
  fs::copy_file(samplePath("gear.obj"), assets / "sub/gear.obj");
  fs::copy_file(samplePath("crate.bin"), assets / "sub/crate.bin");
  fs::copy_file(samplePath("crate.png"), assets / "tex.png");
  std::ofstream(assets / "readme.txt") << "not a model\n";
  const auto run = [&](const std::vector<std::string>& models, const std::string& out) {
    std::vector<std::string> args = {"batch"};
    for (const std::string& m : models) args.insert(args.end(), {"--models", m});
    args.insert(args.end(),
                {"--size", "32x32", "-o", (dir / out).string() + "/{model}.{source_ext}.{ext}",
                 "--json", "--force"});
    return atelier(args);
  };
  const auto outputs = [&](const ProcessResult& r) {
    std::set<std::string> names;
    for (const json& j : events(r.out))
      names.insert(fs::path(j["output"].get<std::string>()).filename().string());
    return names;
  };
  const std::set<std::string> both = {"KNOT.obj.png", "gear.obj.png"};
  const ProcessResult folder = run({assets.string()}, "folder");
  ASSERT_EQ(folder.exitCode, 0) << folder.err;
  EXPECT_EQ(outputs(folder), both);
  EXPECT_NE(folder.err.find("skipped 3 matched files that are not a model format"),
            std::string::npos)
      << folder.err;
  const ProcessResult anyCase = run({(assets / "**/*.obj").string()}, "case");
  EXPECT_EQ(outputs(anyCase), both) << anyCase.err;
  const ProcessResult braces = run({(assets / "**/*.{obj,bin}").string()}, "braces");
  EXPECT_EQ(outputs(braces), both) << braces.err;
  EXPECT_NE(braces.err.find("skipped 1 matched file that is not"), std::string::npos) << braces.err;
  const ProcessResult oneEmpty =
      run({(assets / "*.obj").string(), (assets / "none/*.fbx").string()}, "one-empty");
  EXPECT_EQ(oneEmpty.exitCode, 0) << oneEmpty.err;
  EXPECT_EQ(outputs(oneEmpty), std::set<std::string>{"KNOT.obj.png"});
  EXPECT_NE(oneEmpty.err.find("warning: no model file matches"), std::string::npos) << oneEmpty.err;
  const ProcessResult allEmpty = run({(assets / "none/*.fbx").string()}, "all-empty");
  EXPECT_EQ(allEmpty.exitCode, 2);
  EXPECT_NE(allEmpty.err.find("no model file matches"), std::string::npos) << allEmpty.err;
}

// A model that imports with warnings (here its .mtl is missing, so it renders plain grey):
// its events carry them, the summary counts the jobs, plain mode prints them once, and
// --strict fails those jobs and writes nothing (before: silent successes).
TEST_F(Batch, ImportWarningsAreReportedAndStrictFailsThem) {
  std::ofstream(dir / "lost.obj") << "mtllib missing.mtl\nusemtl red\nv 0 0 0\nv 1 0 0\nv 0 1 0\n"
                                     "f 1 2 3\n";
  const auto run = [&](const std::vector<std::string>& extra, const std::string& out) {
    std::vector<std::string> args = {
        "batch",    "--models",  (dir / "lost.obj").string(),
        "--styles", "phong,cel", "--size",
        "32x32",    "-o",        (dir / out).string() + "/{style}.png"};
    args.insert(args.end(), extra.begin(), extra.end());
    return atelier(args);
  };
  const ProcessResult r = run({"--json"}, "warned");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  json summary;
  const std::vector<json> e = events(r.out, &summary);
  ASSERT_EQ(e.size(), 2u);
  for (const json& j : e) {
    EXPECT_EQ(j["status"], "done");
    ASSERT_TRUE(j["warnings"].is_array()) << j;
    EXPECT_NE(j["warnings"][0].get<std::string>().find("missing.mtl"), std::string::npos) << j;
  }
  EXPECT_EQ(summary["warned"], 2);
  const ProcessResult plain = run({}, "plain");
  EXPECT_EQ(plain.exitCode, 0);
  const std::string needle = "warning: ";
  std::size_t count = 0;
  for (std::size_t at = plain.err.find(needle); at != std::string::npos;
       at = plain.err.find(needle, at + 1))
    ++count;
  EXPECT_EQ(count, 1u) << "once per model: " << plain.err;
  const ProcessResult strict = run({"--json", "--strict"}, "strict");
  EXPECT_EQ(strict.exitCode, 7) << strict.err;
  for (const json& j : events(strict.out)) {
    EXPECT_EQ(j["status"], "failed") << j;
    EXPECT_NE(j["error"].get<std::string>().find("--strict"), std::string::npos) << j;
  }
  EXPECT_FALSE(fs::exists(dir / "strict"));
}

// Batch imports in sandboxed processes by default: a file whose import would take far longer
// than --import-timeout (writeSlowImportObj: seconds in Assimp's vertex joining) fails its
// job at the timeout and the batch goes on (before, in-process, it waited the import out).
TEST_F(Batch, AnImportPastTheTimeoutFailsItsJobAndTheBatchGoesOn) {
  writeSlowImportObj(dir / "slow.obj");
  const auto start = std::chrono::steady_clock::now();
  const ProcessResult r =
      atelier({"batch", "--models", (dir / "slow.obj").string(), "--models",
               samplePath("knot.obj").string(), "--size", "32x32", "--import-timeout", "500", "-o",
               (dir / "out").string() + "/{name}.png", "--json"});
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(r.exitCode, 7) << r.err;
  std::map<std::string, json> byName;
  for (const json& j : events(r.out)) byName[fs::path(j["model"].get<std::string>()).stem()] = j;
  EXPECT_EQ(byName["slow"]["status"], "failed");
  EXPECT_NE(byName["slow"]["error"].get<std::string>().find("took longer than 0.5 s"),
            std::string::npos)
      << byName["slow"];
  EXPECT_EQ(byName["knot"]["status"], "done");
  EXPECT_LT(seconds, 30) << "the import was waited out";
}

TEST_F(Batch, ProgressLinesTemplatesAndCollisions) {
  // Not a terminal: plain progress lines on stderr, the last with the totals.
  std::vector<std::string> args = cartesian("out");
  args.pop_back();  // no --json
  const ProcessResult r = atelier(args);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.err.find("atelier batch: 12/12 images"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find('\r'), std::string::npos) << "terminal control codes in a log";
  // Two jobs on one path: refused before anything is rendered.
  const ProcessResult clash =
      atelier({"batch", "--models", (sourceDir() / "samples").string() + "/*.obj", "--styles",
               "phong,cel", "-o", (dir / "clash").string() + "/{model}.png"});
  EXPECT_EQ(clash.exitCode, 2);
  EXPECT_NE(clash.err.find("would both write"), std::string::npos) << clash.err;
  EXPECT_FALSE(fs::exists(dir / "clash"));
  const ProcessResult unknown = atelier({"batch", "--models", samplePath("knot.obj").string(), "-o",
                                         (dir / "x").string() + "/{colour}.png"});
  EXPECT_EQ(unknown.exitCode, 2);
  EXPECT_NE(unknown.err.find("unknown placeholder '{colour}'"), std::string::npos) << unknown.err;
  const ProcessResult padded = atelier({"batch", "--models", samplePath("knot.obj").string(), "-o",
                                        (dir / "pad").string() + "/{name}-{index:04}.webp", "-q"});
  EXPECT_EQ(padded.exitCode, 0) << padded.err;
  EXPECT_TRUE(fs::exists(dir / "pad/knot-0000.webp"));
}

// Every flag of a single render (parameters, light, lens) applies to each job of a batch: the
// batch's image is the one `atelier render` makes with the same flags, byte for byte.
TEST_F(Batch, TheJobFlagsOfRenderApplyToEveryJob) {
  const std::vector<std::string> flags = {"--param",         "shade_color=#aa2244",
                                          "--light-azimuth", "60",
                                          "--ambient",       "0.05",
                                          "--fov",           "25",
                                          "--size",          "80x64",
                                          "--background",    "#336699"};
  std::vector<std::string> batch = {
      "batch", "--models", samplePath("knot.obj").string(),  "--styles", "cel", "--views",
      "iso",   "-o",       (dir / "b-{style}.png").string(), "-q"};
  batch.insert(batch.end(), flags.begin(), flags.end());
  ASSERT_EQ(atelier(batch).exitCode, 0);
  std::vector<std::string> render = {
      "render", samplePath("knot.obj").string(), "--style", "cel", "--view", "iso",
      "-o",     (dir / "r.png").string(),        "-q"};
  render.insert(render.end(), flags.begin(), flags.end());
  ASSERT_EQ(atelier(render).exitCode, 0);
  EXPECT_EQ(fileBytes(dir / "b-cel.png"), fileBytes(dir / "r.png"));
  // And they do change the image: the default flags give another one.
  ASSERT_EQ(
      atelier({"batch", "--models", samplePath("knot.obj").string(), "--styles", "cel", "--views",
               "iso", "--size", "80x64", "-o", (dir / "d-{style}.png").string(), "-q"})
          .exitCode,
      0);
  EXPECT_NE(fileBytes(dir / "d-cel.png"), fileBytes(dir / "r.png"));
}

// The mean of the non-background pixels' channels (background white).
std::array<double, 3> modelMean(const Image& image) {
  std::array<double, 3> sum{};
  int n = 0;
  for (std::size_t i = 0; i + 3 < image.rgba.size(); i += 4) {
    if (image.rgba[i] == 255 && image.rgba[i + 1] == 255 && image.rgba[i + 2] == 255) continue;
    for (int c = 0; c < 3; ++c) sum[c] += image.rgba[i + c];
    ++n;
  }
  for (double& v : sum) v /= std::max(n, 1);
  return sum;
}

// A manifest's "environment" is a file beside the manifest (like its models), read once; a
// missing one refuses the manifest naming its line.
TEST_F(Batch, AManifestJobLightsPbrWithItsEnvironmentFile) {
  const auto hdr = uniformHdrFile(64, 32, 250, 40, 30, 129);  // red light
  std::ofstream(dir / "red.hdr", std::ios::binary)
      .write(reinterpret_cast<const char*>(hdr.data()), static_cast<std::streamsize>(hdr.size()));
  const std::string knot = samplePath("knot.obj").string();
  const json base = {{"model", knot}, {"style", "pbr"}, {"width", 64}, {"height", 64}};
  json red = base, plain = base, red2 = base;
  red["environment"] = "red.hdr";
  red["output"] = "out/red.png";
  red2["environment"] = "red.hdr";
  red2["camera"] = {{"view", "top"}};
  red2["output"] = "out/red-top.png";
  plain["output"] = "out/plain.png";
  std::ofstream(dir / "env.jsonl") << red.dump() << "\n"
                                   << plain.dump() << "\n"
                                   << red2.dump() << "\n";
  const ProcessResult r = atelier({"batch", (dir / "env.jsonl").string(), "--json"});
  ASSERT_EQ(r.exitCode, 0) << r.err << r.out;
  const auto redMean = modelMean(decodeImage(fileBytes(dir / "out/red.png")));
  const auto plainMean = modelMean(decodeImage(fileBytes(dir / "out/plain.png")));
  // The studio is neutral grey; the red room tints the model red (by far more than noise).
  EXPECT_GT(redMean[0] - redMean[2], plainMean[0] - plainMean[2] + 20)
      << redMean[0] << " " << redMean[2] << " vs " << plainMean[0] << " " << plainMean[2];
  EXPECT_TRUE(fs::exists(dir / "out/red-top.png"));

  json missing = base;
  missing["environment"] = "nowhere.hdr";
  missing["output"] = "out/missing.png";
  std::ofstream(dir / "missing.jsonl") << plain.dump() << "\n" << missing.dump() << "\n";
  const ProcessResult bad = atelier({"batch", (dir / "missing.jsonl").string(), "--force"});
  EXPECT_EQ(bad.exitCode, 2) << bad.err;
  EXPECT_NE(bad.err.find("manifest line 2: environment nowhere.hdr"), std::string::npos) << bad.err;
  EXPECT_EQ(std::count(bad.err.begin(), bad.err.end(), '\n'), 1) << bad.err;
}

}  // namespace
}  // namespace atelier::test
