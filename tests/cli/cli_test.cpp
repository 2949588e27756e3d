// The `atelier` executable as a user runs it: exit codes, one-line errors, no partial output.
#include <gtest/gtest.h>

#include <algorithm>

#include <cstdlib>
#include <fstream>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_fixture.hpp"
#include "gltf_writer.hpp"
#include "image_compare.hpp"
#include "run_process.hpp"
#include "slow_import.hpp"
#include "test_paths.hpp"

namespace atelier::test {
namespace {

namespace fs = std::filesystem;

class Cli : public CliFixture {
 protected:
  static void SetUpTestSuite() {
    // Headless means headless: no window system may be needed.
    unsetenv("DISPLAY");
    unsetenv("WAYLAND_DISPLAY");
  }
  // A failure prints exactly one line on stderr, prefixed, and no output file exists.
  void expectCleanFailure(const ProcessResult& r, int code, const std::string& mentions,
                          const fs::path& output) {
    EXPECT_FALSE(r.signaled) << "crashed with signal " << r.signal;
    EXPECT_EQ(r.exitCode, code) << r.err;
    EXPECT_EQ(r.err.rfind("atelier: error: ", 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(mentions), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(output)) << "output left behind";
    for (const auto& e : fs::directory_iterator(output.parent_path()))
      EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  }
};

TEST_F(Cli, HelpEverywhere) {
  ProcessResult r = atelier({"--help"});
  EXPECT_EQ(r.exitCode, 0);
  EXPECT_NE(r.out.find("render"), std::string::npos);
  EXPECT_NE(r.out.find("info"), std::string::npos);
  r = atelier({"render", "--help"});
  EXPECT_EQ(r.exitCode, 0);
  for (const char* flag : {"--size", "--azimuth", "--elevation", "--distance", "--eye", "--target",
                           "--up", "--fov", "--ortho", "--background", "--samples", "--style"})
    EXPECT_NE(r.out.find(flag), std::string::npos) << flag;
  r = atelier({"info", "--help"});
  EXPECT_EQ(r.exitCode, 0);
  EXPECT_NE(r.out.find("--gl"), std::string::npos);
}

TEST_F(Cli, UsageErrorsExitTwo) {
  EXPECT_EQ(atelier({}).exitCode, 2);
  EXPECT_EQ(atelier({"paint"}).exitCode, 2);
  const fs::path out = dir / "out.png";
  const std::string model = samplePath("knot.obj").string();
  expectCleanFailure(atelier({"render", model}), 2, "--output", dir / "none.png");
  expectCleanFailure(atelier({"render", model, "-o", out.string(), "--size", "800"}), 2, "size",
                     out);
  expectCleanFailure(atelier({"render", model, "-o", out.string(), "--size", "9000x10"}), 2, "8192",
                     out);
  expectCleanFailure(atelier({"render", model, "-o", out.string(), "--samples", "0"}), 2, "samples",
                     out);
  expectCleanFailure(atelier({"render", model, "-o", out.string(), "--fov", "0"}), 2, "fov", out);
  expectCleanFailure(atelier({"render", model, "-o", out.string(), "--background", "teal"}), 2,
                     "background", out);
  expectCleanFailure(atelier({"render", model, "-o", out.string(), "--eye", "1,2"}), 2, "x,y,z",
                     out);
  expectCleanFailure(atelier({"render", model, "-o", out.string(), "--style", "cubism"}), 2,
                     "unknown style 'cubism'", out);
  expectCleanFailure(atelier({"render", model, "-o", out.string(), "--gpu", "99"}), 2,
                     "device 99 does not exist", out);
  expectCleanFailure(atelier({"render", model, "-o", out.string()}, {"ATELIER_EGL_DEVICE=abc"}), 2,
                     "ATELIER_EGL_DEVICE", out);
}

TEST_F(Cli, RendersAPngOfTheRequestedSize) {
  const fs::path out = dir / "knot.png";
  const ProcessResult r =
      atelier({"render", samplePath("knot.obj").string(), "-o", out.string(), "--size", "300x200",
               "--azimuth", "45", "--background", "#202040"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  const Image img = readPng(out);
  EXPECT_EQ(img.width, 300);
  EXPECT_EQ(img.height, 200);
  EXPECT_EQ(img.pixel(0, 0)[2], 0x40);  // background colour in the corner
  EXPECT_EQ(img.pixel(0, 0)[3], 255);
}

// ATELIER_PROFILE=1 times every pass, the passes' own draw included (its timer once held a
// reference to a temporary name and aborted the process).
TEST_F(Cli, ProfilingTimesEveryPassWithThePasses) {
  const fs::path out = dir / "knot.png";
  const ProcessResult r = atelier({"render", samplePath("knot.obj").string(), "-o", out.string(),
                                   "--size", "64x64", "--passes", "depth,normal,mask,id,material"},
                                  {"ATELIER_PROFILE=1"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.err.find("pass phong.frag"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("pass aov.frag"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(dir / "knot.id.png"));
}

// --up-axis turns a model whose file has no up axis (STL, PLY, many OBJ): a pyramid standing on
// its base along +Z lies on its side by default (seen from the front: its square base), stands
// with --up-axis z (apex up) and hangs with -z (apex down). Rows of the silhouette near the
// top and the bottom tell which.
TEST_F(Cli, UpAxisStandsAZUpModelUp) {
  std::ofstream(dir / "pyramid.obj") << "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nv 0 0 4\n"
                                        "f 1 4 3 2\nf 1 2 5\nf 2 3 5\nf 3 4 5\nf 4 1 5\n";
  struct Shape {
    double aspect;            // silhouette height / width
    double topToBottomWidth;  // silhouette width in the top tenth / in the bottom tenth
  };
  const auto shape = [&](const std::string& axis) {
    const fs::path out = dir / ("pyramid-" + axis + ".png");
    std::vector<std::string> args = {"render",       (dir / "pyramid.obj").string(),
                                     "-o",           out.string(),
                                     "--size",       "200x200",
                                     "--view",       "front",
                                     "--background", "transparent"};
    if (!axis.empty()) args.insert(args.end(), {"--up-axis", axis});
    const ProcessResult r = atelier(args);
    EXPECT_EQ(r.exitCode, 0) << r.err;
    const Image img = readPng(out);
    int top = img.height, bottom = -1, left = img.width, right = -1;
    std::vector<int> rowWidth(static_cast<std::size_t>(img.height), 0);
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x)
        if (img.pixel(x, y)[3] > 128) {
          top = std::min(top, y), bottom = std::max(bottom, y);
          left = std::min(left, x), right = std::max(right, x);
          ++rowWidth[static_cast<std::size_t>(y)];
        }
    const int band = std::max(1, (bottom - top) / 10);
    double topWidth = 0, bottomWidth = 0;
    for (int i = 0; i < band; ++i) {
      topWidth += rowWidth[static_cast<std::size_t>(top) + static_cast<std::size_t>(i)];
      bottomWidth += rowWidth[static_cast<std::size_t>(bottom) - static_cast<std::size_t>(i)];
    }
    return Shape{double(bottom - top + 1) / (right - left + 1), topWidth / bottomWidth};
  };
  const Shape lying = shape(""), standing = shape("z"), hanging = shape("-z");
  EXPECT_NEAR(lying.aspect, 1.0, 0.1) << "the base, seen from below its apex";
  // A 2-wide, 4-tall pyramid in perspective: about 2:1, apex a point.
  EXPECT_GT(standing.aspect, 1.6);
  EXPECT_LT(standing.topToBottomWidth, 0.3) << "apex up";
  EXPECT_GT(hanging.aspect, 1.6);
  EXPECT_GT(hanging.topToBottomWidth, 3.0) << "apex down";
  EXPECT_NEAR(shape("+y").aspect, lying.aspect, 1e-9);

  const ProcessResult bad = atelier({"render", (dir / "pyramid.obj").string(), "-o",
                                     (dir / "bad.png").string(), "--up-axis", "w"});
  expectCleanFailure(bad, 2, "unknown up axis 'w'", dir / "bad.png");
}

TEST_F(Cli, WritesTheFormatItsExtensionNamesAndStdout) {
  const std::string knot = samplePath("knot.obj").string();
  const fs::path png = dir / "knot.png", webp = dir / "knot.webp", jpg = dir / "knot.jpg";
  for (const fs::path& out : {png, webp, jpg})
    ASSERT_EQ(atelier({"render", knot, "-o", out.string(), "--size", "120x90"}).exitCode, 0);
  const auto bytes = [](const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  EXPECT_EQ(bytes(png).substr(1, 3), "PNG");
  EXPECT_EQ(bytes(webp).substr(8, 4), "WEBP");
  EXPECT_EQ(bytes(jpg).substr(0, 2), "\xFF\xD8");
  // -o - writes the same bytes to stdout (PNG unless --format says otherwise).
  const ProcessResult toStdout = atelier({"render", knot, "-o", "-", "--size", "120x90"});
  ASSERT_EQ(toStdout.exitCode, 0) << toStdout.err;
  EXPECT_EQ(toStdout.out, bytes(png));
  EXPECT_FALSE(fs::exists(fs::current_path() / "-")) << "a file named '-' was written";
  const ProcessResult webpOut =
      atelier({"render", knot, "-o", "-", "--format", "webp", "--size", "120x90"});
  EXPECT_EQ(webpOut.out, bytes(webp));
}

TEST_F(Cli, UnknownOrConflictingFormatsAreUsageErrors) {
  const std::string knot = samplePath("knot.obj").string();
  const fs::path tif = dir / "knot.tif";
  expectCleanFailure(atelier({"render", knot, "-o", tif.string()}), 2,
                     "unknown image extension '.tif'", tif);
  const fs::path png = dir / "knot.png";
  expectCleanFailure(atelier({"render", knot, "-o", png.string(), "--format", "webp"}), 2,
                     "does not match --format", png);
  expectCleanFailure(atelier({"render", knot, "-o", png.string(), "--quality", "80"}), 2,
                     "quality applies to webp and jpeg", png);
  const fs::path jpg = dir / "knot.jpg";
  expectCleanFailure(atelier({"render", knot, "-o", jpg.string(), "--quality", "0"}), 2,
                     "out of range", jpg);
}

TEST_F(Cli, BadModelsExitThreeAndLeaveNothing) {
  const fs::path out = dir / "out.png";
  expectCleanFailure(atelier({"render", (dir / "missing.obj").string(), "-o", out.string()}), 3,
                     "missing.obj: no such file", out);
  const fs::path corrupt = dir / "corrupt.glb";
  std::ofstream(corrupt) << "glTF\x02garbage that is not a binary glTF";
  expectCleanFailure(atelier({"render", corrupt.string(), "-o", out.string()}), 3, "corrupt.glb",
                     out);
  const fs::path empty = dir / "empty.obj";
  std::ofstream(empty) << "";
  expectCleanFailure(atelier({"render", empty.string(), "-o", out.string()}), 3, "empty.obj", out);
}

TEST_F(Cli, FailureKeepsAnExistingOutputFile) {
  const fs::path out = dir / "keep.png";
  std::ofstream(out) << "previous";
  const ProcessResult r = atelier({"render", (dir / "missing.obj").string(), "-o", out.string()});
  EXPECT_EQ(r.exitCode, 3);
  std::ifstream in(out);
  std::string text;
  in >> text;
  EXPECT_EQ(text, "previous");
}

TEST_F(Cli, UnwritableOutputExitsSix) {
  const fs::path out = dir / "no-such-dir" / "out.png";
  const ProcessResult r =
      atelier({"render", samplePath("knot.obj").string(), "-o", out.string(), "--size", "64x64"});
  EXPECT_EQ(r.exitCode, 6) << r.err;
  EXPECT_NE(r.err.find("no-such-dir/out.png"), std::string::npos) << r.err;
}

TEST_F(Cli, InfoDescribesModelAndDriver) {
  ProcessResult r = atelier({"info", samplePath("crate.gltf").string()});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("triangles:  12"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("1 found, 0 missing"), std::string::npos) << r.out;
  r = atelier({"info", "--json", samplePath("gear.obj").string()});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("\"triangles\":"), std::string::npos);
  r = atelier({"info", "--gl"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("renderer:"), std::string::npos);
  EXPECT_NE(r.out.find("Core Profile"), std::string::npos) << r.out;
  EXPECT_EQ(atelier({"info"}).exitCode, 2);
}

// The clips, skins and morph targets a file holds are listed (text and JSON): Assimp's own
// samples, and a generated clip whose name carries a terminal escape (replaced, never printed).
TEST_F(Cli, InfoListsAnimationsSkinsAndMorphTargets) {
  const std::string models = "/usr/share/assimp/models/glTF2/";
  ProcessResult r = atelier({"info", "--json", models + "simple_skin/simple_skin.gltf"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  nlohmann::json d = nlohmann::json::parse(r.out);
  ASSERT_EQ(d["animations"].size(), 1u) << r.out;
  EXPECT_NEAR(d["animations"][0]["duration_s"].get<double>(), 5.5, 1e-6);
  EXPECT_EQ(d["animations"][0]["channels"], 1);
  EXPECT_EQ(d["skins"]["meshes"], 1);
  EXPECT_EQ(d["skins"]["joints"], 2);
  EXPECT_EQ(d["morph_targets"], 0);
  r = atelier({"info", "--json",
               models + "glTF-Sample-Models/AnimatedMorphCube-glTF/AnimatedMorphCube.gltf"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  d = nlohmann::json::parse(r.out);
  ASSERT_EQ(d["animations"].size(), 1u) << r.out;
  EXPECT_EQ(d["animations"][0]["name"], "Square");
  EXPECT_EQ(d["animations"][0]["morph_channels"], 1);
  EXPECT_EQ(d["morph_targets"], 2);
  r = atelier({"info", "--json", samplePath("knot.obj").string()});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["animations"], nlohmann::json::array());

  // One triangle and a one-second translation clip, its name with ESC [ 3 1 m in it.
  GltfBuilder clip;
  const int node = clip.addObject(makeQuad(), -1);
  clip.addTranslationClip("walk\x1b[31m", node, {0, 1}, {glm::vec3(0), glm::vec3(1, 0, 0)});
  clip.write(dir / "clip.gltf");
  r = atelier({"info", (dir / "clip.gltf").string()});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(r.out.find('\x1b'), std::string::npos) << "no escape reaches the terminal";
  EXPECT_NE(r.out.find("animations: 1 (rendered in the rest pose)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("  walk?[31m: 1.000 s, 1 channels"), std::string::npos) << r.out;
  r = atelier({"info", "--json", (dir / "clip.gltf").string()});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["animations"][0]["name"], "walk?[31m");
}

// spider.obj (assimp-testmodels) names its textures ".\\SpiderTex.jpg": all must resolve.
// --require-gpu refuses a CPU rasteriser at start-up with one line saying why (a GPU node
// without its driver's EGL would otherwise serve from llvmpipe, Ready and slow).
TEST_F(Cli, RequireGpuRefusesASoftwareRenderer) {
  const ProcessResult gl = atelier({"info", "--gl"});
  ASSERT_EQ(gl.exitCode, 0) << gl.err;
  if (gl.out.find("software:  yes") == std::string::npos)
    GTEST_SKIP() << "a GPU renders here: --require-gpu serves (the device check covers it)";
  const ProcessResult r = atelier({"serve", "--require-gpu", "--port", "0", "--no-warmup"});
  EXPECT_EQ(r.exitCode, 4) << r.err;
  EXPECT_NE(r.err.find("--require-gpu: OpenGL renders on the CPU here (llvmpipe"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

TEST_F(Cli, BackslashTexturePathsResolve) {
  const fs::path spider = "/usr/share/assimp/models/OBJ/spider.obj";
  if (!fs::exists(spider))
    GTEST_SKIP() << "assimp-testmodels not installed (scripts/install-deps.sh)";
  const ProcessResult r = atelier({"info", spider.string()});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("5 found, 0 missing"), std::string::npos) << r.out;
}

// --isolate imports in a sandboxed process: the same image, and a file that would hang the
// importer ends at --import-timeout with the usual exit code for a bad model.
TEST_F(Cli, IsolatedImportsRenderTheSameAndTimeOut) {
  const fs::path plain = dir / "plain.png", isolated = dir / "isolated.png";
  const std::string model = samplePath("crate.gltf").string();
  ASSERT_EQ(atelier({"render", model, "-o", plain.string(), "--size", "64x48"}).exitCode, 0);
  const ProcessResult r =
      atelier({"render", model, "-o", isolated.string(), "--size", "64x48", "--isolate"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  std::ifstream a(plain, std::ios::binary), b(isolated, std::ios::binary);
  EXPECT_TRUE(std::string((std::istreambuf_iterator<char>(a)), {}) ==
              std::string((std::istreambuf_iterator<char>(b)), {}))
      << "the isolated import rendered another image";
  const fs::path slow = dir / "slow.obj";
  writeSlowImportObj(slow);
  const ProcessResult t = atelier({"render", slow.string(), "-o", (dir / "q.png").string(),
                                   "--isolate", "--import-timeout", "500"});
  EXPECT_EQ(t.exitCode, 3) << t.err;
  EXPECT_NE(t.err.find("import took longer than 0.5 s"), std::string::npos) << t.err;
  EXPECT_FALSE(fs::exists(dir / "q.png"));
}

}  // namespace
}  // namespace atelier::test
