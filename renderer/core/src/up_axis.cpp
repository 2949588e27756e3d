#include "atelier/core/up_axis.hpp"

#include "atelier/core/error.hpp"

namespace atelier {

namespace {

struct Named {
  const char* name;
  UpAxis axis;
};
constexpr Named kNames[] = {{"y", UpAxis::kY},     {"-y", UpAxis::kNegY}, {"z", UpAxis::kZ},
                            {"-z", UpAxis::kNegZ}, {"x", UpAxis::kX},     {"-x", UpAxis::kNegX}};

}  // namespace

UpAxis upAxisNamed(const std::string& name, const std::string& field) {
  std::string n = name;
  if (!n.empty() && n[0] == '+') n.erase(0, 1);
  for (char& c : n) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  for (const Named& k : kNames)
    if (n == k.name) return k.axis;
  throw Error(
      ErrorCode::kInvalidArgument,
      "unknown up axis '" + name + "' (y, -y, z, -z, x, -x: the model's axis that points up)",
      field);
}

const char* upAxisName(UpAxis axis) {
  for (const Named& k : kNames)
    if (k.axis == axis) return k.name;
  return "y";
}

glm::dmat4 upAxisRotation(UpAxis axis) {
  // Columns are where +X, +Y, +Z go.
  switch (axis) {
    case UpAxis::kZ:  // (x, y, z) -> (x, z, -y)
      return glm::dmat4({1, 0, 0, 0}, {0, 0, -1, 0}, {0, 1, 0, 0}, {0, 0, 0, 1});
    case UpAxis::kNegZ:  // (x, y, z) -> (x, -z, y)
      return glm::dmat4({1, 0, 0, 0}, {0, 0, 1, 0}, {0, -1, 0, 0}, {0, 0, 0, 1});
    case UpAxis::kX:  // (x, y, z) -> (-y, x, z)
      return glm::dmat4({0, 1, 0, 0}, {-1, 0, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1});
    case UpAxis::kNegX:  // (x, y, z) -> (y, -x, z)
      return glm::dmat4({0, -1, 0, 0}, {1, 0, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1});
    case UpAxis::kNegY:  // (x, y, z) -> (x, -y, -z)
      return glm::dmat4({1, 0, 0, 0}, {0, -1, 0, 0}, {0, 0, -1, 0}, {0, 0, 0, 1});
    default: return glm::dmat4(1.0);
  }
}

}  // namespace atelier
