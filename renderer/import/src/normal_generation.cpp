#include "normal_generation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <optional>

namespace atelier {

namespace {

// A position's exact bits: corners at the same point share it, whatever their vertex index.
struct PositionKey {
  std::uint32_t x, y, z;
  bool operator<(const PositionKey& o) const {
    return x != o.x ? x < o.x : y != o.y ? y < o.y : z < o.z;
  }
  bool operator==(const PositionKey& o) const { return x == o.x && y == o.y && z == o.z; }
};
PositionKey keyOf(const glm::vec3& p) {
  PositionKey k{};
  const glm::vec3 q = p + glm::vec3(0.0f);  // folds -0 into 0: the same point either way
  std::memcpy(&k.x, &q.x, 4);
  std::memcpy(&k.y, &q.y, 4);
  std::memcpy(&k.z, &q.z, 4);
  return k;
}

// The most face normals one corner is compared with, and the most normals one vertex keeps
// looking through for a copy to share. Real meshes meet a handful of triangles at a point;
// a hostile file can put every triangle at one point, where comparing each corner with all of
// them was quadratic (20,000 copies of one face took 1 s, 200,000 would take 100 s). Past
// these, work per corner stays bounded: equal normals are counted once, and a point with
// more distinct normals than this is smooth when they all lie within half the crease of their
// mean (a sphere's pole), else flat.
constexpr std::size_t kMaxComparedNormals = 64;
constexpr std::size_t kMaxSharedCopies = 64;

struct Corner {
  PositionKey key;
  std::uint32_t corner;  // 3 * triangle + k
};

// A face normal around one point and how many of the point's triangles have it.
struct CountedNormal {
  glm::vec3 normal;
  float count;
};

// Any strict order in which equal normals are neighbours (face normals are finite or zero).
bool normalLess(const glm::vec3& a, const glm::vec3& b) {
  return a.x != b.x ? a.x < b.x : a.y != b.y ? a.y < b.y : a.z < b.z;
}

// The distinct normals among `normals` with their counts, or nothing when there are more
// than kMaxComparedNormals of them.
std::vector<CountedNormal> distinctNormals(std::vector<glm::vec3>& normals) {
  std::sort(normals.begin(), normals.end(), normalLess);
  std::vector<CountedNormal> out;
  for (const glm::vec3& n : normals) {
    if (!out.empty() && out.back().normal == n) {
      out.back().count += 1.0f;
      continue;
    }
    if (out.size() == kMaxComparedNormals) return {};
    out.push_back({n, 1.0f});
  }
  return out;
}

}  // namespace

void generateMissingNormals(Mesh& mesh, const std::vector<bool>& missing, float creaseDegrees) {
  if (std::find(missing.begin(), missing.end(), true) == missing.end()) return;
  const std::size_t triangles = mesh.indices.size() / 3;
  std::vector<glm::vec3> faceNormal(triangles, glm::vec3(0.0f));
  // The corners that need a normal, sorted by position: each run of equal positions is the
  // triangles around one point (16 bytes a corner, about what Assimp's SpatialSort takes).
  std::vector<Corner> corners;
  for (std::size_t t = 0; t < triangles; ++t) {
    const glm::vec3& a = mesh.vertices[mesh.indices[3 * t]].position;
    const glm::vec3& b = mesh.vertices[mesh.indices[3 * t + 1]].position;
    const glm::vec3& c = mesh.vertices[mesh.indices[3 * t + 2]].position;
    const glm::vec3 n = glm::cross(b - a, c - a);
    const float length = glm::length(n);
    if (length > 0.0f && std::isfinite(length)) faceNormal[t] = n / length;
    for (std::size_t k = 0; k < 3; ++k) {
      const std::uint32_t v = mesh.indices[3 * t + k];
      if (missing[v])
        corners.push_back(
            {keyOf(mesh.vertices[v].position), static_cast<std::uint32_t>(3 * t + k)});
    }
  }
  // Stable: within one point, corners keep their order in the file, so which corner keeps the
  // original vertex and which get copies does not depend on the sort.
  std::stable_sort(corners.begin(), corners.end(),
                   [](const Corner& l, const Corner& r) { return l.key < r.key; });
  const float cosCrease = std::cos(creaseDegrees * 3.14159265f / 180.0f);
  const float cosHalfCrease = std::cos(creaseDegrees * 3.14159265f / 360.0f);
  // Per original vertex, the normals given to its corners so far and the vertex holding each.
  std::vector<std::vector<std::pair<glm::vec3, std::uint32_t>>> given(mesh.vertices.size());
  std::vector<glm::vec3> around;
  for (std::size_t from = 0; from < corners.size();) {
    std::size_t to = from + 1;
    while (to < corners.size() && corners[to].key == corners[from].key) ++to;
    // The face normals around this point, each with its weight.
    around.clear();
    for (std::size_t i = from; i < to; ++i) around.push_back(faceNormal[corners[i].corner / 3]);
    std::vector<CountedNormal> normals;
    bool flat = false;
    std::optional<glm::vec3> everyOne;  // the sum every corner of this point gets
    if (around.size() <= kMaxComparedNormals) {
      for (const glm::vec3& n : around) normals.push_back({n, 1.0f});
    } else {
      normals = distinctNormals(around);
      if (normals.empty()) {
        // Many distinct normals: a UV sphere's pole, a cone's apex, a CAD fan. When every one
        // is within half the crease angle of their mean, any two are within the crease of
        // each other, so every corner gets the sum of all (what comparing them all would
        // give), in one pass. Otherwise, the point is shaded flat.
        glm::vec3 sum(0.0f);
        for (const glm::vec3& n : around) sum += n;
        const float length = glm::length(sum);
        const glm::vec3 mean = length > 1e-12f ? sum / length : glm::vec3(0.0f);
        const bool smooth =
            length > 1e-12f && std::all_of(around.begin(), around.end(), [&](const glm::vec3& n) {
              return n == glm::vec3(0.0f) || glm::dot(n, mean) >= cosHalfCrease;
            });
        if (smooth)
          everyOne = sum;
        else
          flat = true;
      }
    }
    for (std::size_t i = from; i < to; ++i) {
      std::uint32_t& index = mesh.indices[corners[i].corner];
      const std::uint32_t v = index;
      const glm::vec3& own = faceNormal[corners[i].corner / 3];
      glm::vec3 sum = flat ? own : everyOne.value_or(glm::vec3(0.0f));
      for (const CountedNormal& g : normals)
        if (glm::dot(own, g.normal) >= cosCrease || own == glm::vec3(0.0f))
          sum += g.count * g.normal;
      const float length = glm::length(sum);
      const glm::vec3 n =
          length > 1e-12f && std::isfinite(length) ? sum / length : glm::vec3(0.0f, 1.0f, 0.0f);
      auto& list = given[v];
      const auto searched =
          list.begin() + static_cast<std::ptrdiff_t>(std::min(list.size(), kMaxSharedCopies));
      const auto same = std::find_if(list.begin(), searched,
                                     [&](const auto& e) { return glm::dot(e.first, n) > 0.9999f; });
      if (same != searched) {
        index = same->second;
        continue;
      }
      std::uint32_t target = v;
      if (!list.empty()) {  // another side of a crease: a copy of the vertex
        target = static_cast<std::uint32_t>(mesh.vertices.size());
        const Vertex copy = mesh.vertices[v];  // push_back may move the vector's storage
        mesh.vertices.push_back(copy);
      }
      mesh.vertices[target].normal = n;
      list.emplace_back(n, target);
      index = target;
    }
    from = to;
  }
}

}  // namespace atelier
