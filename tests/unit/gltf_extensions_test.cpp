// The importer's second read of a glTF file (its JSON, for what Assimp drops) on hostile
// files: oversized, truncated, lying .glb chunk lengths, wrong types, out-of-range values and
// deep nesting give defaults or nothing, never a crash or an unbounded read.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>

#include "gltf_extensions.hpp"
#include "test_paths.hpp"

namespace atelier {
namespace {

namespace fs = std::filesystem;

fs::path write(const std::string& name, const std::string& bytes) {
  fs::path p = test::processOutputDir("gltf-extensions") / name;
  std::ofstream(p, std::ios::binary) << bytes;
  return p;
}

// A .glb of one JSON chunk whose header says `chunkLength` (its real length when 0).
std::string glb(const std::string& json, std::uint32_t chunkLength = 0) {
  const std::uint32_t header[5] = {
      0x46546C67u, 2, static_cast<std::uint32_t>(20 + json.size()),
      chunkLength ? chunkLength : static_cast<std::uint32_t>(json.size()), 0x4E4F534Au};
  std::string out(reinterpret_cast<const char*>(header), sizeof header);
  return out + json;
}

const std::string kGood = R"({"asset": {"version": "2.0"}, "materials": [{"name": "m",
  "pbrMetallicRoughness": {"baseColorTexture": {"index": 0, "extensions": {"KHR_texture_transform":
  {"offset": [0.5, 0.25], "scale": [2, 3], "rotation": 0.5, "texCoord": 1}}}},
  "extensions": {"KHR_materials_emissive_strength": {"emissiveStrength": 4}}}]})";

TEST(GltfExtensions, ReadsTransformsAndStrengthFromGltfAndGlb) {
  for (const fs::path& f : {write("good.gltf", kGood), write("good.glb", glb(kGood))}) {
    const auto extras = readGltfMaterialExtras(f);
    ASSERT_EQ(extras.size(), 1u) << f;
    EXPECT_EQ(extras[0].name, "m");
    EXPECT_FLOAT_EQ(extras[0].emissiveStrength, 4.0f);
    const auto& t = extras[0].transforms[static_cast<std::size_t>(MapKind::kBaseColor)];
    ASSERT_TRUE(t.has_value());
    EXPECT_FLOAT_EQ(t->offset.x, 0.5f);
    EXPECT_FLOAT_EQ(t->scale.y, 3.0f);
    EXPECT_FLOAT_EQ(t->rotation, 0.5f);
    EXPECT_EQ(t->texCoord, 1);
  }
}

TEST(GltfExtensions, HostileFilesGiveNothingOrDefaults) {
  // Unreadable: truncated, not JSON, a .glb whose chunk is longer than the file or than the
  // 64 MiB bound (refused before anything is allocated), a .gltf over the bound (sparse).
  EXPECT_TRUE(readGltfMaterialExtras(write("cut.gltf", kGood.substr(0, 120))).empty());
  EXPECT_TRUE(
      readGltfMaterialExtras(write("binary.gltf", std::string("\xff\xfe\x00{", 4))).empty());
  EXPECT_TRUE(readGltfMaterialExtras(write("long-chunk.glb", glb(kGood, 1u << 20))).empty());
  EXPECT_TRUE(readGltfMaterialExtras(write("huge-chunk.glb", glb(kGood, 0xFFFFFFF0u))).empty());
  const fs::path big = write("big.gltf", kGood);
  fs::resize_file(big, (std::uintmax_t{64} << 20) + 1);
  EXPECT_TRUE(readGltfMaterialExtras(big).empty());
  EXPECT_TRUE(readGltfMaterialExtras(write("missing-dir/none.gltf", kGood)).empty());

  // Wrong types and values out of range: each left at its default.
  const std::string wrong = R"({"materials": [3, "x", null, {"name": 7,
    "normalTexture": {"extensions": "KHR_texture_transform"},
    "occlusionTexture": {"extensions": {"KHR_texture_transform": [1, 2]}},
    "emissiveTexture": {"extensions": {"KHR_texture_transform": {"offset": [1e300, 0],
      "scale": ["a", 1], "rotation": 1e30, "texCoord": 9}}},
    "extensions": {"KHR_materials_emissive_strength": {"emissiveStrength": -5}}}]})";
  const auto extras = readGltfMaterialExtras(write("wrong.gltf", wrong));
  ASSERT_EQ(extras.size(), 4u) << "one entry per material, whatever it holds";
  const GltfMaterialExtras& m = extras[3];
  EXPECT_EQ(m.name, "");
  EXPECT_FLOAT_EQ(m.emissiveStrength, 1.0f);
  EXPECT_FALSE(m.transforms[static_cast<std::size_t>(MapKind::kNormal)].has_value());
  EXPECT_FALSE(m.transforms[static_cast<std::size_t>(MapKind::kOcclusion)].has_value());
  const auto& e = m.transforms[static_cast<std::size_t>(MapKind::kEmissive)];
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->offset, glm::vec2(0.0f));
  EXPECT_EQ(e->scale, glm::vec2(1.0f));
  EXPECT_EQ(e->rotation, 0.0f);
  EXPECT_EQ(e->texCoord, -1);
  EXPECT_TRUE(
      readGltfMaterialExtras(write("materials-object.gltf", R"({"materials": {}})")).empty());
}

// Deep nesting (a million arrays) inside a material and outside the materials: parsed and
// dropped without recursion (allocation_budget_test.cpp checks that what lies outside
// "materials" is not kept).
TEST(GltfExtensions, DeepNestingDoesNotCrash) {
  const std::string deep = std::string(1000000, '[') + std::string(1000000, ']');
  const std::string text =
      R"({"meshes": )" + deep + R"(, "materials": [{"name": "n", "extras": )" + deep + "}]}";
  const auto extras = readGltfMaterialExtras(write("deep.gltf", text));
  ASSERT_EQ(extras.size(), 1u);
  EXPECT_EQ(extras[0].name, "n");
}

}  // namespace
}  // namespace atelier
