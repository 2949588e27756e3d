#include <gtest/gtest.h>

#include <fstream>

#include "test_paths.hpp"
#include "texture_paths.hpp"

namespace atelier {
namespace {

namespace fs = std::filesystem;

class TexturePaths : public ::testing::Test {
 protected:
  void SetUp() override {
    base = test::processOutputDir("texture-paths");
    fs::remove_all(base);
    model = base / "model";
    fs::create_directories(model / "sub" / "deeper");
    touch(model / "tex.png");
    touch(model / "sub" / "Wood.JPG");
    touch(model / "sub" / "deeper" / "a b.png");
    touch(base / "secret.png");  // outside the model's tree
    fs::create_symlink(base / "secret.png", model / "link.png");
  }
  static void touch(const fs::path& p) { std::ofstream(p) << "x"; }
  std::optional<fs::path> resolve(const std::string& ref) { return resolveTexturePath(model, ref); }

  fs::path base, model;
};

TEST_F(TexturePaths, RelativeAndBackslashPaths) {
  EXPECT_EQ(resolve("tex.png"), fs::canonical(model / "tex.png"));
  EXPECT_EQ(resolve(".\\tex.png"), fs::canonical(model / "tex.png"));  // spider.obj style
  EXPECT_EQ(resolve("sub\\Wood.JPG"), fs::canonical(model / "sub" / "Wood.JPG"));
  EXPECT_EQ(resolve("sub/deeper/a%20b.png"), fs::canonical(model / "sub" / "deeper" / "a b.png"));
}

TEST_F(TexturePaths, AbsolutePathsFallBackToTheFileNameInsideTheTree) {
  EXPECT_EQ(resolve("C:\\Users\\artist\\maps\\tex.png"), fs::canonical(model / "tex.png"));
  EXPECT_EQ(resolve("/home/artist/tex.png"), fs::canonical(model / "tex.png"));
  // Case-insensitive search in subfolders (models authored on Windows).
  EXPECT_EQ(resolve("D:/textures/wood.jpg"), fs::canonical(model / "sub" / "Wood.JPG"));
}

TEST_F(TexturePaths, NeverLeavesTheModelsTree) {
  EXPECT_FALSE(resolve("../secret.png"));
  EXPECT_FALSE(resolve("..\\secret.png"));
  EXPECT_FALSE(resolve((base / "secret.png").string()));
  EXPECT_FALSE(resolve("link.png")) << "a symlink pointing out of the tree was followed";
  EXPECT_FALSE(resolve("sub/../../secret.png"));
  EXPECT_FALSE(resolve("missing.png"));
  EXPECT_FALSE(resolve(""));
  EXPECT_FALSE(resolve(".."));
}

}  // namespace
}  // namespace atelier
