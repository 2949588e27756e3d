#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "atelier/core/error.hpp"
#include "atelier/core/job_json.hpp"
#include "atelier/core/render_job.hpp"

namespace atelier {
namespace {

template <typename F>
std::string invalidMessage(F f) {
  try {
    f();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kInvalidArgument);
    return e.what();
  }
  ADD_FAILURE() << "no error thrown";
  return "";
}

TEST(ParseSize, AcceptsWidthByHeight) {
  int w = 0, h = 0;
  parseSize("800x600", w, h);
  EXPECT_EQ(w, 800);
  EXPECT_EQ(h, 600);
  parseSize("1X8192", w, h);
  EXPECT_EQ(w, 1);
  EXPECT_EQ(h, 8192);
}

TEST(ParseSize, RejectsMalformedAndOutOfRange) {
  int w, h;
  for (const char* bad : {"", "800", "800x", "x600", "800x600x2", "-5x10", "0x10", "8193x10",
                          "10x99999999999999999999", "12.5x10", "axb"})
    EXPECT_NE(invalidMessage([&] { parseSize(bad, w, h); }).find("size"), std::string::npos) << bad;
}

TEST(ParseBackground, ColoursAndTransparent) {
  EXPECT_TRUE(parseBackground("transparent").transparent);
  const Background bg = parseBackground("#ff8000");
  EXPECT_FALSE(bg.transparent);
  EXPECT_FLOAT_EQ(bg.color.r, 1.0f);
  EXPECT_NEAR(bg.color.g, 128 / 255.0f, 1e-6);
  EXPECT_FLOAT_EQ(bg.color.b, 0.0f);
  EXPECT_FLOAT_EQ(parseBackground("#0f0").color.g, 1.0f);
  for (const char* bad : {"", "red", "#12345", "#gggggg", "ff0000", "#1234567"})
    EXPECT_NE(invalidMessage([&] { parseBackground(bad); }).find("background"), std::string::npos)
        << bad;
}

TEST(ParseVec3, NumbersAndErrors) {
  const glm::dvec3 v = parseVec3("1,-2.5,3e2");
  EXPECT_EQ(v, glm::dvec3(1, -2.5, 300));
  for (const char* bad : {"", "1,2", "1,2,3,4", "a,b,c", "1;2;3", "nan,0,0", "inf,0,0"})
    invalidMessage([&] { parseVec3(bad); });
}

TEST(ValidateJob, NamesTheFieldAndRange) {
  RenderJob job;
  validateJob(job);  // defaults are valid
  job.width = 0;
  EXPECT_NE(invalidMessage([&] { validateJob(job); }).find("width must be in [1, 8192]"),
            std::string::npos);
  job = {};
  job.height = 9000;
  EXPECT_NE(invalidMessage([&] { validateJob(job); }).find("height"), std::string::npos);
  job = {};
  job.samples = 0;
  EXPECT_NE(invalidMessage([&] { validateJob(job); }).find("samples must be in [1, 16]"),
            std::string::npos);
  job = {};
  job.light.intensity = -1;
  EXPECT_NE(invalidMessage([&] { validateJob(job); }).find("light intensity"), std::string::npos);
  job = {};
  job.camera.elevation = 120;
  EXPECT_NE(invalidMessage([&] { validateJob(job); }).find("elevation must be in [-90, 90]"),
            std::string::npos);
  job = {};
  job.camera.distance = -1;
  EXPECT_NE(invalidMessage([&] { validateJob(job); }).find("distance"), std::string::npos);
}

TEST(JobJson, ViewsOrbitsAndFitsOfTheCamera) {
  using nlohmann::json;
  RenderJob j = jobFromJson(json{{"model", "m"}, {"camera", {{"view", "top"}, {"fit", "sphere"}}}});
  EXPECT_NEAR(j.camera.elevation, 89.9, 1e-9);
  EXPECT_EQ(j.camera.fit, CameraSpec::Fit::kSphere);
  EXPECT_EQ(jobFromJson(json{{"model", "m"}}).camera.fit, CameraSpec::Fit::kBox);
  // model-viewer's camera-orbit: theta, phi from straight above, radius.
  j = jobFromJson(json{{"model", "m"}, {"camera", {{"orbit", "30deg 75deg 150%"}}}});
  EXPECT_DOUBLE_EQ(j.camera.azimuth, 30);
  EXPECT_DOUBLE_EQ(j.camera.elevation, 15);
  EXPECT_DOUBLE_EQ(j.camera.distance, 1.5);
  j = jobFromJson(json{{"model", "m"}, {"camera", {{"orbit", "0.5rad auto 3m"}}}});
  EXPECT_NEAR(j.camera.azimuth, 28.6479, 1e-3);
  EXPECT_TRUE(j.camera.distanceIsAbsolute);
  const auto fieldOf = [](const json& camera) {
    try {
      jobFromJson(json{{"model", "m"}, {"camera", camera}});
    } catch (const Error& e) {
      return e.field();
    }
    return std::string("accepted");
  };
  EXPECT_EQ(fieldOf({{"view", "top"}, {"azimuth", 10}}), "camera.view");
  EXPECT_EQ(fieldOf({{"view", "sideways"}}), "camera.view");
  EXPECT_EQ(fieldOf({{"orbit", "30 75"}}), "camera.orbit") << "units are required";
  EXPECT_EQ(fieldOf({{"orbit", "30deg 75deg 105% 9"}}), "camera.orbit");
  EXPECT_EQ(fieldOf({{"fit", "cover"}}), "camera.fit");
  EXPECT_EQ(fieldOf({{"margin", 0.6}}), "camera.margin");
  // The canonical job keeps the fit: box and sphere images are different jobs.
  EXPECT_EQ(canonicalJob(jobFromJson(json{{"model", "m"}}))["camera"]["fit"], "box");
}

// "environment" names a file (the reader of the job decides where it may be) and is part of
// the canonical job only when given: jobs without one keep their keys.
TEST(JobJson, EnvironmentIsANameKeptInTheCanonicalJob) {
  using nlohmann::json;
  const RenderJob j = jobFromJson(json{{"model", "m"}, {"environment", "sky/loft.hdr"}});
  EXPECT_EQ(j.environment.name, "sky/loft.hdr");
  EXPECT_EQ(j.environment.image, nullptr);
  EXPECT_EQ(canonicalJob(j)["environment"], "sky/loft.hdr");
  EXPECT_FALSE(canonicalJob(jobFromJson(json{{"model", "m"}})).contains("environment"));
  for (const json& bad : {json(3), json(""), json(std::string(1025, 'a')), json::array()}) {
    try {
      jobFromJson(json{{"model", "m"}, {"environment", bad}});
      ADD_FAILURE() << bad << " accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.field(), "environment") << bad;
    }
  }
}

}  // namespace
}  // namespace atelier
