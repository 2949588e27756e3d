// glTF alpha modes (OPAQUE, MASK with its cutoff, BLEND) and doubleSided, as properties of
// renders of generated files, in every style of materialStyles().
#include "material_suite.hpp"

namespace atelier::test {
namespace {

using nlohmann::json;

const glm::u8vec4 kClearRed{255, 0, 0, 0};
const glm::u8vec4 kRed{255, 0, 0, 255};

// A front quad in `front` at z = 0 over an opaque blue one of the same size at z = -0.5: seen
// head-on in a parallel view both cover the same pixels, so the back one shows exactly where
// the front one lets it.
GltfBuilder overBlue(const json& front, const Image& frontTexture) {
  GltfBuilder file;
  json material = front;
  material["pbrMetallicRoughness"]["baseColorTexture"] = {{"index", file.addTexture(frontTexture)}};
  file.addObject(makeQuad(1.0f, 0.0f), file.addMaterial(material));
  file.addObject(makeQuad(1.0f, -0.5f), file.addMaterial(dielectric({0, 0, 1, 1})));
  return file;
}

// The quad without the outer tenth of each side (outlines, filtering at the border).
Region inner(const Image& image) {
  return quadPart(image, 0.1, 0.1, 0.9, 0.9);
}

// --- MASK and OPAQUE.

using MaterialAlphaMask = MaterialTest;

// An 8x8 checker of clear and opaque red: half the cells are cut out, the blue behind shows
// there. 35-65% blue allows filtering at the cells' borders; the red cells lose some pixels to
// cel's outlines along the cut edges (the same checker made of geometry: 50% blue, 32% red
// in cel, 50/50 in phong), hence red > 25% and both together > 70%.
TEST_P(MaterialAlphaMask, CheckerCutsHalfTheQuad) {
  const json mask = dielectric({1, 1, 1, 1}, {{"alphaMode", "MASK"}, {"alphaCutoff", 0.5}});
  const Image image = render(overBlue(mask, checkerImage(kRed, kClearRed)), "mask-checker", job());
  const double blue = fractionOf(image, inner(image), isBlue);
  const double red = fractionOf(image, inner(image), isRed);
  EXPECT_GT(blue, 0.35) << "red " << red;
  EXPECT_LT(blue, 0.65) << "red " << red;
  EXPECT_GT(red, 0.25) << "blue " << blue;
  EXPECT_GT(red + blue, 0.7) << "red " << red << ", blue " << blue;
}

// The cutoff is the file's: alpha 0.4 (left) and 0.8 (right) against cutoff 0.6 cuts the left
// half only; against 0.3 neither (the default 0.5 would cut the left half in both).
TEST_P(MaterialAlphaMask, CutoffIsTheFilesOwn) {
  const Image texture = halvesImage({255, 0, 0, 102}, {255, 0, 0, 204});
  const auto halves = [&](double cutoff, const std::string& name) {
    const json mask = dielectric({1, 1, 1, 1}, {{"alphaMode", "MASK"}, {"alphaCutoff", cutoff}});
    const Image image = render(overBlue(mask, texture), name, job());
    return std::pair{fractionOf(image, quadPart(image, 0.1, 0.1, 0.4, 0.9), isBlue),
                     fractionOf(image, quadPart(image, 0.6, 0.1, 0.9, 0.9), isRed)};
  };
  const auto [leftBlue, rightRed] = halves(0.6, "mask-cutoff-0.6");
  EXPECT_GT(leftBlue, 0.9) << "the left half (alpha 0.4) should be cut at cutoff 0.6";
  EXPECT_GT(rightRed, 0.9);
  const auto [leftBlue3, rightRed3] = halves(0.3, "mask-cutoff-0.3");
  EXPECT_LT(leftBlue3, 0.1) << "nothing should be cut at cutoff 0.3";
  EXPECT_GT(rightRed3, 0.9);
}

// REGRESSION GUARD (passes today): OPAQUE ignores alpha, as the spec says, even a texture's
// alpha 0 (whose colour is still red: straight alpha).
TEST_P(MaterialAlphaMask, OpaqueIgnoresAlpha) {
  const json opaque = dielectric({1, 1, 1, 1}, {{"alphaMode", "OPAQUE"}});
  const Image image =
      render(overBlue(opaque, checkerImage(kRed, kClearRed)), "opaque-checker", job());
  EXPECT_GT(fractionOf(image, inner(image), isRed), 0.95);
}

ATELIER_MATERIAL_STYLES(MaterialAlphaMask);

// --- BLEND: a white quad of alpha 0.3.

using MaterialAlphaBlend = MaterialTest;

json whiteBlend() {
  return dielectric({1, 1, 1, 0.3f}, {{"alphaMode", "BLEND"}});
}

// Over an opaque green quad: the overlap is green lightened towards white, unlike either
// alone. Expected about 0.3 white + 0.7 green (linear (0.24, 0.81, 0.24): sRGB (136, 232,
// 136); blending sRGB values gives (70, 232, 70)); 40 levels separate it from each.
TEST_P(MaterialAlphaBlend, OverGreenMixesWithIt) {
  const RenderJob j = job();
  const auto centre = [&](const GltfBuilder& file, const std::string& name) {
    const Image image = render(file, name, j);
    return centreOf(image);
  };
  GltfBuilder both, green, white;
  const json opaqueGreen = dielectric({0, 1, 0, 1});
  both.addObject(makeQuad(1.0f, 0.0f), both.addMaterial(whiteBlend()));
  both.addObject(makeQuad(1.0f, -0.5f), both.addMaterial(opaqueGreen));
  green.addObject(makeQuad(1.0f, -0.5f), green.addMaterial(opaqueGreen));
  white.addObject(makeQuad(1.0f, 0.0f), white.addMaterial(dielectric({1, 1, 1, 1})));
  const glm::dvec3 mix = centre(both, "blend-over-green");
  const glm::dvec3 greenAlone = centre(green, "blend-green-alone");
  const glm::dvec3 whiteAlone = centre(white, "blend-white-opaque");
  EXPECT_GT(mix.g, mix.r + 40) << show(mix);
  EXPECT_GT(mix.g, mix.b + 40) << show(mix);
  EXPECT_GT(mix.r, greenAlone.r + 40) << show(mix) << " vs green " << show(greenAlone);
  EXPECT_LT(mix.r, whiteAlone.r - 40) << show(mix) << " vs white " << show(whiteAlone);
}

// Over the job's red background: red tinted towards white (0.3 white + 0.7 red: about
// (249, 136, 136)); red stays 60 above G and B, which rise above 40 (pure red has 0).
TEST_P(MaterialAlphaBlend, OverTheBackgroundColourMixesWithIt) {
  GltfBuilder file;
  file.addObject(makeQuad(), file.addMaterial(whiteBlend()));
  RenderJob j = job();
  j.background.color = {1, 0, 0};
  const Image image = render(file, "blend-over-red-background", j);
  const glm::dvec3 c = centreOf(image);
  EXPECT_GT(c.r, c.g + 60) << show(c);
  EXPECT_GT(c.g, 40) << show(c);
  EXPECT_GT(c.b, 40) << show(c);
  EXPECT_NEAR(meanAlpha(image, quadCentre(image)), 255, 1);
}

// Over a transparent background the output keeps the coverage: alpha about 0.3 (77; 50-110
// allows a renderer that composites coverage in another space).
TEST_P(MaterialAlphaBlend, OverTransparencyKeepsItsAlpha) {
  GltfBuilder file;
  file.addObject(makeQuad(), file.addMaterial(whiteBlend()));
  RenderJob j = job();
  j.background.transparent = true;
  const Image image = render(file, "blend-over-transparent", j);
  const double alpha = meanAlpha(image, quadCentre(image));
  EXPECT_GT(alpha, 50);
  EXPECT_LT(alpha, 110);
}

ATELIER_MATERIAL_STYLES(MaterialAlphaBlend);

// --- doubleSided: a single quad facing +Z, seen from behind (-Z).

using MaterialDoubleSided = MaterialTest;

GltfBuilder sidedQuad(bool doubleSided) {
  GltfBuilder file;
  file.addObject(makeQuad(), file.addMaterial(dielectric({0.8f, 0.8f, 0.8f, 1},
                                                         {{"doubleSided", doubleSided}})));
  return file;
}

RenderJob fromBehind(RenderJob j) {
  j.camera.azimuth = 180;
  j.background.transparent = true;
  return j;
}

// Single-sided: the back face is culled, the background shows (alpha 0); seen from the front
// the same quad is there (alpha 255).
TEST_P(MaterialDoubleSided, SingleSidedBackIsCulled) {
  const Image back = render(sidedQuad(false), "single-sided-back", fromBehind(job()));
  EXPECT_EQ(meanAlpha(back, quadCentre(back)), 0);
  RenderJob front = job();
  front.background.transparent = true;
  const Image image = render(sidedQuad(false), "single-sided-front", front);
  EXPECT_EQ(meanAlpha(image, quadCentre(image)), 255);
}

// REGRESSION GUARD (passes today): double-sided, the back is drawn and lit as the front is
// (its normal turned to the viewer, the light beside the viewer): within 10 levels of the
// front view and not dark.
TEST_P(MaterialDoubleSided, DoubleSidedBackIsLitLikeTheFront) {
  RenderJob j = job();
  // pbr's studio is lit differently from behind; a uniform environment lights both alike.
  if (GetParam() == "pbr") j.params["environment"] = std::string("white");
  const Image back = render(sidedQuad(true), "double-sided-back", fromBehind(j));
  j.background.transparent = true;
  const Image front = render(sidedQuad(true), "double-sided-front", j);
  const glm::dvec3 b = centreOf(back), f = centreOf(front);
  EXPECT_EQ(meanAlpha(back, quadCentre(back)), 255);
  EXPECT_GT(luminance(b), 60) << show(b);
  EXPECT_LT(maxChannelDifference(b, f), 10) << show(b) << " vs front " << show(f);
}

ATELIER_MATERIAL_STYLES(MaterialDoubleSided);

}  // namespace
}  // namespace atelier::test
