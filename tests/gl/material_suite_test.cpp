// glTF materials beyond the base colour, as properties of renders of generated files (no
// goldens): emissive, normal maps, metallic-roughness textures, occlusion, unlit and
// specular-glossiness, in every style of materialStyles(). Alpha modes and sidedness are in
// material_alpha_test.cpp, texture coordinates in material_uv_test.cpp.
#include <cmath>

#include "material_suite.hpp"

namespace atelier::test {
namespace {

using nlohmann::json;

const glm::u8vec4 kWhite{255, 255, 255, 255};
const glm::u8vec4 kBlack{0, 0, 0, 255};

// --- Emissive: light that needs no light.

using MaterialEmissive = MaterialTest;

// Orange emission in sRGB levels: linear (1, 0.5, 0) is (255, 188, 0); R > 200 and G > 100
// allow a tone curve (ACES maps 1.0 to ~230, 0.5 to ~200), B < 80 tells orange from white.
void expectOrange(const Image& image) {
  const glm::dvec3 c = centreOf(image);
  EXPECT_GT(c.r, 200) << show(c);
  EXPECT_GT(c.g, 100) << show(c);
  EXPECT_LT(c.b, 80) << show(c);
}

TEST_P(MaterialEmissive, FactorGlowsWithoutLight) {
  GltfBuilder file;
  file.addObject(makeQuad(),
                 file.addMaterial(dielectric({0, 0, 0, 1}, {{"emissiveFactor", {1.0, 0.5, 0.0}}})));
  // No key light, no ambient: a black base colour stays black, only emission shows.
  expectOrange(render(file, "emissive-factor", ambientOnlyJob(0.0)));
}

// The texture (sRGB orange) times the factor (0.5 grey) times the strength (2) is the same
// orange: without the strength R is 188 (< 200), without the texture the quad is grey-white.
TEST_P(MaterialEmissive, TextureTimesFactorTimesStrength) {
  GltfBuilder file;
  const int orange = file.addTexture(solidImage({255, 188, 0, 255}));
  file.addObject(
      makeQuad(),
      file.addMaterial(dielectric(
          {0, 0, 0, 1},
          {{"emissiveFactor", {0.5, 0.5, 0.5}},
           {"emissiveTexture", {{"index", orange}}},
           {"extensions", {{"KHR_materials_emissive_strength", {{"emissiveStrength", 2.0}}}}}})));
  expectOrange(render(file, "emissive-texture-strength", ambientOnlyJob(0.0)));
}

ATELIER_MATERIAL_STYLES(MaterialEmissive);

// --- Normal maps: a flat quad with 8 stripes of tangent-space normals tilted 45 degrees,
// alternately one way and the other, lit from the side they tilt to or from.

using MaterialNormalMap = MaterialTest;

// Normals (+-0.7, 0, 0.7) (vertical stripes, tilted right first) or (0, +-0.7, 0.7)
// (horizontal stripes, tilted up the image first), stored as 0.5 + 0.5 n.
Image stripedNormals(bool horizontal) {
  return horizontal ? stripesImage({128, 217, 217, 255}, {128, 38, 217, 255}, 8, 8, true)
                    : stripesImage({217, 128, 217, 255}, {38, 128, 217, 255}, 8, 8);
}

// `tangentX`: 0 = no TANGENT attribute (the renderer makes them), else the file's tangent
// is (tangentX, 0, 0, 1): +1 is the quad's +U direction, whose bitangent cross(N, T) * w is
// +Y, the image's up.
GltfBuilder stripedQuad(bool normalMap, float tangentX, bool horizontal = false) {
  GltfBuilder file;
  MeshData quad = makeQuad();
  if (tangentX != 0) quad.tangents.assign(4, {tangentX, 0, 0, 1});
  json material = dielectric({0.8f, 0.8f, 0.8f, 1});
  if (normalMap)
    material["normalTexture"] = {{"index", file.addTexture(stripedNormals(horizontal))}};
  file.addObject(quad, file.addMaterial(material));
  return file;
}

// From the left (vertical stripes) or from above (horizontal ones), 60 degrees off the view:
// N.L is 0.97 on stripes tilted towards the light, 0 on the others, 0.5 on a flat quad.
RenderJob sideLit(RenderJob j, bool fromAbove = false) {
  j.light.azimuth = fromAbove ? 0 : -60;
  j.light.elevation = fromAbove ? 60 : 0;
  j.light.ambient = 0.1;
  return j;
}

Region stripeArea(const Image& image) {
  return quadPart(image, 0.1, 0.1, 0.9, 0.9);
}

// Luminance across the stripes: per column (vertical stripes) or per row (horizontal ones).
std::vector<double> stripeProfile(const Image& image, bool horizontal = false) {
  return horizontal ? rowLuminance(image, stripeArea(image))
                    : columnLuminance(image, stripeArea(image));
}

// What the profile should look like: +1 on the lit stripes, -1 on the others, the first
// (leftmost or topmost) lit when `firstLit`.
std::vector<double> expectedProfile(const Image& image, bool firstLit, bool horizontal = false) {
  const Region r = stripeArea(image);
  std::vector<double> out;
  const int from = horizontal ? r.y0 : r.x0, to = horizontal ? r.y1 : r.x1;
  const int side = horizontal ? image.height : image.width;
  for (int i = from; i < to; ++i) {
    const double u = ((i + 0.5) / side - 0.05) / 0.9;  // quad UV of the pixel's centre
    const bool first = static_cast<int>(std::floor(u * 8)) % 2 == 0;
    out.push_back(first == firstLit ? 1.0 : -1.0);
  }
  return out;
}

// The stripes show (20 levels of deviation, a fraction of the ~100 expected; the flat quad's
// columns are all alike: one normal, a parallel view) where the spec puts them: the profile
// follows the expected square wave (correlation > 0.4: stripes made of geometry give 0.9 in
// phong, 0.55 in cel, whose outlines mark every stripe's edges; the wrong stripes lit give
// about -0.5, none 0).
void expectStripes(const Image& flat, const Image& mapped, bool firstLit, bool horizontal) {
  const double flatSd = standardDeviation(stripeProfile(flat, horizontal));
  const std::vector<double> profile = stripeProfile(mapped, horizontal);
  EXPECT_GT(standardDeviation(profile), 20.0) << "flat " << flatSd;
  EXPECT_GT(standardDeviation(profile), 4 * flatSd + 5) << "flat " << flatSd;
  EXPECT_GT(correlation(profile, expectedProfile(mapped, firstLit, horizontal)), 0.4)
      << "the stripes lit are the wrong ones";
}

// Lit from the left, the stripes tilted left (the second, fourth, ...) are the bright ones.
TEST_P(MaterialNormalMap, StripesShowWithTangentsFromTheFile) {
  const RenderJob j = sideLit(job());
  expectStripes(render(stripedQuad(false, 1), "normal-flat", j),
                render(stripedQuad(true, 1), "normal-file-tangents", j), false, false);
}

TEST_P(MaterialNormalMap, StripesShowWithGeneratedTangents) {
  const RenderJob j = sideLit(job());
  expectStripes(render(stripedQuad(false, 0), "normal-flat-no-tangents", j),
                render(stripedQuad(true, 0), "normal-generated-tangents", j), false, false);
}

// A file's tangents are used, not replaced: tangents along -U turn every stripe the other
// way, so the first stripe is the bright one.
TEST_P(MaterialNormalMap, FileTangentsDecideTheStripesDirection) {
  const RenderJob j = sideLit(job());
  expectStripes(render(stripedQuad(false, -1), "normal-flat-minus-u", j),
                render(stripedQuad(true, -1), "normal-tangent-minus-u", j), true, false);
}

// Green is up the image (+Y of tangent space is the bitangent cross(N, T) * w): lit from
// above, the top stripe (tilted +Y) is bright, with the file's tangents and with generated
// ones alike.
TEST_P(MaterialNormalMap, GreenPointsUpTheImage) {
  const RenderJob j = sideLit(job(), true);
  expectStripes(render(stripedQuad(false, 1, true), "normal-rows-flat", j),
                render(stripedQuad(true, 1, true), "normal-rows-file-tangents", j), true, true);
  expectStripes(render(stripedQuad(false, 0, true), "normal-rows-flat-no-tangents", j),
                render(stripedQuad(true, 0, true), "normal-rows-generated-tangents", j), true,
                true);
}

ATELIER_MATERIAL_STYLES(MaterialNormalMap);

// --- Metallic-roughness: the texture's B is metalness, G roughness, times the factors.

using MaterialMetallicRoughness = MaterialTest;

const glm::u8vec4 kBrown{150, 90, 40, 255};

// Factors left at their defaults (1, 1): the texture alone decides.
GltfBuilder brownQuad(glm::u8vec4 metallicRoughness) {
  GltfBuilder file;
  json pbr = {
      {"baseColorTexture", {{"index", file.addTexture(solidImage(kBrown))}}},
      {"metallicRoughnessTexture", {{"index", file.addTexture(solidImage(metallicRoughness))}}}};
  file.addObject(makeQuad(), file.addMaterial({{"pbrMetallicRoughness", pbr}}));
  return file;
}

// The same look from factors, no metallic-roughness texture.
GltfBuilder brownQuadByFactors(double metallic, double roughness) {
  GltfBuilder file;
  json pbr = {{"baseColorTexture", {{"index", file.addTexture(solidImage(kBrown))}}},
              {"metallicFactor", metallic},
              {"roughnessFactor", roughness}};
  file.addObject(makeQuad(), file.addMaterial({{"pbrMetallicRoughness", pbr}}));
  return file;
}

// A rough dielectric by texture (B = 0, G = 255) is its base colour lit: brown, R > G > B by
// clear steps (the texture is 150/90/40), neither washed out by a white metal's reflection
// (B stays < 120) nor dark (R > 60). Fails today in phong (the factors' white metal washes it
// out); REGRESSION GUARD in cel, whose highlight ignores the material today.
TEST_P(MaterialMetallicRoughness, RoughDielectricByTextureLooksBrown) {
  const glm::dvec3 c =
      centreOf(render(brownQuad({0, 255, 0, 255}), "mr-texture-dielectric", job()));
  EXPECT_GT(c.r, c.g + 15) << show(c);
  EXPECT_GT(c.g, c.b + 15) << show(c);
  EXPECT_GT(c.r, 60) << show(c);
  EXPECT_LT(c.b, 120) << show(c);
}

// The texture multiplies the factors: texture (metal 0, rough 1) x factors (1, 1) looks as
// factors (0, 1) do, texture (metal 1, smooth 0) as factors (1, 0). 12 levels of slack is
// filtering and 8-bit rounding. Fails today in phong; REGRESSION GUARD in cel, which ignores
// metalness and roughness today.
TEST_P(MaterialMetallicRoughness, TextureScalesTheFactors) {
  const RenderJob j = job();
  const glm::dvec3 dielectricTex =
      centreOf(render(brownQuad({0, 255, 0, 255}), "mr-texture-dielectric", j));
  const glm::dvec3 metalTex = centreOf(render(brownQuad({0, 0, 255, 255}), "mr-texture-metal", j));
  const glm::dvec3 dielectricFac =
      centreOf(render(brownQuadByFactors(0, 1), "mr-factor-dielectric", j));
  const glm::dvec3 metalFac = centreOf(render(brownQuadByFactors(1, 0), "mr-factor-metal", j));
  EXPECT_LT(maxChannelDifference(dielectricTex, dielectricFac), 12)
      << show(dielectricTex) << " vs " << show(dielectricFac);
  EXPECT_LT(maxChannelDifference(metalTex, metalFac), 12)
      << show(metalTex) << " vs " << show(metalFac);
}

// A metal has no diffuse term: with the key light off the mirror direction (the job's light,
// 40 degrees right and 30 up) a smooth metal's look hardly changes when the light goes out
// (< 10 levels), whatever it reflects of the ambient or environment, while the rough
// dielectric darkens clearly (> 40 levels: its N.L is 0.66).
TEST_P(MaterialMetallicRoughness, MetalByTextureTakesNoDiffuseLight) {
  RenderJob lit = job(), dark = job();
  // pbr's environment lights both quads as well; what is measured is the key light's share.
  if (GetParam() == "pbr")
    lit.params["environment_intensity"] = dark.params["environment_intensity"] = 0.0;
  dark.light.intensity = 0;
  const auto change = [&](const GltfBuilder& file, const std::string& name) {
    const glm::dvec3 on = centreOf(render(file, name + "-lit", lit));
    const glm::dvec3 off = centreOf(render(file, name + "-unlit", dark));
    return maxChannelDifference(on, off);
  };
  EXPECT_LT(change(brownQuad({0, 0, 255, 255}), "mr-metal"), 10);
  EXPECT_GT(change(brownQuad({0, 255, 0, 255}), "mr-dielectric"), 40);
}

ATELIER_MATERIAL_STYLES(MaterialMetallicRoughness);

// --- Occlusion: darkens ambient light where the texture (R) is dark, by `strength`.

using MaterialOcclusion = MaterialTest;

GltfBuilder occludedQuad(double strength) {
  GltfBuilder file;
  const int ao = file.addTexture(halvesImage(kBlack, kWhite));
  file.addObject(makeQuad(), file.addMaterial(dielectric(
                                 {0.8f, 0.8f, 0.8f, 1},
                                 {{"occlusionTexture", {{"index", ao}, {"strength", strength}}}})));
  return file;
}

// Lit by ambient light only. Full strength: the occluded (left) half is clearly (40 levels)
// darker than the open one; strength 0: the halves match (4 levels: filtering and rounding).
TEST_P(MaterialOcclusion, DarkensAmbientByItsStrength) {
  const RenderJob j = ambientOnlyJob(1.0);
  const auto halves = [&](double strength, const std::string& name) {
    const Image image = render(occludedQuad(strength), name, j);
    return std::pair{luminance(meanRgb(image, quadPart(image, 0.1, 0.2, 0.4, 0.8))),
                     luminance(meanRgb(image, quadPart(image, 0.6, 0.2, 0.9, 0.8)))};
  };
  const auto [left, right] = halves(1.0, "occlusion-strength-1");
  EXPECT_LT(left, right - 40) << "left " << left << ", right " << right;
  const auto [left0, right0] = halves(0.0, "occlusion-strength-0");
  EXPECT_NEAR(left0, right0, 4.0);
  EXPECT_GT(right0, 40) << "ambient light should light the quad";
}

ATELIER_MATERIAL_STYLES(MaterialOcclusion);

// --- KHR_materials_unlit: the base colour as it is, whatever the light.

using MaterialUnlit = MaterialTest;

// A sphere, whose lit shading would vary across it: unlit, every pixel inside 80% of its
// radius (clear of outlines and rim light) is the base colour sRGB-encoded, +-3 levels
// (8-bit rounding, a driver's sRGB curve), with no light and with a light of intensity 2.
TEST_P(MaterialUnlit, SphereShowsExactlyItsBaseColour) {
  GltfBuilder file;
  json material = dielectric({0.2f, 0.6f, 0.9f, 1},
                             {{"extensions", {{"KHR_materials_unlit", json::object()}}}});
  file.addObject(makeUvSphere(24, 48, 1.0f), file.addMaterial(material));
  const glm::dvec3 expected(124, 203, 243);  // sRGB of linear 0.2, 0.6, 0.9
  for (double intensity : {0.0, 2.0}) {
    RenderJob j = job();
    j.light.intensity = intensity;
    const Image image = render(file, "unlit-intensity-" + std::to_string(int(intensity)), j);
    const double cx = image.width / 2.0, cy = image.height / 2.0, radius = 0.45 * image.width;
    int off = 0, inside = 0;
    for (int y = 0; y < image.height; ++y)
      for (int x = 0; x < image.width; ++x) {
        if (std::hypot(x + 0.5 - cx, y + 0.5 - cy) > 0.8 * radius) continue;
        const std::uint8_t* p = image.pixel(x, y);
        ++inside;
        off += maxChannelDifference(glm::dvec3(p[0], p[1], p[2]), expected) > 3;
      }
    EXPECT_EQ(off, 0) << off << " of " << inside << " pixels differ, intensity " << intensity
                      << ", centre "
                      << show(meanRgb(image, {int(cx) - 1, int(cy) - 1, int(cx) + 1, int(cy) + 1}));
  }
}

ATELIER_MATERIAL_STYLES(MaterialUnlit);

// --- KHR_materials_pbrSpecularGlossiness: read as what it means, not as its absent
// metallic-roughness defaults (white, metallic 1).

using MaterialSpecularGlossiness = MaterialTest;

// Diffuse red, no specular, rough: looks like the red rough dielectric (+-30 levels: the
// dielectric's 4% reflection, which specular 0 lacks, lifts its dark channels by up to ~20),
// clearly red (R 60 above G and B).
TEST_P(MaterialSpecularGlossiness, DiffuseRedLooksLikeARedDielectric) {
  GltfBuilder specGloss;
  specGloss.addObject(makeQuad(),
                      specGloss.addMaterial({{"extensions",
                                              {{"KHR_materials_pbrSpecularGlossiness",
                                                {{"diffuseFactor", {0.8, 0.1, 0.1, 1.0}},
                                                 {"specularFactor", {0.0, 0.0, 0.0}},
                                                 {"glossinessFactor", 0.0}}}}}}));
  GltfBuilder metalRough;
  metalRough.addObject(makeQuad(), metalRough.addMaterial(dielectric({0.8f, 0.1f, 0.1f, 1})));
  const RenderJob j = job();
  const Image sg = render(specGloss, "spec-gloss-red", j);
  const Image mr = render(metalRough, "spec-gloss-reference", j);
  const glm::dvec3 a = centreOf(sg), b = centreOf(mr);
  EXPECT_GT(a.r, a.g + 60) << show(a);
  EXPECT_GT(a.r, a.b + 60) << show(a);
  EXPECT_LT(maxChannelDifference(a, b), 30) << show(a) << " vs " << show(b);
}

// A spec-gloss metal (black diffuse, a gold specular: the WaterBottle's spec-gloss twin) is
// converted as the Khronos converter does: it looks like the metal-rough gold (base gold,
// metallic 1) within 12 levels (the converter's base colour is the specular minus 4%), not a
// black dielectric with a gold highlight (before: its ambient reflection was lost, the centre
// black).
TEST_P(MaterialSpecularGlossiness, AGoldSpecularIsAGoldMetal) {
  const glm::dvec3 gold(1.0, 0.766, 0.336);
  GltfBuilder specGloss;
  specGloss.addObject(makeQuad(),
                      specGloss.addMaterial({{"extensions",
                                              {{"KHR_materials_pbrSpecularGlossiness",
                                                {{"diffuseFactor", {0.0, 0.0, 0.0, 1.0}},
                                                 {"specularFactor", {gold.r, gold.g, gold.b}},
                                                 {"glossinessFactor", 0.5}}}}}}));
  GltfBuilder metalRough;
  metalRough.addObject(makeQuad(),
                       metalRough.addMaterial({{"pbrMetallicRoughness",
                                                {{"baseColorFactor", {gold.r, gold.g, gold.b, 1.0}},
                                                 {"metallicFactor", 1.0},
                                                 {"roughnessFactor", 0.5}}}}));
  const RenderJob j = job();
  const glm::dvec3 a = centreOf(render(specGloss, "spec-gloss-gold", j));
  const glm::dvec3 b = centreOf(render(metalRough, "metal-rough-gold", j));
  EXPECT_LT(maxChannelDifference(a, b), 12) << show(a) << " vs " << show(b);
  EXPECT_GT(a.r, a.b + 10) << "gold, not grey or black: " << show(a);
}

ATELIER_MATERIAL_STYLES(MaterialSpecularGlossiness);

// --- Vertex colours (REGRESSION GUARD: passes today): COLOR_0 multiplies the base colour.

using MaterialVertexColour = MaterialTest;

TEST_P(MaterialVertexColour, ColourZeroMultipliesTheBaseColour) {
  GltfBuilder file;
  MeshData quad = makeQuad();
  quad.colors.assign(4, {0, 0, 1, 1});
  file.addObject(quad, file.addMaterial(dielectric({1, 1, 1, 1})));
  const Image image = render(file, "vertex-colour-blue", job());
  EXPECT_GT(fractionOf(image, quadCentre(image), isBlue), 0.95);
}

ATELIER_MATERIAL_STYLES(MaterialVertexColour);

}  // namespace
}  // namespace atelier::test
