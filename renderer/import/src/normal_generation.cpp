#include "normal_generation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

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

}  // namespace

void generateMissingNormals(Mesh& mesh, const std::vector<bool>& missing, float creaseDegrees) {
  if (std::find(missing.begin(), missing.end(), true) == missing.end()) return;
  const std::size_t triangles = mesh.indices.size() / 3;
  std::vector<glm::vec3> faceNormal(triangles, glm::vec3(0.0f));
  // The corners that need a normal, sorted by position: each run of equal positions is the
  // triangles around one point (16 bytes a corner, about what Assimp's SpatialSort takes).
  struct Corner {
    PositionKey key;
    std::uint32_t triangle;
  };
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
        corners.push_back({keyOf(mesh.vertices[v].position), static_cast<std::uint32_t>(t)});
    }
  }
  std::sort(corners.begin(), corners.end(),
            [](const Corner& l, const Corner& r) { return l.key < r.key; });
  const auto trianglesAt = [&](const glm::vec3& p) {
    const PositionKey key = keyOf(p);
    const auto range =
        std::equal_range(corners.begin(), corners.end(), Corner{key, 0},
                         [](const Corner& l, const Corner& r) { return l.key < r.key; });
    return range;
  };
  const float cosCrease = std::cos(creaseDegrees * 3.14159265f / 180.0f);
  // Per original vertex, the normals given to its corners so far and the vertex holding each.
  std::vector<std::vector<std::pair<glm::vec3, std::uint32_t>>> given(mesh.vertices.size());
  const std::size_t original = mesh.vertices.size();
  for (std::size_t t = 0; t < triangles; ++t)
    for (std::size_t k = 0; k < 3; ++k) {
      std::uint32_t& index = mesh.indices[3 * t + k];
      const std::uint32_t v = index;
      if (v >= original || !missing[v]) continue;
      glm::vec3 sum(0.0f);
      const auto [from, to] = trianglesAt(mesh.vertices[v].position);
      for (auto it = from; it != to; ++it) {
        const glm::vec3& g = faceNormal[it->triangle];
        if (glm::dot(faceNormal[t], g) >= cosCrease || faceNormal[t] == glm::vec3(0.0f)) sum += g;
      }
      const float length = glm::length(sum);
      const glm::vec3 n =
          length > 1e-12f && std::isfinite(length) ? sum / length : glm::vec3(0.0f, 1.0f, 0.0f);
      auto& list = given[v];
      const auto same = std::find_if(list.begin(), list.end(),
                                     [&](const auto& e) { return glm::dot(e.first, n) > 0.9999f; });
      if (same != list.end()) {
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
}

}  // namespace atelier
