// Which texture coordinates a texture reads: KHR_texture_transform (uv' = T * R * S * uv,
// offsets in texture units, glTF's UV origin at the image's top-left) and texCoord 1, as
// properties of renders of generated files, in every style of materialStyles().
#include <numbers>

#include "material_suite.hpp"

namespace atelier::test {
namespace {

using nlohmann::json;

const glm::u8vec4 kRed{255, 0, 0, 255};
const glm::u8vec4 kBlue{0, 0, 255, 255};
const glm::u8vec4 kWhite{255, 255, 255, 255};
const glm::u8vec4 kBlack{0, 0, 0, 255};

// Whether each side of the quad (the left and right thirds, or the top and bottom ones) is
// red or blue: > 90% of its pixels (filtering where the halves meet and outlines stay out).
enum class Seen { kRed, kBlue, kNeither };

Seen colourOf(const Image& image, const Region& r) {
  if (fractionOf(image, r, isRed) > 0.9) return Seen::kRed;
  if (fractionOf(image, r, isBlue) > 0.9) return Seen::kBlue;
  return Seen::kNeither;
}

std::string name(Seen s) {
  return s == Seen::kRed ? "red" : s == Seen::kBlue ? "blue" : "neither";
}

using MaterialTextureTransform = MaterialTest;

// A quad whose base texture is `texture` with `transform` (none when empty).
GltfBuilder transformedQuad(const Image& texture, const json& transform) {
  GltfBuilder file;
  json info = {{"index", file.addTexture(texture)}};
  if (!transform.empty()) info["extensions"] = {{"KHR_texture_transform", transform}};
  file.addObject(makeQuad(),
                 file.addMaterial(dielectric(
                     {1, 1, 1, 1}, {{"pbrMetallicRoughness", {{"baseColorTexture", info}}}})));
  return file;
}

struct Case {
  const char* name;
  json transform;
  bool topBottom;      // texture: false = left red / right blue, true = top red / bottom blue
  Seen first, second;  // left and right (or top and bottom) of the quad
};

// Each case's colours follow from the spec's matrix with REPEAT wrapping: an offset of 0.5
// moves the texture half a width (the halves swap); a scale of 0.5 reads only the first half
// (the top one in V: glTF's v = 0 is the image's first row); rotation by pi maps u to -u
// whichever way it turns (the halves swap); the V offset is added after the scale.
TEST_P(MaterialTextureTransform, HalvesLandWhereTheSpecSays) {
  const Image leftRight = halvesImage(kRed, kBlue), topBottom = topBottomImage(kRed, kBlue);
  const std::vector<Case> cases = {
      {"none", json::object(), false, Seen::kRed, Seen::kBlue},
      {"offset-u", {{"offset", {0.5, 0.0}}}, false, Seen::kBlue, Seen::kRed},
      {"scale-u", {{"scale", {0.5, 1.0}}}, false, Seen::kRed, Seen::kRed},
      {"rotation-pi", {{"rotation", std::numbers::pi}}, false, Seen::kBlue, Seen::kRed},
      {"scale-v", {{"scale", {1.0, 0.5}}}, true, Seen::kRed, Seen::kRed},
      {"offset-scale-v",
       {{"offset", {0.0, 0.5}}, {"scale", {1.0, 0.5}}},
       true,
       Seen::kBlue,
       Seen::kBlue}};
  for (const Case& c : cases) {
    const GltfBuilder file = transformedQuad(c.topBottom ? topBottom : leftRight, c.transform);
    if (!c.transform.empty()) {
      const json used = file.document()["extensionsUsed"];
      ASSERT_NE(std::find(used.begin(), used.end(), "KHR_texture_transform"), used.end());
    }
    const Image image = render(file, std::string("transform-") + c.name, job());
    const Seen first = colourOf(image, c.topBottom ? quadPart(image, 0.2, 0.1, 0.8, 0.35)
                                                   : quadPart(image, 0.1, 0.2, 0.35, 0.8));
    const Seen second = colourOf(image, c.topBottom ? quadPart(image, 0.2, 0.65, 0.8, 0.9)
                                                    : quadPart(image, 0.65, 0.2, 0.9, 0.8));
    EXPECT_EQ(name(first), name(c.first)) << c.name << (c.topBottom ? ": top" : ": left");
    EXPECT_EQ(name(second), name(c.second)) << c.name << (c.topBottom ? ": bottom" : ": right");
  }
}

// Each texture has its own transform: the occlusion texture (left occluded) moved by half a
// width darkens the right half instead, while the base texture (untransformed, all white)
// stays. Ambient light only, where occlusion acts; 40 levels is a clear step.
TEST_P(MaterialTextureTransform, EachTextureHasItsOwn) {
  GltfBuilder file;
  const int base = file.addTexture(solidImage(kWhite));
  const int ao = file.addTexture(halvesImage(kBlack, kWhite));
  file.addObject(makeQuad(),
                 file.addMaterial(dielectric(
                     {0.8f, 0.8f, 0.8f, 1},
                     {{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", base}}}}},
                      {"occlusionTexture",
                       {{"index", ao},
                        {"extensions", {{"KHR_texture_transform", {{"offset", {0.5, 0.0}}}}}}}}})));
  const Image image = render(file, "transform-occlusion-only", ambientOnlyJob(1.0));
  const double left = luminance(meanRgb(image, quadPart(image, 0.1, 0.2, 0.4, 0.8)));
  const double right = luminance(meanRgb(image, quadPart(image, 0.6, 0.2, 0.9, 0.8)));
  EXPECT_LT(right, left - 40) << "left " << left << ", right " << right;
}

ATELIER_MATERIAL_STYLES(MaterialTextureTransform);

// --- texCoord 1: TEXCOORD_0 holds one point of the red half ((0.25, 0.25), not (0, 0):
// there REPEAT filtering mixes in the blue edge), TEXCOORD_1 spans the texture, and the base
// texture names set 1: both halves show.

using MaterialSecondUvSet = MaterialTest;

TEST_P(MaterialSecondUvSet, BaseTextureReadsTexCoordOne) {
  GltfBuilder file;
  MeshData quad = makeQuad();
  quad.uv1 = quad.uv0;
  quad.uv0.assign(4, {0.25f, 0.25f});
  const int texture = file.addTexture(halvesImage(kRed, kBlue));
  file.addObject(
      quad, file.addMaterial(dielectric(
                {1, 1, 1, 1}, {{"pbrMetallicRoughness",
                                {{"baseColorTexture", {{"index", texture}, {"texCoord", 1}}}}}})));
  const Image image = render(file, "texcoord-1", job());
  EXPECT_EQ(name(colourOf(image, quadPart(image, 0.1, 0.2, 0.35, 0.8))), "red");
  EXPECT_EQ(name(colourOf(image, quadPart(image, 0.65, 0.2, 0.9, 0.8))), "blue");
}

ATELIER_MATERIAL_STYLES(MaterialSecondUvSet);

}  // namespace
}  // namespace atelier::test
