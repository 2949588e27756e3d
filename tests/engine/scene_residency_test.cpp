// The scenes a render worker keeps GPU copies of, as logic.
#include <gtest/gtest.h>

#include <vector>

#include "atelier/core/scene.hpp"
#include "atelier/service/scene_residency.hpp"

namespace atelier::engine {
namespace {

std::shared_ptr<const Scene> sphere(int rings) {
  return makeSphereScene(rings, 8);
}

TEST(SceneResidency, KeepsTheMostRecentWithinTheCountAndTheBytes) {
  const auto a = sphere(4), b = sphere(5), c = sphere(6);
  SceneResidency byCount(2, std::size_t{1} << 30);
  EXPECT_TRUE(byCount.use(a).empty());
  EXPECT_TRUE(byCount.use(b).empty());
  EXPECT_TRUE(byCount.use(a).empty());  // a again: now b is the oldest
  EXPECT_EQ(byCount.use(c), std::vector<std::uint64_t>{b->id});
  EXPECT_EQ(byCount.size(), 2u);

  SceneResidency byBytes(16, a->bytes() + b->bytes());
  EXPECT_TRUE(byBytes.use(a).empty());
  EXPECT_TRUE(byBytes.use(b).empty());
  EXPECT_EQ(byBytes.use(c), (std::vector<std::uint64_t>{a->id, b->id}));
  EXPECT_EQ(byBytes.bytes(), c->bytes());
}

TEST(SceneResidency, TheSceneAboutToBeDrawnIsKeptWhateverItsSize) {
  const auto big = sphere(64);
  SceneResidency r(16, 1);
  EXPECT_TRUE(r.use(big).empty());
  EXPECT_EQ(r.size(), 1u);
  EXPECT_EQ(r.clear(), std::vector<std::uint64_t>{big->id});
  EXPECT_EQ(r.bytes(), 0u);
}

}  // namespace
}  // namespace atelier::engine
