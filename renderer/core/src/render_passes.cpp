#include "atelier/core/render_passes.hpp"

#include "atelier/core/error.hpp"

namespace atelier {

namespace {

constexpr RenderPass kOrder[] = {kPassDepth, kPassNormal, kPassMask, kPassId, kPassMaterial};

}  // namespace

const char* passName(RenderPass pass) {
  switch (pass) {
    case kPassDepth: return "depth";
    case kPassNormal: return "normal";
    case kPassMask: return "mask";
    case kPassId: return "id";
    case kPassMaterial: return "material";
  }
  return "depth";
}

std::vector<RenderPass> passesOf(unsigned mask) {
  std::vector<RenderPass> out;
  for (const RenderPass p : kOrder)
    if (mask & p) out.push_back(p);
  return out;
}

unsigned passesNamed(const std::string& list, const std::string& field) {
  unsigned mask = 0;
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t comma = std::min(list.find(',', start), list.size());
    const std::string name = list.substr(start, comma - start);
    start = comma + 1;
    if (name.empty() && comma == list.size() && mask == 0 && list.empty()) break;
    if (name == "beauty") continue;
    bool known = false;
    for (const RenderPass p : kOrder)
      if (name == passName(p)) mask |= p, known = true;
    if (!known)
      throw Error(ErrorCode::kInvalidArgument,
                  "unknown pass '" + name + "' (beauty, depth, normal, mask, id, material)", field);
  }
  return mask;
}

}  // namespace atelier
