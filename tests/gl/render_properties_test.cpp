// Properties of renders that must hold on any driver: transparency, MSAA, textures, framing.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "atelier/core/camera.hpp"
#include "atelier/core/error.hpp"
#include "atelier/core/scene.hpp"
#include "atelier/import/scene_import.hpp"
#include "atelier/media/png.hpp"
#include "gl_test_environment.hpp"
#include "image_compare.hpp"
#include "test_paths.hpp"

namespace atelier::test {
namespace {

RenderJob smallJob(int samples = 4, bool transparent = false) {
  RenderJob j;
  j.width = 160;
  j.height = 120;
  j.samples = samples;
  j.background.transparent = transparent;
  // The model's own coverage: phong's silhouette line (white_model_test) adds partial alpha
  // just outside the edge, which the coverage tests here would count as the geometry's.
  if (transparent) j.params["outline"] = 0.0;
  return j;
}

struct AlphaCounts {
  size_t empty = 0, partial = 0, opaque = 0;
  double partialLuma = 0, opaqueLuma = 0;  // means
};

AlphaCounts countAlpha(const Image& img) {
  AlphaCounts c;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const std::uint8_t* p = img.pixel(x, y);
      if (p[3] == 0) {
        ++c.empty;
      } else if (p[3] == 255) {
        ++c.opaque;
        c.opaqueLuma += luminance(p);
      } else {
        ++c.partial;
        c.partialLuma += luminance(p);
      }
    }
  if (c.partial) c.partialLuma /= c.partial;
  if (c.opaque) c.opaqueLuma /= c.opaque;
  return c;
}

TEST(Transparency, EmptyPixelsHaveZeroAlphaAndEdgesKeepTheirColour) {
  const Image img = renderSample("gear.obj", smallJob(4, true)).image;
  const AlphaCounts c = countAlpha(img);
  EXPECT_EQ(img.pixel(0, 0)[3], 0);
  EXPECT_EQ(img.pixel(img.width - 1, img.height - 1)[3], 0);
  EXPECT_EQ(img.pixel(img.width / 2, img.height / 2)[3], 255);
  EXPECT_GT(c.empty, 1000u);
  EXPECT_GT(c.partial, 50u) << "no anti-aliased edge pixels";
  // Straight alpha: an edge pixel has the colour of the surface, not colour x coverage.
  // Premultiplied output would make edges about half as bright on average.
  EXPECT_GT(c.partialLuma, 0.7 * c.opaqueLuma);
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      if (img.pixel(x, y)[3] == 0) {
        ASSERT_EQ(img.pixel(x, y)[0], 0);
      }
}

TEST(Msaa, SamplesAreClampedAndReported) {
  const int maxSamples = sharedGlInfo().maxSamples;
  const RenderResult off = renderSample("gear.obj", smallJob(1, true));
  EXPECT_EQ(off.samplesUsed, 1);
  EXPECT_EQ(countAlpha(off.image).partial, 0u) << "partial coverage without multisampling";

  const RenderResult on = renderSample("gear.obj", smallJob(4, true));
  EXPECT_EQ(on.samplesUsed, std::min(4, maxSamples));
  if (maxSamples >= 4) {
    EXPECT_GT(countAlpha(on.image).partial, 50u);
  }

  const RenderResult many = renderSample("gear.obj", smallJob(16, true));
  EXPECT_EQ(many.samplesUsed, std::min(16, maxSamples));
}

TEST(Textures, CrateTextureColoursAppear) {
  const Image img = renderSample("crate.gltf", smallJob()).image;
  size_t red = 0, green = 0, blue = 0, yellow = 0;
  for (size_t i = 0; i < img.rgba.size(); i += 4) {
    const int r = img.rgba[i], g = img.rgba[i + 1], b = img.rgba[i + 2];
    red += r > 2 * g && r > 2 * b && r > 60;
    green += g > 1.5 * r && g > 1.5 * b && g > 60;
    blue += b > 1.5 * r && b > 1.2 * g && b > 60;
    yellow += r > 2 * b && g > 2 * b && r > 90 && g > 90;
  }
  const size_t enough = 200;  // each quadrant covers thousands of pixels at this size
  EXPECT_GT(red, enough);
  EXPECT_GT(green, enough);
  EXPECT_GT(blue, enough);
  EXPECT_GT(yellow, enough);
}

// The crate's +X face samples V in [1, 2] with a mirrored-repeat sampler, so its top-left
// quadrant shows the texture's bottom-left (blue) instead of its top-left (red) as REPEAT would.
TEST(Textures, GltfMirroredRepeatIsHonoured) {
  RenderJob j = smallJob();
  j.width = j.height = 200;
  j.camera.orthographic = true;
  j.camera.elevation = 0;
  j.light.azimuth = 0;
  j.light.elevation = 0;
  const auto topLeftQuadrant = [&](double azimuth) {
    j.camera.azimuth = azimuth;
    const Image img = renderSample("crate.gltf", j).image;
    return std::vector<int>(img.pixel(71, 71), img.pixel(71, 71) + 3);
  };
  const std::vector<int> front = topLeftQuadrant(0);  // +Z face, V in [0, 1]
  const std::vector<int> side = topLeftQuadrant(90);  // +X face, V in [1, 2]
  EXPECT_GT(front[0], front[2] + 80) << "front face top-left should be red";
  EXPECT_GT(side[2], side[0] + 80) << "mirrored side face top-left should be blue";
}

TEST(Framing, ImageIsTheSameAtAnyModelScale) {
  std::ifstream in(samplePath("gear.obj"));
  std::stringstream text;
  text << in.rdbuf();
  const RenderJob j = smallJob();
  const Image reference = renderSample("gear.obj", j).image;
  for (double scale : {1e-4, 1e6}) {
    std::istringstream lines(text.str());
    std::ostringstream scaled;
    std::string line;
    while (std::getline(lines, line)) {
      double x, y, z;
      if (std::sscanf(line.c_str(), "v %lf %lf %lf", &x, &y, &z) == 3) {
        char buf[128];
        std::snprintf(buf, sizeof buf, "v %.9g %.9g %.9g", x * scale, y * scale, z * scale);
        line = buf;
      }
      scaled << line << "\n";
    }
    const auto file = processOutputDir("framing") / ("gear-scaled.obj");
    std::ofstream(file) << scaled.str();
    const auto scene = loadScene(file);
    const Image img = sharedRenderer().render(*scene, j).image;
    const ImageDifference d = compareImages(img, reference);
    // Only float rounding differs between scales: a few edge pixels at most.
    EXPECT_LT(d.fractionOver, 0.01) << "scale " << scale;
    EXPECT_LT(d.meanDelta, 1.0) << "scale " << scale;
  }
}

TEST(Determinism, SameJobGivesIdenticalBytes) {
  const RenderJob j = smallJob();
  const auto a = encodePng(renderSample("knot.obj", j).image);
  const auto b = encodePng(renderSample("knot.obj", j).image);
  EXPECT_EQ(a, b);
}

TEST(Limits, LargestSideRendersAndBadJobsAreRejected) {
  RenderJob j = smallJob(1);
  j.width = kMaxImageSide;
  j.height = 8;
  EXPECT_EQ(renderSample("knot.obj", j).image.width, kMaxImageSide);

  const auto expectError = [](const RenderJob& bad, ErrorCode code) {
    try {
      renderSample("knot.obj", bad);
      ADD_FAILURE() << "accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), code) << e.what();
    }
  };
  RenderJob bad = smallJob();
  bad.style = "cubism";
  expectError(bad, ErrorCode::kNotFound);  // the same error the CLI and the server give
  bad = smallJob();
  bad.width = kMaxImageSide + 1;
  expectError(bad, ErrorCode::kInvalidArgument);
  bad = smallJob();
  bad.samples = 0;
  expectError(bad, ErrorCode::kInvalidArgument);
  // The renderer still works after errors.
  EXPECT_EQ(renderSample("knot.obj", smallJob()).image.width, 160);
}

}  // namespace
}  // namespace atelier::test

namespace atelier::test {
namespace {

// Box fit on real corpus models: whatever the view and aspect, the drawn pixels stay inside the
// margin and reach it on the tighter axis (both sides, centred), so thumbnails fill the frame.
TEST(Framing, BoxFitReachesTheMarginOnCorpusModels) {
  const std::string corpus = "/usr/share/assimp/models/";
  const std::vector<std::string> models = {"OBJ/spider.obj", "PLY/Wuson.ply",
                                           "glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb",
                                           "Collada/duck.dae"};
  for (const std::string& model : models) {
    if (!std::filesystem::exists(corpus + model)) GTEST_SKIP() << "assimp-testmodels missing";
    const auto scene = loadScene(corpus + model);
    for (const char* view : {"front", "iso", "top", "left"})
      for (const auto& [w, h] : {std::pair{240, 160}, std::pair{160, 240}}) {
        RenderJob j;
        j.width = w;
        j.height = h;
        j.samples = 1;
        j.background.transparent = true;
        j.camera.azimuth = namedView(view).azimuth;
        j.camera.elevation = namedView(view).elevation;
        j.camera.margin = 0.05;
        const Image img = sharedRenderer().render(*scene, j).image;
        int x0 = w, x1 = -1, y0 = h, y1 = -1;
        for (int y = 0; y < h; ++y)
          for (int x = 0; x < w; ++x)
            if (img.pixel(x, y)[3] > 0) {
              x0 = std::min(x0, x), x1 = std::max(x1, x);
              y0 = std::min(y0, y), y1 = std::max(y1, y);
            }
        ASSERT_GE(x1, 0) << model << " " << view << ": nothing drawn";
        // Gaps to the edges, left/right and top/bottom, against the margin in pixels.
        const double mx = 0.05 * w, my = 0.05 * h;
        const double gaps[4] = {double(x0), double(w - 1 - x1), double(y0), double(h - 1 - y1)};
        const std::string where = model + " " + view + " " + std::to_string(w) + "x" +
                                  std::to_string(h) + ": gaps " + std::to_string(x0) + " " +
                                  std::to_string(w - 1 - x1) + " " + std::to_string(y0) + " " +
                                  std::to_string(h - 1 - y1);
        // Nothing inside the margin (a pixel of rasterisation slack).
        EXPECT_GE(gaps[0], mx - 1.5) << where;
        EXPECT_GE(gaps[1], mx - 1.5) << where;
        EXPECT_GE(gaps[2], my - 1.5) << where;
        EXPECT_GE(gaps[3], my - 1.5) << where;
        // The tighter axis touches it on both sides: 3 px, as perspective centring is a few
        // rounds of an estimate and the silhouette's extreme vertex may fall between pixels.
        const bool xTouches = gaps[0] <= mx + 3 && gaps[1] <= mx + 3;
        const bool yTouches = gaps[2] <= my + 3 && gaps[3] <= my + 3;
        EXPECT_TRUE(xTouches || yTouches) << where << " (margin " << mx << " x " << my << ")";
      }
  }
}

}  // namespace
}  // namespace atelier::test
