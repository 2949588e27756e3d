// Model import with Assimp into the immutable CPU-side Scene.
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/Importer.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <string>

#include "allocation_budget.hpp"
#include "animation_import.hpp"
#include "atelier/core/error.hpp"
#include "atelier/core/file_extension.hpp"
#include "atelier/core/scene.hpp"
#include "atelier/core/scene_ids.hpp"
#include "atelier/core/source_files.hpp"
#include "atelier/import/scene_import.hpp"
#include "confined_io.hpp"
#include "gltf_extensions.hpp"
#include "import_reasons.hpp"
#include "material_import.hpp"
#include "material_libraries.hpp"
#include "normal_generation.hpp"
#include "source_log.hpp"
#include "texture_decode.hpp"
#include "texture_paths.hpp"

namespace atelier {

namespace fs = std::filesystem;

namespace {

constexpr unsigned kMaxNodeDepth = 256;  // guards recursive (cyclic) node graphs

// The name messages use for the file being imported (ImportOptions::displayName).
thread_local std::string tDisplayName;

std::string nameOf(const fs::path& file) {
  return tDisplayName.empty() ? file.string() : tDisplayName;
}

[[noreturn]] void invalidModel(const fs::path& file, const std::string& why) {
  throw Error(ErrorCode::kInvalidModel, nameOf(file) + ": " + why);
}

// Sets the display name for one import on this thread.
struct DisplayNameScope {
  explicit DisplayNameScope(const std::string& name) { tDisplayName = name; }
  ~DisplayNameScope() { tDisplayName.clear(); }
};

glm::dmat4 toGlm(const aiMatrix4x4& m) {
  // Assimp matrices are row-major with the translation in the last column; glm is column-major.
  glm::dmat4 r;
  for (int row = 0; row < 4; ++row)
    for (int col = 0; col < 4; ++col) r[col][row] = m[row][col];
  return r;
}

bool finite(const aiVector3D& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// FBX declares its axes in GlobalSettings, which Assimp exposes as metadata but does not apply.
// Returns the rotation taking the file's (right, up, front) axes to (+X, +Y, +Z).
glm::dmat4 fbxAxisConversion(const aiScene& scene) {
  const aiMetadata* meta = scene.mMetaData;
  if (!meta) return glm::dmat4(1.0);
  int up = 1, upSign = 1, front = 2, frontSign = 1, coord = 0, coordSign = 1;
  meta->Get("UpAxis", up);
  meta->Get("UpAxisSign", upSign);
  meta->Get("FrontAxis", front);
  meta->Get("FrontAxisSign", frontSign);
  meta->Get("CoordAxis", coord);
  meta->Get("CoordAxisSign", coordSign);
  if (up < 0 || up > 2 || front < 0 || front > 2 || coord < 0 || coord > 2 || up == front ||
      up == coord || front == coord)
    return glm::dmat4(1.0);
  glm::dmat4 m(0.0);
  m[3][3] = 1.0;
  m[coord][0] = coordSign < 0 ? -1.0 : 1.0;  // column = file axis, row = world axis
  m[up][1] = upSign < 0 ? -1.0 : 1.0;
  m[front][2] = frontSign < 0 ? -1.0 : 1.0;
  return m;
}

class Importer {
 public:
  Importer(const fs::path& file, const aiScene& ai, Scene& scene, const ImportOptions& options,
           SourceLog& log)
      : file_(file),
        ai_(ai),
        scene_(scene),
        log_(log),
        dir_(file.parent_path()),
        maxTextureSide_(options.maxTextureSide),
        texturePixelsLeft_(options.maxTexturePixels) {}

  void run() {
    for (unsigned i = 0; i < ai_.mNumMaterials; ++i)
      scene_.materials.push_back(materialFromAssimp(
          *ai_.mMaterials[i], scene_.stats.format,
          [this](const std::string& reference, bool srgb) { return texture(reference, srgb); }));
    if (isGltfFile(file_)) applyGltfExtras();
    if (scene_.materials.empty()) scene_.materials.push_back(Material{});
    meshIndex_.assign(ai_.mNumMeshes, -1);
    for (unsigned i = 0; i < ai_.mNumMeshes; ++i) convertMesh(i);
    glm::dmat4 root(1.0);
    if (scene_.stats.format == "fbx") root = fbxAxisConversion(ai_);
    if (ai_.mRootNode) walk(*ai_.mRootNode, root, 0);
    computeBounds();
  }

 private:
  // KHR_texture_transform and KHR_materials_emissive_strength, which Assimp does not hand over.
  void applyGltfExtras() {
    const std::vector<GltfMaterialExtras> extras = readGltfMaterialExtras(file_);
    // Assimp does not keep the file's order of materials: match them by name (each glTF
    // material once), by position when the file's materials have no names.
    std::vector<bool> taken(extras.size(), false);
    for (std::size_t i = 0; i < scene_.materials.size(); ++i) {
      Material& m = scene_.materials[i];
      std::size_t j = 0;
      while (j < extras.size() && (taken[j] || extras[j].name != m.name)) ++j;
      if (j == extras.size() && m.name.empty() && i < extras.size() && !taken[i]) j = i;
      if (j == extras.size()) continue;
      taken[j] = true;
      m.emissive *= extras[j].emissiveStrength;
      for (std::size_t k = 0; k < kMapKinds; ++k) {
        const auto& t = extras[j].transforms[k];
        TextureSlot& slot = m.maps[k];
        if (!t || !slot.used()) continue;
        slot.transformed = true;
        slot.offset = t->offset;
        slot.scale = t->scale;
        slot.rotation = t->rotation;
        if (t->texCoord >= 0) slot.uvSet = t->texCoord;
      }
    }
  }

  // Loads (once) the texture a material references; -1 with a warning when it is missing.
  // Colour maps are decoded as sRGB, data maps (normals, roughness) as linear: a file used as
  // both is two textures.
  int texture(const std::string& reference, bool srgb) {
    const std::string key = (srgb ? "srgb:" : "linear:") + reference;
    if (auto it = textureByReference_.find(key); it != textureByReference_.end()) return it->second;
    TextureReport report{reference, "", false};
    // A server names no folder of its own (the display name is set): "beside the model".
    std::string why = !tDisplayName.empty()
                          ? std::string("not found beside the model")
                          : "not found inside " + (dir_.empty() ? std::string(".") : dir_.string());
    std::optional<TextureImage> image;
    std::string fileKey;
    if (const aiTexture* embedded = ai_.GetEmbeddedTexture(reference.c_str())) {
      report.resolved = "embedded";
      if (embedded->mHeight == 0) {
        image = decodeTexture(reinterpret_cast<const unsigned char*>(embedded->pcData),
                              embedded->mWidth, "embedded:" + reference, why);
      } else if (embedded->mWidth <= kMaxTextureSide && embedded->mHeight <= kMaxTextureSide &&
                 std::size_t{embedded->mWidth} * embedded->mHeight <= kMaxDecodedPixels) {
        TextureImage t;
        t.source = "embedded:" + reference;
        t.width = static_cast<int>(embedded->mWidth);
        t.height = static_cast<int>(embedded->mHeight);
        t.rgba.reserve(static_cast<size_t>(t.width) * t.height * 4);
        for (size_t i = 0; i < static_cast<size_t>(t.width) * t.height; ++i) {
          const aiTexel& px = embedded->pcData[i];
          t.rgba.insert(t.rgba.end(), {px.r, px.g, px.b, px.a});
        }
        image = std::move(t);
      }
    } else if (auto path = resolveTexturePath(dir_, reference)) {
      log_.opened(*path);
      report.resolved = path->string();
      // One file, one decode: "t.png", "./t.png" and "T.PNG" are the same texture.
      std::error_code ec;
      fileKey = (srgb ? "srgb:" : "linear:") + fs::weakly_canonical(*path, ec).string();
      if (auto it = textureByFile_.find(fileKey); it != textureByFile_.end()) {
        report.found = it->second >= 0;
        scene_.textureReports.push_back(report);
        textureByReference_[key] = it->second;
        return it->second;
      }
      std::ifstream in(*path, std::ios::binary);
      std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), {});
      image = decodeTexture(bytes.data(), bytes.size(), path->string(), why);
    } else {
      // Where it was looked for first: the file appearing there changes the model's key.
      std::string name = reference;
      std::replace(name.begin(), name.end(), '\\', '/');
      log_.missed(dir_ / fs::path(name).filename());
    }
    if (image && !fitBudget(*image, reference, why)) image.reset();
    int index = -1;
    if (image) {
      image->srgb = srgb;
      report.found = true;
      index = static_cast<int>(scene_.textures.size());
      scene_.textures.push_back(std::move(*image));
    } else {
      scene_.warnings.push_back("texture '" + reference + "': " + why +
                                "; using the material colour");
    }
    scene_.textureReports.push_back(report);
    textureByReference_[key] = index;
    if (!fileKey.empty()) textureByFile_[fileKey] = index;
    return index;
  }

  // Halves a texture past the largest useful side, and past what is left of the model's
  // texture pixels (a warning says so); false, with `why`, when not even a small one fits.
  bool fitBudget(TextureImage& image, const std::string& reference, std::string& why) {
    const int fromW = image.width, fromH = image.height;
    constexpr std::size_t kSmallest = std::size_t{64} * 64;
    if (texturePixelsLeft_ < kSmallest) {
      why = "the model's textures already hold their limit of pixels (--max-texture-pixels)";
      return false;
    }
    if (fitTexture(image, maxTextureSide_, texturePixelsLeft_) > 0)
      scene_.warnings.push_back("texture '" + reference + "' (" + std::to_string(fromW) + "x" +
                                std::to_string(fromH) + ") is used at " +
                                std::to_string(image.width) + "x" + std::to_string(image.height) +
                                " (--max-texture-side, --max-texture-pixels)");
    texturePixelsLeft_ -=
        std::min(texturePixelsLeft_, static_cast<std::size_t>(image.width) * image.height);
    return true;
  }

  void convertMesh(unsigned index) {
    const aiMesh& m = *ai_.mMeshes[index];
    if (!(m.mPrimitiveTypes & aiPrimitiveType_TRIANGLE) || !m.mVertices) {
      scene_.stats.skippedPrimitives += m.mNumFaces;
      return;
    }
    Mesh mesh;
    mesh.material =
        m.mMaterialIndex < scene_.materials.size() ? static_cast<int>(m.mMaterialIndex) : 0;
    mesh.vertices.resize(m.mNumVertices);
    std::vector<bool> usable(m.mNumVertices);
    std::vector<bool> noNormal(m.mNumVertices, true);  // zero or not finite in the file
    for (unsigned v = 0; v < m.mNumVertices; ++v) {
      Vertex& out = mesh.vertices[v];
      usable[v] = finite(m.mVertices[v]);
      out.position = usable[v] ? glm::vec3(m.mVertices[v].x, m.mVertices[v].y, m.mVertices[v].z)
                               : glm::vec3(0.0f);
      glm::vec3 n(0.0f, 1.0f, 0.0f);
      if (m.mNormals && finite(m.mNormals[v])) {
        const glm::vec3 raw(m.mNormals[v].x, m.mNormals[v].y, m.mNormals[v].z);
        if (glm::length(raw) > 1e-12f) {
          n = glm::normalize(raw);
          noNormal[v] = false;
        }
      }
      out.normal = n;
      out.uv = glm::vec2(0.0f);
      if (m.mTextureCoords[0] && std::isfinite(m.mTextureCoords[0][v].x) &&
          std::isfinite(m.mTextureCoords[0][v].y))
        out.uv = glm::vec2(m.mTextureCoords[0][v].x, m.mTextureCoords[0][v].y);
      out.uv1 = out.uv;
      if (m.mTextureCoords[1] && std::isfinite(m.mTextureCoords[1][v].x) &&
          std::isfinite(m.mTextureCoords[1][v].y))
        out.uv1 = glm::vec2(m.mTextureCoords[1][v].x, m.mTextureCoords[1][v].y);
      out.tangent = tangentOf(m, v, n);
      out.color = glm::vec4(1.0f);
      if (m.mColors[0]) {
        const aiColor4D& c = m.mColors[0][v];
        if (std::isfinite(c.r) && std::isfinite(c.g) && std::isfinite(c.b) && std::isfinite(c.a))
          out.color = glm::clamp(glm::vec4(c.r, c.g, c.b, c.a), 0.0f, 1.0f);
      }
    }
    mesh.indices.reserve(static_cast<size_t>(m.mNumFaces) * 3);
    for (unsigned f = 0; f < m.mNumFaces; ++f) {
      const aiFace& face = m.mFaces[f];
      if (face.mNumIndices != 3) {
        ++scene_.stats.skippedPrimitives;
        continue;
      }
      const unsigned a = face.mIndices[0], b = face.mIndices[1], c = face.mIndices[2];
      if (a >= m.mNumVertices || b >= m.mNumVertices || c >= m.mNumVertices || !usable[a] ||
          !usable[b] || !usable[c]) {
        ++scene_.stats.skippedPrimitives;
        continue;
      }
      const glm::vec3 e1 = mesh.vertices[b].position - mesh.vertices[a].position;
      const glm::vec3 e2 = mesh.vertices[c].position - mesh.vertices[a].position;
      if (glm::length(glm::cross(e1, e2)) == 0.0f) {  // zero area: nothing to draw
        ++scene_.stats.skippedPrimitives;
        continue;
      }
      mesh.indices.insert(mesh.indices.end(), {a, b, c});
    }
    if (mesh.indices.empty()) return;
    // Normals the file lacks (or gave as zero: STL exporters write 0 0 0 facets), kept sharp at
    // creases over 80 degrees: hard-surface models stay crisp, an 8-vertex cube has six faces.
    generateMissingNormals(mesh, noNormal, 80.0f);
    compact(mesh);
    if (!m.mTangents && m.mTextureCoords[0]) generateTangents(mesh);
    meshIndex_[index] = static_cast<int>(scene_.meshes.size());
    scene_.meshes.push_back(std::move(mesh));
  }

  // The file's unit tangent (w: the bitangent's sign, glTF's convention), or zero when it has
  // none (generateTangents fills those in) or it is degenerate.
  static glm::vec4 tangentOf(const aiMesh& m, unsigned v, const glm::vec3& n) {
    if (!m.mTangents || !m.mBitangents || !finite(m.mTangents[v]) || !finite(m.mBitangents[v]))
      return glm::vec4(0.0f);
    glm::vec3 t(m.mTangents[v].x, m.mTangents[v].y, m.mTangents[v].z);
    const glm::vec3 b(m.mBitangents[v].x, m.mBitangents[v].y, m.mBitangents[v].z);
    t -= n * glm::dot(n, t);  // Gram-Schmidt: the tangent must lie in the surface
    if (glm::length(t) < 1e-6f || glm::length(b) < 1e-12f) return glm::vec4(0.0f);
    return glm::vec4(glm::normalize(t), glm::dot(glm::cross(n, t), b) < 0.0f ? -1.0f : 1.0f);
  }

  // Tangents from the UVs for a mesh whose file has none: per vertex, the sum of its
  // triangles' +u directions, and the bitangent up the image (towards smaller v: UVs here
  // have v = 0 at the image's first row), glTF's convention. Assimp's CalcTangentSpace is not
  // used: its bitangent points down the image, the opposite of the tangents files carry.
  static void generateTangents(Mesh& mesh) {
    std::vector<glm::vec3> t(mesh.vertices.size(), glm::vec3(0.0f)), b(t);
    for (std::size_t i = 0; i + 2 < mesh.indices.size(); i += 3) {
      const std::uint32_t ia = mesh.indices[i], ib = mesh.indices[i + 1], ic = mesh.indices[i + 2];
      const Vertex &a = mesh.vertices[ia], &vb = mesh.vertices[ib], &c = mesh.vertices[ic];
      const glm::vec3 e1 = vb.position - a.position, e2 = c.position - a.position;
      const glm::vec2 d1 = vb.uv - a.uv, d2 = c.uv - a.uv;
      const float det = d1.x * d2.y - d2.x * d1.y;
      if (!std::isfinite(det) || std::abs(det) < 1e-20f) continue;
      const glm::vec3 du = (e1 * d2.y - e2 * d1.y) / det;  // position change per unit u
      const glm::vec3 dv = (e2 * d1.x - e1 * d2.x) / det;  // per unit v (down the image)
      if (!std::isfinite(du.x + du.y + du.z + dv.x + dv.y + dv.z)) continue;
      for (std::uint32_t k : {ia, ib, ic}) {
        t[k] += du;
        b[k] -= dv;
      }
    }
    for (std::size_t k = 0; k < mesh.vertices.size(); ++k) {
      Vertex& v = mesh.vertices[k];
      if (v.tangent != glm::vec4(0.0f)) continue;  // the file's own
      glm::vec3 tk = t[k] - v.normal * glm::dot(v.normal, t[k]);
      if (!(glm::length(tk) > 1e-12f)) continue;  // no UVs, or they collapse here
      tk = glm::normalize(tk);
      v.tangent = glm::vec4(tk, glm::dot(glm::cross(v.normal, tk), b[k]) < 0.0f ? -1.0f : 1.0f);
    }
  }

  // Keeps only vertices that kept triangles use, so skipped data never reaches the bounds.
  static void compact(Mesh& mesh) {
    std::vector<std::uint32_t> remap(mesh.vertices.size(), UINT32_MAX);
    std::vector<Vertex> used;
    used.reserve(mesh.vertices.size());
    for (std::uint32_t& i : mesh.indices) {
      if (remap[i] == UINT32_MAX) {
        remap[i] = static_cast<std::uint32_t>(used.size());
        used.push_back(mesh.vertices[i]);
      }
      i = remap[i];
    }
    mesh.vertices = std::move(used);
  }

  void walk(const aiNode& node, const glm::dmat4& parent, unsigned depth) {
    if (depth > kMaxNodeDepth)
      invalidModel(file_, "node hierarchy deeper than " + std::to_string(kMaxNodeDepth) +
                              " levels (cyclic?)");
    const glm::dmat4 world = parent * toGlm(node.mTransformation);
    for (unsigned i = 0; i < node.mNumMeshes; ++i) {
      const unsigned m = node.mMeshes[i];
      if (m >= meshIndex_.size() || meshIndex_[m] < 0) continue;
      scene_.instances.push_back({meshIndex_[m], world});
    }
    for (unsigned i = 0; i < node.mNumChildren; ++i)
      if (node.mChildren[i]) walk(*node.mChildren[i], world, depth + 1);
  }

  void computeBounds() {
    Bounds& b = scene_.bounds;
    b.min = glm::dvec3(std::numeric_limits<double>::infinity());
    b.max = -b.min;
    for (const Instance& inst : scene_.instances) {
      const Mesh& mesh = scene_.meshes[inst.mesh];
      scene_.stats.triangles += mesh.indices.size() / 3;
      for (const Vertex& v : mesh.vertices) {
        const glm::dvec3 p = glm::dvec3(inst.transform * glm::dvec4(glm::dvec3(v.position), 1.0));
        b.min = glm::min(b.min, p);
        b.max = glm::max(b.max, p);
      }
    }
    if (scene_.instances.empty() || !std::isfinite(b.min.x) || !std::isfinite(b.max.x))
      invalidModel(file_, scene_.stats.skippedPrimitives
                              ? "no triangles to draw (" +
                                    std::to_string(scene_.stats.skippedPrimitives) +
                                    " points, lines or degenerate faces skipped)"
                              : "no triangles to draw");
    b.center = (b.min + b.max) * 0.5;
    double r2 = 0.0;
    for (const Instance& inst : scene_.instances)
      for (const Vertex& v : scene_.meshes[inst.mesh].vertices) {
        const glm::dvec3 p = glm::dvec3(inst.transform * glm::dvec4(glm::dvec3(v.position), 1.0));
        const glm::dvec3 d = p - b.center;
        r2 = std::max(r2, glm::dot(d, d));
      }
    b.radius = std::sqrt(r2);
    if (!std::isfinite(b.radius)) invalidModel(file_, "vertex positions overflow");
    scene_.stats.meshes = scene_.meshes.size();
    scene_.stats.instances = scene_.instances.size();
  }

  const fs::path& file_;
  const aiScene& ai_;
  Scene& scene_;
  SourceLog& log_;
  fs::path dir_;
  std::vector<int> meshIndex_;  // Assimp mesh -> Scene mesh, -1 when skipped
  std::map<std::string, int> textureByReference_;
  std::map<std::string, int> textureByFile_;  // canonical path -> texture index (or -1)
  int maxTextureSide_;
  std::size_t texturePixelsLeft_;
};

}  // namespace

std::shared_ptr<const Scene> loadScene(const fs::path& file, const ImportOptions& options) {
  const DisplayNameScope naming(options.displayName);
  std::error_code ec;
  if (!fs::exists(file, ec)) invalidModel(file, "no such file");
  if (!fs::is_regular_file(file, ec)) invalidModel(file, "not a regular file");

  const std::uintmax_t fileSize = fs::file_size(file, ec);
  constexpr std::size_t kGiB = std::size_t{1} << 30;
  const std::size_t memoryLimit = options.maxMemoryBytes
                                      ? options.maxMemoryBytes
                                      : std::clamp<std::size_t>(fileSize * 64, kGiB, 8 * kGiB);

  SourceLog sources(file);
  Assimp::Importer importer;
  importer.SetIOHandler(new ConfinedIOSystem(options.readRoot, &sources));  // owned by importer
  // Points and lines are kept apart by SortByPType and skipped, so they are counted.
  // Degenerate triangles are dropped by our own exact test: Assimp's FindDegenerates uses an
  // absolute area threshold that deletes every triangle of a model made in small units.
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, 0);
  // glTF's KHR_texture_transform is read from the file itself (gltf_extensions.cpp): Assimp's
  // TransformUVCoords scales u about the centre and drops V offsets for it. Other formats' UV
  // transforms (3DS, FBX) are Assimp's own and it bakes them right.
  const bool gltf = isGltfFile(file);
  // No GenSmoothNormals: it cannot split a vertex that several faces share (a PLY cube of 8
  // vertices became a smeared ball); generateMissingNormals does it after the import.
  const unsigned flags = aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                         aiProcess_SortByPType | aiProcess_ValidateDataStructure |
                         aiProcess_GenUVCoords | aiProcess_FlipUVs |
                         (gltf ? 0u : unsigned{aiProcess_TransformUVCoords});
  const auto memoryExceeded = [&] {
    invalidModel(file, "importing needs more than " + std::to_string(memoryLimit >> 20) +
                           " MiB of memory (corrupt element counts?)");
  };
  AllocationBudget budget(memoryLimit);
  const aiScene* ai = nullptr;
  try {
    ai = importer.ReadFile(file.string(), flags);
  } catch (const std::bad_alloc&) {
    memoryExceeded();
  }
  if (!ai && budget.exceeded()) memoryExceeded();
  if (!ai) {
    // Assimp's words are for its developers ("aiScene::mNumMeshes is 0"): the message is a
    // sentence for people, theirs the error's detail.
    std::string detail = importer.GetErrorString();
    for (char& c : detail)
      if (c == '\n' || c == '\r') c = ' ';
    if (!options.displayName.empty())  // Assimp's messages may quote the path
      for (std::size_t at; (at = detail.find(file.string())) != std::string::npos;)
        detail.replace(at, file.string().size(), options.displayName);
    std::string ext = file.extension().string();
    for (char& c : ext) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    const std::string why = "the file could not be read as " +
                            (ext.size() > 1 ? ext.substr(1) : std::string("a model")) + ": " +
                            importFailureReason(detail);
    throw Error(ErrorCode::kInvalidModel, nameOf(file) + ": " + why, {}, detail);
  }
  if (ai->mFlags & AI_SCENE_FLAGS_INCOMPLETE)
    invalidModel(file, "the file is incomplete (no geometry)");

  auto scene = std::make_shared<Scene>();
  scene->id = newSceneId();
  scene->source = file;
  scene->stats.format = lowerExtension(file);
  try {
    Importer(file, *ai, *scene, options, sources).run();
    scene->animation = summarizeAnimations(*ai, &scene->warnings);
  } catch (const std::bad_alloc&) {
    memoryExceeded();
  }
  if (scene->stats.format == "obj")
    for (const std::string& library : missingMaterialLibraries(file))
      scene->warnings.insert(scene->warnings.begin(),
                             "material library '" + library +
                                 "' (named by mtllib) is not beside the file: its materials "
                                 "are plain grey");
  if (options.maxTriangles && scene->stats.triangles > options.maxTriangles)
    throw Error(ErrorCode::kLimitExceeded,
                nameOf(file) + ": " + std::to_string(scene->stats.triangles) +
                    " triangles exceed the limit of " + std::to_string(options.maxTriangles));
  scene->sources = sources.sources();
  scene->contentKey = contentKeyOf(scene->sources);
  return scene;
}

bool isModelFile(const fs::path& file) {
  // Assimp's list, read once (an Importer is not safe to share between threads).
  static const std::string extensions = [] {
    std::string list;
    Assimp::Importer().GetExtensionList(list);  // "*.3ds;*.obj;..."
    std::transform(list.begin(), list.end(), list.begin(),
                   [](unsigned char c) { return std::tolower(c); });
    return ";" + list + ";";
  }();
  const std::string ext = lowerExtension(file);
  if (ext.empty() || ext == "bin" || ext == "png" || ext == "jpg" || ext == "mtl" || ext == "txt" ||
      ext == "json")
    return false;
  return extensions.find(";*." + ext + ";") != std::string::npos;
}

}  // namespace atelier
