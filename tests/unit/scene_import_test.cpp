#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <fstream>

#include "atelier/core/error.hpp"
#include "atelier/core/scene.hpp"
#include "atelier/import/scene_import.hpp"
#include "atelier/media/png.hpp"
#include "import_reasons.hpp"
#include "material_libraries.hpp"
#include "normal_generation.hpp"
#include "test_paths.hpp"

namespace atelier {
namespace {

namespace fs = std::filesystem;

fs::path writeModel(const std::string& name, const std::string& text) {
  fs::path p = test::processOutputDir("scene-import") / name;
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

ErrorCode importError(const fs::path& file, std::string* message = nullptr) {
  try {
    loadScene(file);
  } catch (const Error& e) {
    if (message) *message = e.what();
    return e.code();
  }
  ADD_FAILURE() << file << " imported without error";
  return ErrorCode::kInternal;
}

TEST(SceneImport, TriangulatesAndGeneratesNormals) {
  const auto scene =
      loadScene(writeModel("quad.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n"));
  EXPECT_EQ(scene->stats.triangles, 2u);
  ASSERT_EQ(scene->meshes.size(), 1u);
  for (const Vertex& v : scene->meshes[0].vertices) EXPECT_NEAR(std::abs(v.normal.z), 1.0f, 1e-5);
  EXPECT_NEAR(scene->bounds.center.x, 0.5, 1e-9);
  EXPECT_NEAR(scene->bounds.radius, std::sqrt(0.5), 1e-6);
  EXPECT_EQ(scene->stats.format, "obj");
}

// An OBJ whose material library climbs out of the folder the import may read: with readRoot
// set the library is as if missing (plain grey); without it (the CLI's own files) it is read.
// STL facet normals of 0 0 0 (common in exporters; Wuson.stl in assimp-testmodels) are
// regenerated from the triangles: every normal unit length, pointing out of a closed solid.
// Before, each became (0, 1, 0) and the model rendered flat white.
TEST(SceneImport, ZeroNormalsAreRegeneratedFromTheTriangles) {
  // A tetrahedron, counter-clockwise seen from outside, every facet normal zero.
  const std::string facet = "facet normal 0 0 0\nouter loop\n";
  const auto tri = [&](const char* a, const char* b, const char* c) {
    return facet + "vertex " + a + "\nvertex " + b + "\nvertex " + c + "\nendloop\nendfacet\n";
  };
  const char *p0 = "0 0 0", *p1 = "1 0 0", *p2 = "0 1 0", *p3 = "0 0 1";
  const fs::path stl =
      writeModel("zero-normals.stl", "solid t\n" + tri(p0, p2, p1) + tri(p0, p1, p3) +
                                         tri(p0, p3, p2) + tri(p1, p2, p3) + "endsolid t\n");
  const auto scene = loadScene(stl);
  const glm::vec3 centre(0.25f);
  std::size_t outward = 0, total = 0;
  for (const Mesh& m : scene->meshes)
    for (const Vertex& v : m.vertices) {
      EXPECT_NEAR(glm::length(v.normal), 1.0f, 1e-4f);
      outward += glm::dot(v.normal, v.position - centre) > 0.0f;
      ++total;
    }
  EXPECT_EQ(outward, total) << "every regenerated normal points out of the solid";
  const fs::path wuson = "/usr/share/assimp/models/STL/Wuson.stl";
  if (!fs::exists(wuson)) GTEST_SKIP() << "assimp-testmodels is not installed";
  const auto w = loadScene(wuson);
  std::size_t up = 0, n = 0;
  for (const Mesh& m : w->meshes)
    for (const Vertex& v : m.vertices) {
      up += v.normal == glm::vec3(0.0f, 1.0f, 0.0f);
      ++n;
    }
  EXPECT_LT(up, n / 20) << up << " of " << n << " normals are the (0, 1, 0) fallback";
}

// A PLY cube of 8 shared vertices and no normals: every triangle's corners get its face's
// normal (the vertices are split at the 90-degree creases), not the diagonal average that
// smeared it into a ball before.
TEST(SceneImport, SharedVerticesAreSplitAtCreases) {
  std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\nproperty float y\n"
      "property float z\nelement face 6\nproperty list uchar int vertex_indices\nend_header\n";
  for (int i = 0; i < 8; ++i)
    ply += std::to_string(i >> 2) + " " + std::to_string((i >> 1) & 1) + " " +
           std::to_string(i & 1) + "\n";
  ply += "4 0 2 6 4\n4 1 5 7 3\n4 0 1 3 2\n4 4 6 7 5\n4 0 4 5 1\n4 2 3 7 6\n";
  const auto scene = loadScene(writeModel("cube8.ply", ply));
  ASSERT_EQ(scene->meshes.size(), 1u);
  const Mesh& m = scene->meshes.front();
  ASSERT_EQ(m.indices.size(), 36u);
  for (std::size_t t = 0; t < 12; ++t) {
    const glm::vec3 a = m.vertices[m.indices[3 * t]].position;
    const glm::vec3 b = m.vertices[m.indices[3 * t + 1]].position;
    const glm::vec3 c = m.vertices[m.indices[3 * t + 2]].position;
    const glm::vec3 face = glm::normalize(glm::cross(b - a, c - a));
    for (int k = 0; k < 3; ++k)
      EXPECT_GT(std::abs(glm::dot(m.vertices[m.indices[3 * t + k]].normal, face)), 0.999f)
          << "triangle " << t << " corner " << k;
  }
  EXPECT_EQ(m.vertices.size(), 24u) << "each corner of the cube once per face";
}

// Every triangle of a hostile file at one point: a fan of `n` triangles around vertex 0 whose
// rim wobbles, so that no two share a normal, and as many copies of one face, none with normals.
Mesh fanAndCopies(std::size_t n) {
  Mesh m;
  m.vertices.push_back({});
  for (std::size_t i = 0; i <= n; ++i) {
    const float a = 6.2831853f * static_cast<float>(i) / static_cast<float>(n);
    Vertex v;
    v.position = {std::cos(a), std::sin(a), 0.3f * std::sin(37.0f * a)};
    m.vertices.push_back(v);
  }
  for (std::uint32_t i = 1; i <= n; ++i) m.indices.insert(m.indices.end(), {0, i, i + 1});
  for (std::size_t i = 0; i < n; ++i) m.indices.insert(m.indices.end(), {0, 1, 2});
  return m;
}

double normalSeconds(std::size_t n) {
  double best = 1e9;
  for (int run = 0; run < 3; ++run) {  // the least of three: one slow run is the machine's
    Mesh m = fanAndCopies(n);
    const std::vector<bool> missing(m.vertices.size(), true);
    const auto start = std::chrono::steady_clock::now();
    generateMissingNormals(m, missing, 80.0f);
    best = std::min(
        best, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    const auto unit = [](const Vertex& v) {
      return std::abs(glm::length(v.normal) - 1.0f) < 1e-4f;
    };
    EXPECT_TRUE(std::all_of(m.vertices.begin(), m.vertices.end(), unit)) << "a normal not unit";
  }
  return best;
}

// Many triangles at one point cost linear time: each corner was compared with every
// triangle around its point, and each new normal with every one its vertex had been given,
// so 4x the triangles took 16x as long (20,000 copies of one OBJ face took 1 s to import; a
// file of 200,000 would take 100 s). A ratio of two sizes measured here, not a time: linear
// work gives about 4, quadratic 16; 8 leaves room for a noisy machine and n log n sorting.
TEST(SceneImport, NormalsOfManyTrianglesAtOnePointTakeLinearTime) {
  const double small = normalSeconds(10000), large = normalSeconds(40000);
  EXPECT_LT(large / small, 8.0) << small << " s for 10,000, " << large << " s for 40,000";
}

// A UV sphere's pole with 100 segments: more distinct normals at one point than are compared
// one by one, all within the crease of each other. The pole stays smooth (its normal the axis),
// as comparing every pair gives; shaded flat it was a star of facets tilted by 11 degrees.
TEST(SceneImport, AManySidedPoleStaysSmooth) {
  Mesh m;
  Vertex apex;
  apex.position = {0.0f, 1.0f, 0.0f};
  m.vertices.push_back(apex);
  constexpr std::uint32_t kSegments = 100;
  for (std::uint32_t i = 0; i < kSegments; ++i) {
    const float a = 6.2831853f * static_cast<float>(i) / kSegments;
    Vertex v;
    v.position = {0.4f * std::cos(a), 0.92f, 0.4f * std::sin(a)};
    m.vertices.push_back(v);
  }
  for (std::uint32_t i = 0; i < kSegments; ++i)
    m.indices.insert(m.indices.end(), {0, 1 + (i + 1) % kSegments, 1 + i});
  generateMissingNormals(m, std::vector<bool>(m.vertices.size(), true), 80.0f);
  for (std::size_t c = 0; c < m.indices.size(); c += 3) {
    const glm::vec3 n = m.vertices[m.indices[c]].normal;  // the apex corner
    EXPECT_GT(n.y, 0.9999f) << "corner " << c << ": (" << n.x << ", " << n.y << ", " << n.z << ")";
  }
}

TEST(SceneImport, ReadRootKeepsCompanionFilesInsideIt) {
  const fs::path dir = test::processOutputDir("scene-import-root");
  fs::create_directories(dir / "inner");
  std::ofstream(dir / "outer.mtl") << "newmtl red\nKd 1 0 0\n";
  std::ofstream(dir / "inner/m.obj")
      << "mtllib ../outer.mtl\nusemtl red\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  const auto red = [](const Scene& s) {
    const Material& m = s.materials.at(static_cast<std::size_t>(s.meshes.at(0).material));
    return m.baseColor.r > 0.9f && m.baseColor.g < 0.1f;
  };
  EXPECT_TRUE(red(*loadScene(dir / "inner/m.obj")));
  ImportOptions confined;
  confined.readRoot = dir / "inner";
  EXPECT_FALSE(red(*loadScene(dir / "inner/m.obj", confined)));
  confined.readRoot = dir;
  EXPECT_TRUE(red(*loadScene(dir / "inner/m.obj", confined)));
}

// One texture named two ways is decoded once, and a texture is halved past maxTextureSide and
// past what is left of maxTexturePixels, with a warning naming both sizes.
TEST(SceneImport, TexturesAreDecodedOncePerFileAndFitTheirBudget) {
  const fs::path dir = test::processOutputDir("scene-import-textures");
  Image texture(64, 32);
  for (std::size_t i = 0; i < texture.rgba.size(); ++i) texture.rgba[i] = (i % 4 == 3) ? 255 : 128;
  const std::vector<std::uint8_t> png = encodePng(texture);
  std::ofstream(dir / "t.png", std::ios::binary)
      .write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
  std::ofstream(dir / "u.png", std::ios::binary)
      .write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
  std::ofstream(dir / "m.mtl") << "newmtl a\nmap_Kd t.png\nnewmtl b\nmap_Kd ./t.png\n"
                                  "newmtl c\nmap_Kd u.png\n";
  std::ofstream(dir / "m.obj") << "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\n"
                                  "vt 0 1\nusemtl a\nf 1/1 2/2 3/3\nusemtl b\nf 1/1 3/3 2/2\n"
                                  "usemtl c\nf 2/2 1/1 3/3\n";
  const auto all = loadScene(dir / "m.obj");
  ASSERT_EQ(all->textures.size(), 2u) << "t.png and ./t.png are one file";
  EXPECT_EQ(all->textures[0].width, 64);
  EXPECT_EQ(all->textureReports.size(), 3u);
  ImportOptions small;
  small.maxTextureSide = 16;
  small.maxTexturePixels = 16 * 8 + 64 * 64;  // the second texture gets what is left
  const auto fitted = loadScene(dir / "m.obj", small);
  ASSERT_EQ(fitted->textures.size(), 2u);
  EXPECT_EQ(fitted->textures[0].width, 16);
  EXPECT_EQ(fitted->textures[0].height, 8);
  EXPECT_EQ(fitted->textures[0].rgba.size(), 16u * 8 * 4);
  EXPECT_EQ(fitted->textures[0].rgba[0], 128) << "a box filter keeps a flat colour";
  EXPECT_EQ(fitted->textures[1].width, 16);
  EXPECT_NE(testing::PrintToString(fitted->warnings).find("(64x32) is used at 16x8"),
            std::string::npos)
      << testing::PrintToString(fitted->warnings);
  small.maxTexturePixels =
      std::size_t{64} * 64;  // under 64x64 left for the second: dropped, with a warning
  const auto dropped = loadScene(dir / "m.obj", small);
  EXPECT_EQ(dropped->textures.size(), 1u);
  EXPECT_NE(testing::PrintToString(dropped->warnings).find("--max-texture-pixels"),
            std::string::npos);
}

TEST(SceneImport, KeepsVertexColours) {
  const auto scene = loadScene(
      writeModel("colours.obj", "v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 1\nf 1 2 3\n"));
  ASSERT_EQ(scene->meshes.size(), 1u);
  bool red = false;
  for (const Vertex& v : scene->meshes[0].vertices) red |= v.color.r > 0.99f && v.color.g < 0.01f;
  EXPECT_TRUE(red);
}

TEST(SceneImport, BoundsHoldAtExtremeScales) {
  for (double s : {1e-4, 1e6}) {
    const std::string v = std::to_string(s);
    const auto scene =
        loadScene(writeModel("scale.obj", "v 0 0 0\nv " + v + " 0 0\nv 0 " + v + " 0\nf 1 2 3\n"));
    EXPECT_NEAR(scene->bounds.radius / s, std::sqrt(0.5), 1e-4) << s;
  }
}

TEST(SceneImport, SkipsNonFiniteAndZeroAreaTriangles) {
  const auto scene = loadScene(
      writeModel("mixed.obj",
                 "v 0 0 0\nv 1 0 0\nv 0 1 0\nv nan 0 0\nv 2 0 0\n"
                 "f 1 2 3\nf 1 2 4\nf 1 2 5\n"));  // good, NaN vertex, collinear (zero area)
  EXPECT_EQ(scene->stats.triangles, 1u);
  EXPECT_TRUE(std::isfinite(scene->bounds.radius));
  EXPECT_LT(scene->bounds.max.x, 1.5) << "a vertex of a skipped triangle counted in the bounds";
}

TEST(SceneImport, RejectsWhatCannotBeDrawn) {
  std::string msg;
  EXPECT_EQ(importError(writeModel("empty.obj", ""), &msg), ErrorCode::kInvalidModel);
  EXPECT_NE(msg.find("empty.obj"), std::string::npos) << msg;
  EXPECT_EQ(importError(writeModel("points.obj", "v 0 0 0\nv 1 0 0\np 1\np 2\nl 1 2\n"), &msg),
            ErrorCode::kInvalidModel);
  EXPECT_NE(msg.find("no triangles"), std::string::npos) << msg;
  EXPECT_EQ(importError(writeModel("flat.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n")),
            ErrorCode::kInvalidModel);
  EXPECT_EQ(importError(writeModel("badindex.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99\n")),
            ErrorCode::kInvalidModel);
  EXPECT_EQ(importError(writeModel("binary.obj", std::string("\x00\xff\x13garbage\x00", 11))),
            ErrorCode::kInvalidModel);
  EXPECT_EQ(importError(test::processOutputDir("scene-import") / "does-not-exist.obj", &msg),
            ErrorCode::kInvalidModel);
  EXPECT_NE(msg.find("no such file"), std::string::npos);
  EXPECT_EQ(importError(test::processOutputDir("scene-import")), ErrorCode::kInvalidModel);
}

TEST(SceneImport, TriangleLimit) {
  ImportOptions options;
  options.maxTriangles = 1;
  try {
    loadScene(writeModel("two.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n"), options);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kLimitExceeded);
  }
}

TEST(SceneImport, MissingTextureIsAWarningNotAFailure) {
  writeModel("missing.mtl", "newmtl m\nKd 0.5 0.2 0.1\nmap_Kd nowhere/missing.png\n");
  const auto scene = loadScene(writeModel("missing-tex.obj",
                                          "mtllib missing.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 "
                                          "0\nvt 1 0\nvt 0 1\nusemtl m\nf 1/1 2/2 3/3\n"));
  ASSERT_EQ(scene->textureReports.size(), 1u);
  EXPECT_FALSE(scene->textureReports[0].found);
  ASSERT_FALSE(scene->warnings.empty());
  EXPECT_NE(scene->warnings[0].find("missing.png"), std::string::npos);
  const Material& m = scene->materials[scene->meshes[0].material];
  EXPECT_FALSE(m.map(MapKind::kBaseColor).used());
  EXPECT_NEAR(m.baseColor.r, 0.5f, 1e-6);  // falls back to the material colour
}

// glTF with one mesh referenced by two nodes, buffer embedded as a data URI.
TEST(SceneImport, InstancedMeshesAreDrawnAtEachInstance) {
  // 3 float3 positions + 3 uint16 indices (+2 pad) = 44 bytes.
  const std::string buffer = "AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAAAAABAAIAAAA=";
  const std::string gltf = R"({
    "asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0, 1]}],
    "nodes": [{"mesh": 0, "translation": [-2, 0, 0]}, {"mesh": 0, "translation": [2, 0, 0]}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
    "buffers": [{"byteLength": 44, "uri": "data:application/octet-stream;base64,)" +
                           buffer + R"("}],
    "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36},
                    {"buffer": 0, "byteOffset": 36, "byteLength": 6}],
    "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                   "min": [0, 0, 0], "max": [1, 1, 0]},
                  {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}]})";
  const auto scene = loadScene(writeModel("instanced.gltf", gltf));
  EXPECT_EQ(scene->meshes.size(), 1u);
  EXPECT_EQ(scene->instances.size(), 2u);
  EXPECT_EQ(scene->stats.triangles, 2u);
  EXPECT_NEAR(scene->bounds.min.x, -2.0, 1e-9);
  EXPECT_NEAR(scene->bounds.max.x, 3.0, 1e-9);
}

TEST(SceneImport, SampleCrateHasItsTextureAndMirroredWrap) {
  const auto scene = loadScene(test::samplePath("crate.gltf"));
  ASSERT_EQ(scene->textures.size(), 1u);
  EXPECT_EQ(scene->textures[0].width, 256);
  EXPECT_TRUE(scene->warnings.empty());
  const Material& m = scene->materials[scene->meshes[0].material];
  EXPECT_EQ(m.map(MapKind::kBaseColor).image, 0);
  EXPECT_EQ(m.map(MapKind::kBaseColor).wrapU, WrapMode::kRepeat);
  EXPECT_EQ(m.map(MapKind::kBaseColor).wrapV, WrapMode::kMirroredRepeat);
}

}  // namespace
}  // namespace atelier

namespace atelier {
namespace {

TEST(ImportFailureReason, SaysWhatIsWrongInPeoplesWords) {
  EXPECT_EQ(importFailureReason("GLTF: could not open referenced file \"sub/Box0.bin\""),
            "it needs the file 'Box0.bin', which is not beside it (upload the files together, "
            "or as one .zip)")
      << "the file's name without any folder";
  EXPECT_EQ(importFailureReason("File /srv/x/empty.ply is empty."),
            "the file is empty or cut short");
  EXPECT_EQ(importFailureReason("OBJ-file is too small."), "the file is empty or cut short");
  EXPECT_EQ(importFailureReason("Validation failed: aiScene::mNumMeshes is 0"),
            "it contains no meshes: there is nothing to draw");
  EXPECT_EQ(importFailureReason("OBJ: Invalid face index."),
            "its faces name vertices that the file does not have");
  EXPECT_EQ(importFailureReason("No suitable reader found for the file format of file \"x\"."),
            "no importer reads this kind of file");
  EXPECT_EQ(importFailureReason("aiMaterial::mNumProperties: bogus"),
            "it is corrupt, truncated or not in the format its name says");
}

TEST(MissingMaterialLibraries, NamesTheMtlFilesThatAreNotBeside) {
  const fs::path dir = test::outputDir("mtllib");
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "here.mtl") << "newmtl a\n";
  std::ofstream(dir / "with space.mtl") << "newmtl b\n";
  std::ofstream(dir / "m.obj") << "mtllib here.mtl\r\n  mtllib gone.mtl\nmtllib with space.mtl\n"
                                  "mtllib here.mtl gone2.mtl\nmtllib gone.mtl\nv 0 0 0\n";
  EXPECT_EQ(missingMaterialLibraries(dir / "m.obj"),
            (std::vector<std::string>{"gone.mtl", "here.mtl gone2.mtl"}));
  EXPECT_TRUE(missingMaterialLibraries(dir / "absent.obj").empty());
}

}  // namespace
}  // namespace atelier
