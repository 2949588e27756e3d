// A model's content key (Scene::sources, contentKeyOf): it covers every file the import read or
// looked for, and nothing else: not where the files live, not their dates, not the model's name.
#include <gtest/gtest.h>

#include <fstream>
#include <thread>

#include "atelier/core/scene.hpp"
#include "atelier/core/source_files.hpp"
#include "atelier/import/scene_import.hpp"
#include "test_paths.hpp"

namespace atelier {
namespace {

namespace fs = std::filesystem;

// A copy of samples/crate.gltf (with its .bin and .png) in a folder of its own.
fs::path copyCrate(const std::string& folder) {
  fs::path dir = test::processOutputDir("content-key") / folder;
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (const char* name : {"crate.gltf", "crate.bin", "crate.png"})
    fs::copy_file(test::samplePath(name), dir / name);
  return dir;
}

void append(const fs::path& file, const std::string& bytes) {
  std::ofstream(file, std::ios::binary | std::ios::app) << bytes;
}

std::vector<std::string> pathsOf(const Scene& s) {
  std::vector<std::string> out;
  for (const SourceFile& f : s.sources) out.push_back(f.path + (f.found ? "" : " (missing)"));
  return out;
}

TEST(ContentKey, CoversTheModelItsBufferAndItsTexture) {
  const auto scene = loadScene(copyCrate("a") / "crate.gltf");
  EXPECT_EQ(pathsOf(*scene), (std::vector<std::string>{"crate.gltf", "crate.bin", "crate.png"}));
  for (const SourceFile& f : scene->sources) EXPECT_EQ(f.sha256.size(), 64u) << f.path;
  EXPECT_EQ(scene->contentKey, contentKeyOf(scene->sources));
  EXPECT_TRUE(sourcesUnchanged(scene->source, scene->sources));
}

TEST(ContentKey, IsTheSameForACopyElsewhereWithNewDatesAndAnotherName) {
  const auto a = loadScene(copyCrate("b1") / "crate.gltf");
  const fs::path other = copyCrate("b2/deeper");
  fs::rename(other / "crate.gltf", other / "renamed.gltf");
  fs::last_write_time(other / "crate.png",
                      fs::file_time_type::clock::now() - std::chrono::hours(48));
  const auto b = loadScene(other / "renamed.gltf");
  EXPECT_EQ(a->contentKey, b->contentKey);
}

TEST(ContentKey, ChangesWithTheTextureOrTheBufferAlone) {
  const fs::path dir = copyCrate("c");
  const auto before = loadScene(dir / "crate.gltf");
  append(dir / "crate.png", "trailing bytes");  // the PNG still decodes: only the bytes differ
  EXPECT_FALSE(sourcesUnchanged(before->source, before->sources));
  const auto texture = loadScene(dir / "crate.gltf");
  EXPECT_NE(texture->contentKey, before->contentKey);
  EXPECT_EQ(contentKeyOf(currentSources(before->source, before->sources)), texture->contentKey)
      << "what batch resume computes from a sidecar is what an import computes";
  append(dir / "crate.bin", std::string(4, '\0'));
  EXPECT_NE(loadScene(dir / "crate.gltf")->contentKey, texture->contentKey);
}

TEST(ContentKey, AMissingMaterialLibraryAppearingChangesIt) {
  const fs::path dir = test::processOutputDir("content-key") / "obj";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "box.obj")
      << "mtllib box.mtl\nusemtl red\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  const auto without = loadScene(dir / "box.obj");
  EXPECT_EQ(pathsOf(*without), (std::vector<std::string>{"box.obj", "box.mtl (missing)"}));
  EXPECT_TRUE(sourcesUnchanged(without->source, without->sources));
  std::ofstream(dir / "box.mtl") << "newmtl red\nKd 1 0 0\n";
  EXPECT_FALSE(sourcesUnchanged(without->source, without->sources));
  const auto with = loadScene(dir / "box.obj");
  EXPECT_NE(with->contentKey, without->contentKey);
  EXPECT_EQ(contentKeyOf(currentSources(without->source, without->sources)), with->contentKey);
}

TEST(ContentKey, FilesOutsideTheReadRootAreNeitherReadNorListed) {
  const fs::path dir = test::processOutputDir("content-key") / "escape";
  fs::remove_all(dir / "inner");
  fs::create_directories(dir / "inner");
  std::ofstream(dir / "outside.mtl") << "newmtl red\nKd 1 0 0\n";
  std::ofstream(dir / "inner" / "m.obj")
      << "mtllib ../outside.mtl\nusemtl red\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  ImportOptions options;
  options.readRoot = dir / "inner";
  const auto scene = loadScene(dir / "inner" / "m.obj", options);
  // Assimp falls back to the model's own name for a library it cannot open: that one counts.
  EXPECT_EQ(pathsOf(*scene), (std::vector<std::string>{"m.obj", "m.mtl (missing)"}));
}

}  // namespace
}  // namespace atelier
