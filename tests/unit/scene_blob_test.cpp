// The scene blob (an importer process's result): a round trip keeps everything, and no byte
// string, truncated, altered or made up, gets past the reader unless it is a valid scene.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>

#include "atelier/core/error.hpp"
#include "atelier/core/scene.hpp"
#include "atelier/core/scene_blob.hpp"
#include "atelier/import/scene_import.hpp"
#include "test_paths.hpp"

namespace atelier {
namespace {

void expectSameScene(const Scene& a, const Scene& b) {
  EXPECT_EQ(a.source, b.source);
  EXPECT_EQ(a.stats.format, b.stats.format);
  EXPECT_EQ(a.stats.triangles, b.stats.triangles);
  EXPECT_EQ(a.bounds.radius, b.bounds.radius);
  EXPECT_EQ(a.bounds.center, b.bounds.center);
  ASSERT_EQ(a.meshes.size(), b.meshes.size());
  for (std::size_t i = 0; i < a.meshes.size(); ++i) {
    EXPECT_EQ(a.meshes[i].indices, b.meshes[i].indices);
    ASSERT_EQ(a.meshes[i].vertices.size(), b.meshes[i].vertices.size());
    EXPECT_EQ(0, std::memcmp(a.meshes[i].vertices.data(), b.meshes[i].vertices.data(),
                             a.meshes[i].vertices.size() * sizeof(Vertex)));
    EXPECT_EQ(a.meshes[i].material, b.meshes[i].material);
  }
  ASSERT_EQ(a.instances.size(), b.instances.size());
  for (std::size_t i = 0; i < a.instances.size(); ++i)
    EXPECT_EQ(a.instances[i].transform, b.instances[i].transform);
  ASSERT_EQ(a.materials.size(), b.materials.size());
  for (std::size_t i = 0; i < a.materials.size(); ++i) {
    EXPECT_EQ(a.materials[i].name, b.materials[i].name);
    EXPECT_EQ(a.materials[i].baseColor, b.materials[i].baseColor);
    const Material &ma = a.materials[i], &mb = b.materials[i];
    EXPECT_EQ(ma.model, mb.model);
    EXPECT_EQ(ma.metallic, mb.metallic);
    EXPECT_EQ(ma.roughness, mb.roughness);
    EXPECT_EQ(ma.specularColor, mb.specularColor);
    EXPECT_EQ(ma.emissive, mb.emissive);
    EXPECT_EQ(ma.normalScale, mb.normalScale);
    EXPECT_EQ(ma.occlusionStrength, mb.occlusionStrength);
    EXPECT_EQ(ma.alphaCutoff, mb.alphaCutoff);
    EXPECT_EQ(ma.alphaMode, mb.alphaMode);
    EXPECT_EQ(ma.doubleSided, mb.doubleSided);
    EXPECT_EQ(ma.unlit, mb.unlit);
    EXPECT_EQ(ma.heightBump, mb.heightBump);
    for (std::size_t k = 0; k < kMapKinds; ++k) {
      EXPECT_EQ(ma.maps[k].image, mb.maps[k].image);
      EXPECT_EQ(ma.maps[k].uvSet, mb.maps[k].uvSet);
      EXPECT_EQ(ma.maps[k].wrapU, mb.maps[k].wrapU);
      EXPECT_EQ(ma.maps[k].wrapV, mb.maps[k].wrapV);
    }
  }
  ASSERT_EQ(a.textures.size(), b.textures.size());
  for (std::size_t i = 0; i < a.textures.size(); ++i) {
    EXPECT_EQ(a.textures[i].rgba, b.textures[i].rgba);
    EXPECT_EQ(a.textures[i].srgb, b.textures[i].srgb);
  }
  ASSERT_EQ(a.textureReports.size(), b.textureReports.size());
  EXPECT_EQ(a.warnings, b.warnings);
  ASSERT_EQ(a.sources.size(), b.sources.size());
  for (std::size_t i = 0; i < a.sources.size(); ++i) {
    EXPECT_EQ(a.sources[i].path, b.sources[i].path);
    EXPECT_EQ(a.sources[i].found, b.sources[i].found);
    EXPECT_EQ(a.sources[i].bytes, b.sources[i].bytes);
    EXPECT_EQ(a.sources[i].mtimeNs, b.sources[i].mtimeNs);
    EXPECT_EQ(a.sources[i].sha256, b.sources[i].sha256);
  }
  EXPECT_EQ(a.contentKey, b.contentKey);
  ASSERT_EQ(a.animation.clips.size(), b.animation.clips.size());
  for (std::size_t i = 0; i < a.animation.clips.size(); ++i) {
    const AnimationClip &ca = a.animation.clips[i], &cb = b.animation.clips[i];
    EXPECT_EQ(ca.name, cb.name);
    EXPECT_EQ(ca.durationSeconds, cb.durationSeconds);
    EXPECT_EQ(ca.channels, cb.channels);
    EXPECT_EQ(ca.morphChannels, cb.morphChannels);
    EXPECT_EQ(ca.keys, cb.keys);
  }
  EXPECT_EQ(a.animation.unlistedClips, b.animation.unlistedClips);
  EXPECT_EQ(a.animation.skinnedMeshes, b.animation.skinnedMeshes);
  EXPECT_EQ(a.animation.joints, b.animation.joints);
  EXPECT_EQ(a.animation.morphTargets, b.animation.morphTargets);
}

// Assimp's own animated samples (assimp-testmodels): a skin and a morph-target clip.
const char* const kAnimatedSamples[] = {
    "/usr/share/assimp/models/glTF2/simple_skin/simple_skin.gltf",
    "/usr/share/assimp/models/glTF2/glTF-Sample-Models/AnimatedMorphCube-glTF/"
    "AnimatedMorphCube.gltf"};

Error errorOf(std::string_view blob, const SceneBlobLimits& limits = {}) {
  try {
    deserializeScene(blob, limits);
  } catch (const Error& e) {
    return e;
  }
  return Error(ErrorCode::kInternal, "accepted");
}

TEST(SceneBlob, RoundTripKeepsEverySample) {
  for (const char* name : {"knot.obj", "gear.obj", "crate.gltf"}) {
    const auto scene = loadScene(test::samplePath(name));
    const std::string blob = serializeScene(*scene);
    const auto back = deserializeScene(blob);
    expectSameScene(*scene, *back);
    // ATELIER_WRITE_BLOB_SEEDS=DIR writes the blobs as seeds for fuzz_scene_blob.
    if (const char* dir = std::getenv("ATELIER_WRITE_BLOB_SEEDS"))
      std::ofstream(std::filesystem::path(dir) / (std::string(name) + ".blob"), std::ios::binary)
          << blob;
    EXPECT_NE(back->id, scene->id) << "a deserialized scene is a new scene";
  }
  for (const char* path : kAnimatedSamples) {
    const auto scene = loadScene(path);
    ASSERT_FALSE(scene->animation.empty()) << path;
    const std::string blob = serializeScene(*scene);
    expectSameScene(*scene, *deserializeScene(blob));
    if (const char* dir = std::getenv("ATELIER_WRITE_BLOB_SEEDS"))
      std::ofstream(
          std::filesystem::path(dir) / (std::filesystem::path(path).filename().string() + ".blob"),
          std::ios::binary)
          << blob;
  }
}

// The animation summary's bounds: a name with a control character, a duration that is not a
// finite number of seconds in range, more clips than are listed.
TEST(SceneBlob, AnimationSummariesOutOfBoundsAreRefused) {
  const auto base = loadScene(test::samplePath("knot.obj"));
  const auto refused = [&](const auto& change) {
    Scene s = *base;
    change(s);
    return errorOf(serializeScene(s));
  };
  Scene ok = *base;
  ok.animation.clips.push_back({"walk", 1.5, 3, 1, 40});
  ok.animation.skinnedMeshes = 1;
  ok.animation.joints = 12;
  expectSameScene(ok, *deserializeScene(serializeScene(ok)));

  EXPECT_EQ(refused([](Scene& s) {
              s.animation.clips.push_back({"a\x1b[2Jb", 1, 0, 0, 0});
            }).code(),
            ErrorCode::kInvalidModel);
  EXPECT_EQ(refused([](Scene& s) {
              s.animation.clips.push_back({std::string(kMaxClipNameBytes + 1, 'x'), 1, 0, 0, 0});
            }).code(),
            ErrorCode::kInvalidModel);
  for (double d : {-1.0, std::nan(""), kMaxClipSeconds * 2})
    EXPECT_EQ(refused([d](Scene& s) {
                s.animation.clips.push_back({"walk", d, 0, 0, 0});
              }).code(),
              ErrorCode::kInvalidModel)
        << d;
  EXPECT_EQ(refused([](Scene& s) {
              s.animation.clips.assign(kMaxListedClips + 1, AnimationClip{"c", 1, 1, 0, 2});
            }).code(),
            ErrorCode::kInvalidModel);
}

// Names from files reach terminals: C0, DEL and C1 controls become '?', long names are cut.
TEST(PrintableName, ReplacesControlsAndCuts) {
  EXPECT_EQ(printableName("walk"), "walk");
  EXPECT_EQ(printableName("a\x1b[2Jb\n\x7f"), "a?[2Jb??");
  EXPECT_EQ(printableName("x\xc2\x9b"
                          "31m"),
            "x?31m")
      << "U+009B, the 8-bit CSI";
  EXPECT_EQ(printableName("caf\xc3\xa9"), "caf\xc3\xa9") << "UTF-8 letters stay";
  EXPECT_EQ(printableName(std::string(300, 'n')).size(), kMaxClipNameBytes);
  EXPECT_TRUE(isPrintableName("Square"));
  EXPECT_FALSE(isPrintableName("tab\there"));
}

TEST(SceneBlob, EveryTruncationAndTrailingByteIsRefused) {
  const std::string blob = serializeScene(*loadScene(test::samplePath("crate.gltf")));
  for (std::size_t n = 0; n < blob.size(); n += (n < 512 ? 1 : 97)) {
    const Error e = errorOf(std::string_view(blob).substr(0, n));
    ASSERT_EQ(e.code(), ErrorCode::kInvalidModel) << "a prefix of " << n << " bytes: " << e.what();
    ASSERT_NE(std::string(e.what()).find("the importer's result is corrupt"), std::string::npos);
  }
  EXPECT_EQ(errorOf(blob + "x").code(), ErrorCode::kInvalidModel);
}

TEST(SceneBlob, ForgedCountsAndIndicesAreRefused) {
  const std::string blob = serializeScene(*loadScene(test::samplePath("knot.obj")));
  // Every byte flipped in turn over the first 4 KiB: either refused as corrupt or a scene that
  // passes every check (a changed colour, say); never a crash (ASan runs this too).
  for (std::size_t i = 0; i < std::min<std::size_t>(blob.size(), 4096); ++i) {
    std::string bad = blob;
    bad[i] = static_cast<char>(bad[i] ^ 0xA5);
    try {
      const auto s = deserializeScene(bad);
      for (const Mesh& m : s->meshes)
        for (std::uint32_t index : m.indices) ASSERT_LT(index, m.vertices.size());
    } catch (const Error& e) {
      ASSERT_TRUE(e.code() == ErrorCode::kInvalidModel || e.code() == ErrorCode::kLimitExceeded)
          << e.what();
    }
  }
  EXPECT_EQ(errorOf("not a scene at all").code(), ErrorCode::kInvalidModel);
  SceneBlobLimits few;
  few.maxTriangles = 10;
  EXPECT_EQ(errorOf(blob, few).code(), ErrorCode::kLimitExceeded);
}

}  // namespace
}  // namespace atelier
