// White and near-white models keep their form, as an artist would draw them: in watercolor the
// shaded side gets a cool shadow wash (clearly darker than the paper) and the silhouette stays
// (an edge detector finds it, lit side included); in pencil the lit faces of a white box stay
// paper and the strokes gather in the shade. Both for a plain white material and a white
// texture (the CesiumMilkTruck's case: textured surfaces skip watercolor's grey palette).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "atelier/core/scene.hpp"
#include "gl_test_environment.hpp"
#include "image_compare.hpp"
#include "test_paths.hpp"

namespace atelier::test {
namespace {

constexpr int kSize = 320;

Material white(bool textured, Scene* scene = nullptr) {
  Material m;
  m.baseColor = glm::vec4(1.0f);
  m.specularColor = glm::vec3(0.04f);
  m.roughness = 0.6f;
  if (textured && scene) {
    TextureImage t;
    t.source = "generated:white";
    t.width = t.height = 4;
    t.rgba.assign(64, 255);
    scene->textures.push_back(t);
    m.map(MapKind::kBaseColor).image = 0;
  }
  return m;
}

// A UV sphere or a box of side 1.6 with one normal per face, in white.
std::shared_ptr<const Scene> whiteShape(bool box, bool textured) {
  Mesh mesh;
  if (box) {
    const glm::vec3 normals[6] = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                  {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
    for (const glm::vec3& n : normals) {
      const glm::vec3 u = std::abs(n.y) > 0.5f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
      const glm::vec3 v = glm::cross(n, u);
      const auto base = static_cast<std::uint32_t>(mesh.vertices.size());
      for (const glm::vec2 c :
           {glm::vec2(-1, -1), glm::vec2(1, -1), glm::vec2(1, 1), glm::vec2(-1, 1)})
        mesh.vertices.push_back(
            {(n + c.x * u + c.y * v) * 0.8f, n, (c + 1.0f) * 0.5f, glm::vec4(1.0f)});
      mesh.indices.insert(mesh.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
    }
  } else {
    const auto sphere = makeSphereScene(96, 192);
    mesh = sphere->meshes.front();
  }
  const double r = box ? 0.8 : 1.0;
  const Bounds bounds{glm::dvec3(-r), glm::dvec3(r), glm::dvec3(0.0),
                      box ? r * std::sqrt(3.0) : 1.0};
  auto scene =
      makeMeshScene(box ? "white-box" : "white-sphere", std::move(mesh), Material{}, bounds);
  scene->materials.front() = white(textured, scene.get());
  return scene;
}

RenderJob job(const std::string& style, bool transparent = false) {
  RenderJob j;
  j.style = style;
  j.width = j.height = kSize;
  j.background.transparent = transparent;
  j.camera.fit = CameraSpec::Fit::kSphere;
  j.camera.azimuth = 35;
  j.camera.elevation = 30;
  if (style == "phong") j.params["specular"] = 0.0;
  return j;
}

Image kept(Image img, const std::string& name) {
  writePng(img, outputDir("white_model") / (name + ".png"));
  return img;
}

// Whether (x, y) is the model's with every pixel within `r` the model's too.
bool insideBy(const Image& mask, int x, int y, int r) {
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx) {
      const int xx = x + dx, yy = y + dy;
      if (xx < 0 || yy < 0 || xx >= mask.width || yy >= mask.height) return false;
      if (mask.pixel(xx, yy)[3] < 255) return false;
    }
  return true;
}

// The model's mask (alpha of a transparent phong render) and its lighting (phong, no
// specular), for the style image of the same job.
struct Lighting {
  Image mask, phong;
};
Lighting lightingOf(const Scene& scene, const RenderJob& styled) {
  RenderJob m = styled, p = styled;
  m.style = p.style = "phong";
  m.params = p.params = {{"specular", 0.0}, {"outline", 0.0}};
  m.background.transparent = true;
  return {sharedRenderer().render(scene, m).image, sharedRenderer().render(scene, p).image};
}

// The paper's luminance: the median of the background well away from the model.
double paperLuminance(const Image& styled, const Image& mask) {
  std::vector<double> v;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x)
      if (mask.pixel(x, y)[3] == 0 && !insideBy(mask, x, y, 0)) {
        bool far = true;
        for (int d = -6; d <= 6 && far; d += 3)
          far = mask.pixel(std::clamp(x + d, 0, kSize - 1), y)[3] == 0 &&
                mask.pixel(x, std::clamp(y + d, 0, kSize - 1))[3] == 0;
        if (far) v.push_back(luminanceAt(styled, x, y));
      }
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

struct WatercolorCase {
  bool box, textured;
};

class WhiteWatercolor : public ::testing::TestWithParam<WatercolorCase> {};

// The shaded side (the darkest third of the model by its lighting) is clearly darker than the
// paper and cool (more blue than red); the silhouette is found by a Sobel edge detector nearly
// all the way round, the lit side included.
TEST_P(WhiteWatercolor, TheShadedSideGetsACoolWashAndTheSilhouetteStays) {
  const WatercolorCase c = GetParam();
  const std::string name =
      std::string(c.box ? "box" : "sphere") + (c.textured ? "-textured" : "-plain");
  const auto scene = whiteShape(c.box, c.textured);
  const RenderJob j = job("watercolor");
  const Image img = kept(sharedRenderer().render(*scene, j).image, "watercolor-" + name);
  const Lighting l = lightingOf(*scene, j);
  const double paper = paperLuminance(img, l.mask);

  struct Px {
    double light;
    int x, y;
  };
  std::vector<Px> model;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x)
      if (insideBy(l.mask, x, y, 4)) model.push_back({luminanceAt(l.phong, x, y), x, y});
  ASSERT_GT(model.size(), 5000u);
  std::sort(model.begin(), model.end(), [](const Px& a, const Px& b) { return a.light < b.light; });
  double shadeLum = 0, red = 0, blue = 0;
  const std::size_t third = model.size() / 3;
  for (std::size_t i = 0; i < third; ++i) {
    shadeLum += luminanceAt(img, model[i].x, model[i].y);
    red += img.pixel(model[i].x, model[i].y)[0];
    blue += img.pixel(model[i].x, model[i].y)[2];
  }
  shadeLum /= static_cast<double>(third);
  red /= static_cast<double>(third);
  blue /= static_cast<double>(third);
  // 40 of 255: a wash a viewer reads at once as shadow, not the paper's grain (which varies
  // the paper by about +-6 here).
  EXPECT_LT(shadeLum, paper - 40) << name << ": shade " << shadeLum << ", paper " << paper;
  EXPECT_GT(blue, red + 4) << name << ": a cool shadow (red " << red << ", blue " << blue << ")";

  // Silhouette: model pixels with a background 4-neighbour; found where the Sobel magnitude
  // of the watercolor image within 2 px (the wobble moves the edge) exceeds 60 (a step of
  // about 15 levels; the paper's grain alone stays under 40 here).
  int silhouette = 0, found = 0;
  for (int y = 3; y < kSize - 3; ++y)
    for (int x = 3; x < kSize - 3; ++x) {
      if (l.mask.pixel(x, y)[3] < 255) continue;
      if (l.mask.pixel(x + 1, y)[3] == 255 && l.mask.pixel(x - 1, y)[3] == 255 &&
          l.mask.pixel(x, y + 1)[3] == 255 && l.mask.pixel(x, y - 1)[3] == 255)
        continue;
      ++silhouette;
      double best = 0;
      for (int dy = -2; dy <= 2; ++dy)
        for (int dx = -2; dx <= 2; ++dx)
          best = std::max(best, glm::length(sobelAt(img, x + dx, y + dy)));
      found += best > 60;
    }
  ASSERT_GT(silhouette, 300);
  EXPECT_GT(found, silhouette * 0.9)
      << name << ": " << found << " of " << silhouette << " silhouette pixels have an edge";
}

INSTANTIATE_TEST_SUITE_P(Shapes, WhiteWatercolor,
                         ::testing::Values(WatercolorCase{false, false},
                                           WatercolorCase{false, true}, WatercolorCase{true, false},
                                           WatercolorCase{true, true}));

class WhitePhong : public ::testing::TestWithParam<const char*> {};

// A white cube on a default thumbnail (phong, white background, default light) from the
// default angle and face-on: its lit top face is the background's colour, and before phong's
// silhouette line the cube lost that side of its outline. Every pixel just outside the
// model is now at least 20 levels darker than the background: the outline is there all round.
TEST_P(WhitePhong, AWhiteCubeOnTheDefaultThumbnailKeepsItsOutline) {
  const std::string view = GetParam();
  const auto scene = whiteShape(true, false);
  RenderJob j;  // the defaults of `atelier render` and the API
  j.width = j.height = 256;
  if (view == "front") j.camera.azimuth = j.camera.elevation = 0;
  const Image img = kept(sharedRenderer().render(*scene, j).image, "phong-default-" + view);
  RenderJob m = j;
  m.params["outline"] = 0.0;
  m.background.transparent = true;
  const Image mask = sharedRenderer().render(*scene, m).image;
  int ring = 0, visible = 0;
  double brightest = 0;
  for (int y = 1; y < 255; ++y)
    for (int x = 1; x < 255; ++x) {
      if (mask.pixel(x, y)[3] >= 128) continue;
      if (mask.pixel(x + 1, y)[3] < 128 && mask.pixel(x - 1, y)[3] < 128 &&
          mask.pixel(x, y + 1)[3] < 128 && mask.pixel(x, y - 1)[3] < 128)
        continue;
      ++ring;
      const double lum = luminanceAt(img, x, y);
      brightest = std::max(brightest, lum);
      // 20 of 255: a step anyone sees on a thumbnail; the background is 255.
      visible += lum <= 235;
    }
  ASSERT_GT(ring, 400);
  EXPECT_GT(visible, ring * 0.97) << view << ": " << visible << " of " << ring
                                  << " pixels around the cube stand out (brightest " << brightest
                                  << ")";
}

INSTANTIATE_TEST_SUITE_P(Views, WhitePhong, ::testing::Values("default", "front"));

class WhitePencil : public ::testing::TestWithParam<bool> {};

// A white box seen from above a corner, lit from the camera's left and a little above: two
// faces lit (N.L about 0.8 and 0.5), one in shade. Each lit face is at least 70% paper; the
// shaded face is mostly graphite.
TEST_P(WhitePencil, TheLitFacesOfAWhiteBoxStayPaper) {
  const bool textured = GetParam();
  const auto scene = whiteShape(true, textured);
  RenderJob j = job("pencil");
  j.light.azimuth = -50;
  j.light.elevation = 5;
  const std::string name = textured ? "box-textured" : "box-plain";
  const Image img = kept(sharedRenderer().render(*scene, j).image, "pencil-" + name);
  const Lighting l = lightingOf(*scene, j);
  const double paper = paperLuminance(img, l.mask);
  // The faces: flat, so each has one phong luminance; well inside them (6 px from any edge,
  // away from the outline strokes along the creases).
  std::map<int, std::pair<int, int>> faces;  // phong luminance -> (pixels, paper pixels)
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      if (!insideBy(l.mask, x, y, 6)) continue;
      const int key = static_cast<int>(std::lround(luminanceAt(l.phong, x, y) / 4));
      bool flat = true;
      for (int d = -6; d <= 6 && flat; d += 2)
        flat = std::lround(luminanceAt(l.phong, x + d, y) / 4) == key &&
               std::lround(luminanceAt(l.phong, x, y + d) / 4) == key;
      if (!flat) continue;
      auto& f = faces[key];
      ++f.first;
      // Paper: within 12 levels of the paper's median (its grain spans about +-6).
      f.second += luminanceAt(img, x, y) > paper - 12;
    }
  std::vector<std::pair<int, std::pair<int, int>>> big;  // the three faces, lightest first
  for (const auto& f : faces)
    if (f.second.first > 800) big.emplace_back(f);
  ASSERT_EQ(big.size(), 3u) << name << ": three faces seen";
  std::sort(big.rbegin(), big.rend());
  for (int i = 0; i < 2; ++i) {
    const double share = static_cast<double>(big[i].second.second) / big[i].second.first;
    EXPECT_GE(share, 0.7) << name << ": lit face " << i << " (phong " << big[i].first * 4 << ") is "
                          << share * 100 << "% paper";
  }
  const double shade = static_cast<double>(big[2].second.second) / big[2].second.first;
  EXPECT_LT(shade, 0.4) << name << ": the shaded face is " << shade * 100 << "% paper";
}

INSTANTIATE_TEST_SUITE_P(Materials, WhitePencil, ::testing::Values(false, true));

}  // namespace
}  // namespace atelier::test
