#include <gtest/gtest.h>

#include <fstream>

#include "test_paths.hpp"
#include "texture_decode.hpp"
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

namespace atelier {
namespace {

// Headers that declare huge images are refused from the header alone, before any pixel
// memory exists: 30000 x 30000 (3.6 GB of RGBA; stb_image itself refuses it) and 16385 x 2
// (past Atelier's side limit, which stb would decode).
std::string refusalOf(const std::string& seed) {
  std::ifstream in(test::sourceDir() / "tests/fuzz/corpus/texture_decode" / seed, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), {});
  EXPECT_GT(bytes.size(), 30u) << seed;
  std::string why;
  const auto image =
      decodeTexture(reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size(), seed, why);
  EXPECT_FALSE(image) << seed;
  return why;
}

TEST(TextureDecode, HugeDeclaredImagesAreRefusedBeforeAllocation) {
  EXPECT_FALSE(refusalOf("declares-30000x30000.png").empty());
  EXPECT_EQ(refusalOf("declares-16385x2.png"), "larger than 16384 pixels on a side");
}

}  // namespace
}  // namespace atelier
