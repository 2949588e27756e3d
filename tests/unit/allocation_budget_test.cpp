#include <gtest/gtest.h>

#include <memory>
#include <new>
#include <vector>

#include <filesystem>
#include <fstream>
#include <string>

#include "allocation_budget.hpp"
#include "gltf_extensions.hpp"
#include "test_paths.hpp"

namespace atelier {
namespace {

TEST(AllocationBudget, EnforcedInAnExecutableThatLinksTheHooks) {
  EXPECT_TRUE(allocationBudgetsEnforced());
}

TEST(AllocationBudget, RefusesAllocationsBeyondTheLimit) {
  AllocationBudget budget(1 << 20);
  std::vector<char> small(100 << 10);  // within budget
  EXPECT_THROW(std::vector<char>(8 << 20), std::bad_alloc);
  EXPECT_TRUE(budget.exceeded());
}

TEST(AllocationBudget, FreedMemoryReturnsToTheBudget) {
  AllocationBudget budget(4 << 20);
  for (int i = 0; i < 50; ++i) std::vector<char> chunk(3 << 20);  // 150 MiB in turn, 3 at once
  EXPECT_FALSE(budget.exceeded());
}

TEST(AllocationBudget, InactiveOutsideItsScope) {
  { AllocationBudget budget(1 << 10); }
  auto big = std::make_unique<char[]>(64 << 20);
  big[0] = 1;
  EXPECT_EQ(big[0], 1);
}

// The second read of a glTF keeps only "materials": a file whose accessors hold 3 million
// numbers (6 MB of text, about 100 MB as a JSON DOM) is read within a 32 MiB budget.
TEST(AllocationBudget, TheGltfExtensionReaderKeepsOnlyTheMaterials) {
  std::string text = R"({"accessors": [)";
  for (int i = 0; i < 3000000; ++i) text += "0,";
  text += R"(0], "materials": [{"name": "kept"}]})";
  const auto file = test::processOutputDir("allocation-budget") / "big-accessors.gltf";
  std::ofstream(file, std::ios::binary) << text;
  text.clear();
  text.shrink_to_fit();
  std::vector<GltfMaterialExtras> extras;
  {
    AllocationBudget budget(32 << 20);
    EXPECT_NO_THROW(extras = readGltfMaterialExtras(file));
    EXPECT_FALSE(budget.exceeded());
  }
  ASSERT_EQ(extras.size(), 1u);
  EXPECT_EQ(extras[0].name, "kept");
}

}  // namespace
}  // namespace atelier
