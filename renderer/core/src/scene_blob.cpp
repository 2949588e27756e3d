#include "atelier/core/scene_blob.hpp"

#include <cmath>
#include <cstring>
#include <string>
#include <type_traits>

#include "atelier/core/error.hpp"
#include "atelier/core/finite.hpp"
#include "atelier/core/scene_ids.hpp"

namespace atelier {

namespace {

constexpr char kMagic[8] = {'A', 'T', 'S', 'C', 'E', 'N', 'E', '\n'};
constexpr std::uint32_t kVersion = 4;  // 2: metallic-roughness materials, tangents, UV set 1;
                                       // 3: source files and the content key;
                                       // 4: the animation summary
constexpr std::size_t kMaxString = 1 << 16;

static_assert(std::is_trivially_copyable_v<Vertex> && sizeof(Vertex) == 18 * sizeof(float),
              "the blob stores vertices as 18 packed floats");

class Writer {
 public:
  template <typename T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    out_.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  void putString(const std::string& s) {
    put<std::uint32_t>(static_cast<std::uint32_t>(std::min(s.size(), kMaxString)));
    out_.append(s.data(), std::min(s.size(), kMaxString));
  }
  template <typename T>
  void putArray(const std::vector<T>& v) {
    put<std::uint64_t>(v.size());
    out_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  std::string take() { return std::move(out_); }

 private:
  std::string out_;
};

[[noreturn]] void corrupt(const std::string& why) {
  throw Error(ErrorCode::kInvalidModel, "the importer's result is corrupt: " + why);
}

class Reader {
 public:
  explicit Reader(std::string_view in) : in_(in) {}
  template <typename T>
  T get() {
    static_assert(std::is_trivially_copyable_v<T>);
    if (in_.size() < sizeof(T)) corrupt("it ends early");
    T v;
    std::memcpy(&v, in_.data(), sizeof v);
    in_.remove_prefix(sizeof v);
    return v;
  }
  std::string getString() {
    const auto n = get<std::uint32_t>();
    if (n > kMaxString || n > in_.size()) corrupt("a string is longer than what is left");
    std::string s(in_.substr(0, n));
    in_.remove_prefix(n);
    return s;
  }
  // A count of items of `itemBytes` each that must all still fit in what is left.
  std::size_t getCount(std::size_t itemBytes, const char* what) {
    const auto n = get<std::uint64_t>();
    if (itemBytes > 0 && n > in_.size() / itemBytes)
      corrupt(std::string("more ") + what + " than bytes left");
    return static_cast<std::size_t>(n);
  }
  template <typename T>
  std::vector<T> getArray(const char* what) {
    const std::size_t n = getCount(sizeof(T), what);
    std::vector<T> v(n);
    // memcpy's pointers must not be null even for zero bytes; an empty vector's data() may be.
    if (n > 0) std::memcpy(v.data(), in_.data(), n * sizeof(T));
    in_.remove_prefix(n * sizeof(T));
    return v;
  }
  std::size_t left() const { return in_.size(); }

 private:
  std::string_view in_;
};

WrapMode wrapFrom(std::uint8_t v) {
  if (v > static_cast<std::uint8_t>(WrapMode::kClampToEdge)) corrupt("an unknown wrap mode");
  return static_cast<WrapMode>(v);
}

// An enum stored as one byte, at most `last`.
template <typename E>
E enumFrom(std::uint8_t v, E last, const char* what) {
  if (v > static_cast<std::uint8_t>(last)) corrupt(std::string("an unknown ") + what);
  return static_cast<E>(v);
}

bool flagFrom(std::uint8_t v) {
  if (v > 1) corrupt("a flag is neither set nor clear");
  return v == 1;
}

// A material number that must be finite and within [lo, hi].
float numberIn(float v, float lo, float hi) {
  if (!std::isfinite(v) || v < lo || v > hi) corrupt("a material's number is out of range");
  return v;
}

glm::vec3 colourIn(const glm::vec3& v, float hi) {
  for (int i = 0; i < 3; ++i) numberIn(v[i], 0.0f, hi);
  return v;
}

// A material's bytes at least: the name's length and every fixed field.
constexpr std::size_t kMaterialBytes =
    4 + 1 + 16 + 4 + 4 + 12 + 12 + 4 + 4 + 4 + 1 + 1 + 1 + 1 + kMapKinds * (4 + 1 + 1 + 1 + 1 + 20);

}  // namespace

std::string serializeScene(const Scene& s) {
  Writer w;
  for (char c : kMagic) w.put(c);
  w.put(kVersion);
  w.putString(s.source.string());
  w.putString(s.stats.format);
  for (std::size_t n :
       {s.stats.meshes, s.stats.instances, s.stats.triangles, s.stats.skippedPrimitives})
    w.put<std::uint64_t>(n);
  w.put(s.bounds.min);
  w.put(s.bounds.max);
  w.put(s.bounds.center);
  w.put(s.bounds.radius);
  w.put<std::uint64_t>(s.materials.size());
  for (const Material& m : s.materials) {
    w.putString(m.name);
    w.put(static_cast<std::uint8_t>(m.model));
    w.put(m.baseColor);
    w.put(m.metallic);
    w.put(m.roughness);
    w.put(m.specularColor);
    w.put(m.emissive);
    w.put(m.normalScale);
    w.put(m.occlusionStrength);
    w.put(m.alphaCutoff);
    w.put(static_cast<std::uint8_t>(m.alphaMode));
    for (bool flag : {m.doubleSided, m.unlit, m.heightBump}) w.put<std::uint8_t>(flag ? 1 : 0);
    for (const TextureSlot& t : m.maps) {
      w.put<std::int32_t>(t.image);
      w.put(static_cast<std::uint8_t>(t.uvSet));
      w.put(static_cast<std::uint8_t>(t.wrapU));
      w.put(static_cast<std::uint8_t>(t.wrapV));
      w.put<std::uint8_t>(t.transformed ? 1 : 0);
      w.put(t.offset);
      w.put(t.scale);
      w.put(t.rotation);
    }
  }
  w.put<std::uint64_t>(s.textures.size());
  for (const TextureImage& t : s.textures) {
    w.putString(t.source);
    w.put<std::uint8_t>(t.srgb ? 1 : 0);
    w.put<std::int32_t>(t.width);
    w.put<std::int32_t>(t.height);
    w.putArray(t.rgba);
  }
  w.put<std::uint64_t>(s.meshes.size());
  for (const Mesh& m : s.meshes) {
    w.putArray(m.vertices);
    w.putArray(m.indices);
    w.put<std::int32_t>(m.material);
  }
  w.put<std::uint64_t>(s.instances.size());
  for (const Instance& i : s.instances) {
    w.put<std::int32_t>(i.mesh);
    w.put(i.transform);
  }
  w.put<std::uint64_t>(s.textureReports.size());
  for (const TextureReport& r : s.textureReports) {
    w.putString(r.reference);
    w.putString(r.resolved);
    w.put<std::uint8_t>(r.found ? 1 : 0);
  }
  w.put<std::uint64_t>(s.warnings.size());
  for (const std::string& warning : s.warnings) w.putString(warning);
  w.put<std::uint64_t>(s.sources.size());
  for (const SourceFile& f : s.sources) {
    w.putString(f.path);
    w.put<std::uint8_t>(f.found ? 1 : 0);
    w.put<std::uint64_t>(f.bytes);
    w.put<std::int64_t>(f.mtimeNs);
    w.putString(f.sha256);
  }
  w.putString(s.contentKey);
  const AnimationSummary& a = s.animation;
  w.put<std::uint64_t>(a.clips.size());
  for (const AnimationClip& c : a.clips) {
    w.putString(c.name);
    w.put(c.durationSeconds);
    for (std::uint64_t n : {c.channels, c.morphChannels, c.keys}) w.put(n);
  }
  for (std::uint64_t n : {a.unlistedClips, a.skinnedMeshes, a.joints, a.morphTargets}) w.put(n);
  return w.take();
}

std::shared_ptr<const Scene> deserializeScene(std::string_view blob,
                                              const SceneBlobLimits& limits) {
  if (blob.size() > limits.maxBytes) corrupt("it is larger than the limit");
  Reader r(blob);
  for (char c : kMagic)
    if (r.get<char>() != c) corrupt("it does not start with the scene magic");
  if (r.get<std::uint32_t>() != kVersion) corrupt("it is of another version");
  auto s = std::make_shared<Scene>();
  s->source = r.getString();
  s->stats.format = r.getString();
  s->stats.meshes = r.get<std::uint64_t>();
  s->stats.instances = r.get<std::uint64_t>();
  s->stats.triangles = r.get<std::uint64_t>();
  s->stats.skippedPrimitives = r.get<std::uint64_t>();
  s->bounds.min = r.get<glm::dvec3>();
  s->bounds.max = r.get<glm::dvec3>();
  s->bounds.center = r.get<glm::dvec3>();
  s->bounds.radius = r.get<double>();
  if (!finite(s->bounds.min) || !finite(s->bounds.max) || !finite(s->bounds.center) ||
      !std::isfinite(s->bounds.radius) || s->bounds.radius < 0)
    corrupt("its bounds are not finite");
  // Each record's smallest size bounds its count by the bytes left.
  s->materials.resize(r.getCount(kMaterialBytes, "materials"));
  if (s->materials.empty()) corrupt("it has no material");
  for (Material& m : s->materials) {
    m.name = r.getString();
    m.model = enumFrom(r.get<std::uint8_t>(), MaterialModel::kPhong, "material model");
    m.baseColor = r.get<glm::vec4>();
    colourIn(glm::vec3(m.baseColor), 1.0f);
    m.baseColor.a = numberIn(m.baseColor.a, 0.0f, 1.0f);
    m.metallic = numberIn(r.get<float>(), 0.0f, 1.0f);
    m.roughness = numberIn(r.get<float>(), 0.0f, 1.0f);
    m.specularColor = colourIn(r.get<glm::vec3>(), 1.0f);
    m.emissive = colourIn(r.get<glm::vec3>(), 1e4f);
    m.normalScale = numberIn(r.get<float>(), -100.0f, 100.0f);
    m.occlusionStrength = numberIn(r.get<float>(), 0.0f, 1.0f);
    m.alphaCutoff = numberIn(r.get<float>(), 0.0f, 1.0f);
    m.alphaMode = enumFrom(r.get<std::uint8_t>(), AlphaMode::kBlend, "alpha mode");
    m.doubleSided = flagFrom(r.get<std::uint8_t>());
    m.unlit = flagFrom(r.get<std::uint8_t>());
    m.heightBump = flagFrom(r.get<std::uint8_t>());
    for (TextureSlot& t : m.maps) {
      t.image = r.get<std::int32_t>();
      t.uvSet = r.get<std::uint8_t>();
      if (t.uvSet > 1) corrupt("a texture names a UV set other than 0 and 1");
      t.wrapU = wrapFrom(r.get<std::uint8_t>());
      t.wrapV = wrapFrom(r.get<std::uint8_t>());
      t.transformed = flagFrom(r.get<std::uint8_t>());
      t.offset = r.get<glm::vec2>();
      t.scale = r.get<glm::vec2>();
      t.rotation = r.get<float>();
      for (float f : {t.offset.x, t.offset.y, t.scale.x, t.scale.y, t.rotation})
        numberIn(f, -1e6f, 1e6f);
    }
  }
  s->textures.resize(r.getCount(4 + 1 + 8 + 8, "textures"));
  for (TextureImage& t : s->textures) {
    t.source = r.getString();
    t.srgb = flagFrom(r.get<std::uint8_t>());
    t.width = r.get<std::int32_t>();
    t.height = r.get<std::int32_t>();
    if (t.width < 1 || t.height < 1 || t.width > limits.maxTextureSide ||
        t.height > limits.maxTextureSide)
      corrupt("a texture's size is out of range");
    t.rgba = r.getArray<std::uint8_t>("texture bytes");
    if (t.rgba.size() != static_cast<std::size_t>(t.width) * t.height * 4)
      corrupt("a texture's bytes do not match its size");
  }
  for (const Material& m : s->materials)
    for (const TextureSlot& t : m.maps)
      if (t.image < -1 || t.image >= static_cast<int>(s->textures.size()))
        corrupt("a material names a texture that is not there");
  s->meshes.resize(r.getCount(8 + 8 + 4, "meshes"));
  std::size_t triangles = 0;
  for (Mesh& m : s->meshes) {
    m.vertices = r.getArray<Vertex>("vertices");
    m.indices = r.getArray<std::uint32_t>("indices");
    m.material = r.get<std::int32_t>();
    if (m.material < 0 || m.material >= static_cast<int>(s->materials.size()))
      corrupt("a mesh names a material that is not there");
    if (m.indices.size() % 3 != 0) corrupt("a mesh has a partial triangle");
    for (std::uint32_t i : m.indices)
      if (i >= m.vertices.size()) corrupt("a mesh indexes a vertex that is not there");
    for (const Vertex& v : m.vertices)
      if (!finite(v.position)) corrupt("a vertex position is not finite");
    // Normals, tangents, UVs and colours reach shaders only: non-finite ones draw nothing
    // sensible but harm nothing else, so they are not checked here.
    triangles += m.indices.size() / 3;
  }
  s->instances.resize(r.getCount(4 + 128, "instances"));
  std::size_t drawn = 0;
  for (Instance& i : s->instances) {
    i.mesh = r.get<std::int32_t>();
    i.transform = r.get<glm::dmat4>();
    if (i.mesh < 0 || i.mesh >= static_cast<int>(s->meshes.size()))
      corrupt("an instance names a mesh that is not there");
    for (int c = 0; c < 4; ++c)
      if (!std::isfinite(i.transform[c].x) || !std::isfinite(i.transform[c].y) ||
          !std::isfinite(i.transform[c].z) || !std::isfinite(i.transform[c].w))
        corrupt("an instance's transform is not finite");
    drawn += s->meshes[static_cast<std::size_t>(i.mesh)].indices.size() / 3;
  }
  if (limits.maxTriangles && (drawn > limits.maxTriangles || triangles > limits.maxTriangles))
    throw Error(ErrorCode::kLimitExceeded, std::to_string(drawn) +
                                               " triangles exceed the limit of " +
                                               std::to_string(limits.maxTriangles));
  s->textureReports.resize(r.getCount(4 + 4 + 1, "texture reports"));
  for (TextureReport& t : s->textureReports) {
    t.reference = r.getString();
    t.resolved = r.getString();
    const auto found = r.get<std::uint8_t>();
    if (found > 1) corrupt("a texture report is neither found nor missing");
    t.found = found == 1;
  }
  s->warnings.resize(r.getCount(4, "warnings"));
  for (std::string& w : s->warnings) w = r.getString();
  s->sources.resize(r.getCount(4 + 1 + 8 + 8 + 4, "source files"));
  for (SourceFile& f : s->sources) {
    f.path = r.getString();
    const auto found = r.get<std::uint8_t>();
    if (found > 1) corrupt("a source file is neither found nor missing");
    f.found = found == 1;
    f.bytes = r.get<std::uint64_t>();
    f.mtimeNs = r.get<std::int64_t>();
    f.sha256 = r.getString();
  }
  s->contentKey = r.getString();
  AnimationSummary& a = s->animation;
  a.clips.resize(r.getCount(4 + 8 + 3 * 8, "animation clips"));
  if (a.clips.size() > kMaxListedClips) corrupt("it lists more animation clips than allowed");
  for (AnimationClip& c : a.clips) {
    c.name = r.getString();
    if (!isPrintableName(c.name)) corrupt("a clip's name is too long or not printable");
    c.durationSeconds = r.get<double>();
    if (!std::isfinite(c.durationSeconds) || c.durationSeconds < 0 ||
        c.durationSeconds > kMaxClipSeconds)
      corrupt("a clip's duration is out of range");
    c.channels = r.get<std::uint64_t>();
    c.morphChannels = r.get<std::uint64_t>();
    c.keys = r.get<std::uint64_t>();
  }
  a.unlistedClips = r.get<std::uint64_t>();
  a.skinnedMeshes = r.get<std::uint64_t>();
  a.joints = r.get<std::uint64_t>();
  a.morphTargets = r.get<std::uint64_t>();
  if (r.left() != 0) corrupt("bytes follow the scene");
  s->id = newSceneId();
  return s;
}

}  // namespace atelier
