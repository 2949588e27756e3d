#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <set>

#include "atelier/core/bands.hpp"
#include "atelier/core/error.hpp"
#include "atelier/core/procedural.hpp"
#include "atelier/core/style_schema.hpp"
#include "atelier/core/styles.hpp"

namespace atelier {
namespace {

BandTable presetBands(const std::string& preset) {
  const ResolvedStyle r = resolveStyle(preset, {});
  EXPECT_EQ(r.style, "cel");
  return bandTableFromParams(r.style, r.params);
}

// Thesis variant 1: if (i < .25) 0; else if (i < .5) .25; else if (i < .75) .5; else .75
TEST(Bands, ThesisVariant1RoundsDown) {
  const BandTable t = presetBands("cel-thesis-1");
  const std::pair<double, double> cases[] = {{0.0, 0.0},     {0.2499, 0.0}, {0.25, 0.25},
                                             {0.4999, 0.25}, {0.5, 0.5},    {0.7499, 0.5},
                                             {0.75, 0.75},   {1.0, 0.75}};
  for (auto [i, expected] : cases) EXPECT_DOUBLE_EQ(bandValue(t, i), expected) << "i = " << i;
}

// Thesis variant 2: the nearest of {0, .33, .66, 1} ("0.2 becomes 0.33").
TEST(Bands, ThesisVariant2SnapsToNearest) {
  const BandTable t = presetBands("cel-thesis-2");
  const std::pair<double, double> cases[] = {{0.0, 0.0},  {0.16, 0.0},  {0.2, 0.33}, {0.49, 0.33},
                                             {0.5, 0.66}, {0.82, 0.66}, {0.84, 1.0}, {1.0, 1.0}};
  for (auto [i, expected] : cases) EXPECT_DOUBLE_EQ(bandValue(t, i), expected) << "i = " << i;
}

// Thesis variant 3: if (i > .85) 1; else if (i > .5) .7; else if (i > .15) .35; else 0
TEST(Bands, ThesisVariant3StrictThresholds) {
  const BandTable t = presetBands("cel-thesis-3");
  const std::pair<double, double> cases[] = {{0.0, 0.0},    {0.15, 0.0},   {0.1501, 0.35},
                                             {0.5, 0.35},   {0.5001, 0.7}, {0.85, 0.7},
                                             {0.8501, 1.0}, {1.0, 1.0}};
  for (auto [i, expected] : cases) EXPECT_DOUBLE_EQ(bandValue(t, i), expected) << "i = " << i;
}

TEST(Bands, FeatherBlendsMonotonicallyAcrossEdges) {
  BandTable t{BandMode::kFloor, {0.2, 1.0}, {0.5}, 0.1};
  EXPECT_DOUBLE_EQ(bandValue(t, 0.44), 0.2);
  EXPECT_DOUBLE_EQ(bandValue(t, 0.56), 1.0);
  EXPECT_NEAR(bandValue(t, 0.5), 0.6, 1e-12);
  double last = 0;
  for (double i = 0.4; i <= 0.6; i += 0.01) {
    EXPECT_GE(bandValue(t, i), last);
    last = bandValue(t, i);
  }
}

std::string errorOf(const std::string& style, const std::map<std::string, ParamInput>& params) {
  try {
    resolveStyle(style, params);
  } catch (const Error& e) {
    // An unknown style is not found; a bad parameter is invalid and names itself.
    if (params.empty()) {
      EXPECT_EQ(e.code(), ErrorCode::kNotFound);
      EXPECT_EQ(e.field(), "style");
    } else {
      EXPECT_EQ(e.code(), ErrorCode::kInvalidArgument);
      EXPECT_EQ(e.field(), "params." + params.begin()->first);
    }
    return e.what();
  }
  ADD_FAILURE() << "accepted";
  return "";
}

TEST(StyleSchema, EveryParameterHasAGroupAndEveryPresetATitle) {
  const auto schema = nlohmann::json::parse(styleSchemaJson());
  for (const auto& style : schema["styles"]) {
    std::set<std::string> groups;
    std::size_t basic = 0;
    for (const auto& p : style["params"]) {
      EXPECT_FALSE(p["group"].get<std::string>().empty()) << style["name"] << "." << p["name"];
      groups.insert(p["group"].get<std::string>());
      basic += !p["advanced"].get<bool>();
    }
    // A style's first screen shows its basic controls: at least one, and never every one of a
    // long list (cel's 27 were the complaint).
    EXPECT_GE(basic, 1u) << style["name"];
    if (style["params"].size() > 8) {
      EXPECT_LT(basic, style["params"].size()) << style["name"];
    }
  }
  for (const auto& preset : schema["presets"]) {
    const std::string title = preset["title"];
    EXPECT_FALSE(title.empty()) << preset["name"];
    EXPECT_NE(title, preset["name"].get<std::string>()) << "a title is for people";
  }
}

// active_when names enum parameters of the same style and their real choices (a typo would
// grey a control out for ever), and never the parameter itself; it is published and worded.
TEST(StyleSchema, ActiveWhenNamesRealChoicesOfTheSameStyle) {
  std::size_t conditions = 0;
  for (const StyleInfo& s : styleCatalogue())
    for (const ParamSpec& p : s.params)
      for (const auto& alternative : p.activeWhen) {
        ASSERT_FALSE(alternative.empty()) << s.name << "." << p.name;
        for (const auto& [name, values] : alternative) {
          ++conditions;
          EXPECT_NE(name, p.name) << s.name << "." << p.name;
          const std::string& named = name;  // a lambda cannot capture a structured binding
          const auto it = std::find_if(s.params.begin(), s.params.end(),
                                       [&](const ParamSpec& q) { return q.name == named; });
          ASSERT_NE(it, s.params.end()) << s.name << "." << p.name << " names " << name;
          ASSERT_EQ(it->type, ParamType::kEnum) << s.name << "." << name;
          EXPECT_FALSE(values.empty());
          for (const std::string& v : values)
            EXPECT_NE(std::find(it->choices.begin(), it->choices.end(), v), it->choices.end())
                << s.name << "." << p.name << ": " << name << " has no choice " << v;
        }
      }
  EXPECT_GT(conditions, 10u);
  const nlohmann::json schema = nlohmann::json::parse(styleSchemaJson());
  nlohmann::json lineColor;
  for (const auto& style : schema["styles"])
    if (style["name"] == "cel")
      for (const auto& param : style["params"])
        if (param["name"] == "line_color") lineColor = param;
  EXPECT_EQ(lineColor["active_when"], nlohmann::json::parse(R"([{"outline": ["facing"]},
                                      {"outline": ["band", "depth", "gbuffer"],
                                       "line_mode": ["color"]}])"));
  for (const StyleInfo& s : styleCatalogue()) {
    for (const ParamSpec& p : s.params) {
      if (s.name == "cel" && p.name == "line_color") {
        EXPECT_EQ(activeWhenText(p),
                  "used when outline is facing, or when line_mode is color and outline is band, "
                  "depth or gbuffer");
      }
    }
  }
}

TEST(StyleSchema, ValidationNamesTheParameterAndWhatItAccepts) {
  EXPECT_NE(
      errorOf("cel", {{"line_width", 99.0}}).find("'line_width' must be in [0, 24] px, got 99"),
      std::string::npos);
  EXPECT_NE(errorOf("cel", {{"line_width", std::string("wide")}}).find("line_width"),
            std::string::npos);
  EXPECT_NE(errorOf("cel", {{"outline", std::string("glow")}})
                .find("must be one of: none, facing, band, depth, gbuffer"),
            std::string::npos);
  EXPECT_NE(errorOf("cel", {{"texture_blur", 1.5}}).find("integer"), std::string::npos);
  EXPECT_NE(errorOf("cel", {{"bands", std::vector<double>{}}}).find("1 to 8 numbers"),
            std::string::npos);
  EXPECT_NE(
      errorOf("cel", {{"bands", std::vector<double>{0.5, 2.0}}}).find("items must be in [0, 1]"),
      std::string::npos);
  EXPECT_NE(errorOf("cel", {{"shade_color", std::string("blue")}}).find("'#rrggbb'"),
            std::string::npos);
  EXPECT_NE(errorOf("cel", {{"glow", 1.0}}).find("has no parameter 'glow' (it has: bands"),
            std::string::npos);
  EXPECT_NE(errorOf("cubism", {}).find("unknown style 'cubism' (available: phong, cel"),
            std::string::npos);
  EXPECT_NE(errorOf("pencil", {{"texture", true}}).find("no parameter"), std::string::npos);
}

TEST(StyleSchema, TextInputsAreParsedByType) {
  const ResolvedStyle r = resolveStyle("cel", {{"line_width", std::string("3.5")},
                                               {"bands", std::string("0.2,0.6,1")},
                                               {"band_edges", std::string("0.3,0.7")},
                                               {"rim_color", std::string("#ff0000")},
                                               {"outline", std::string("depth")}});
  EXPECT_DOUBLE_EQ(r.params.number("line_width"), 3.5);
  EXPECT_EQ(r.params.list("bands"), (std::vector<double>{0.2, 0.6, 1.0}));
  EXPECT_FLOAT_EQ(r.params.color("rim_color").r, 1.0f);
  EXPECT_EQ(r.params.choice("outline"), "depth");
  // An empty text is the empty list (a query's p.band_edges= is how [] is written there).
  EXPECT_TRUE(
      resolveStyle("cel", {{"band_edges", std::string("")}}).params.list("band_edges").empty());
  EXPECT_NE(errorOf("cel", {{"band_edges", std::string(",")}}).find("list of numbers"),
            std::string::npos);
  // "off" overrides a default that is on.
  EXPECT_TRUE(resolveStyle("phong", {}).params.boolean("texture"));
  EXPECT_FALSE(resolveStyle("phong", {{"texture", std::string("off")}}).params.boolean("texture"));
}

TEST(StyleSchema, PresetsAreDataOverStylesAndOverridable) {
  ASSERT_FALSE(presetCatalogue().empty());
  for (const Preset& p : presetCatalogue()) {
    const ResolvedStyle r = resolveStyle(p.name, {});  // every preset validates
    EXPECT_EQ(r.style, p.style);
    EXPECT_EQ(r.preset, p.name);
    EXPECT_FALSE(p.description.empty()) << p.name;
  }
  const ResolvedStyle r = resolveStyle("cel-thesis-3", {{"edge_threshold", 0.3}});
  EXPECT_DOUBLE_EQ(r.params.number("edge_threshold"), 0.3);
  EXPECT_EQ(r.params.choice("outline"), "depth");  // the rest of the preset stays
  // The thesis's techniques are all there as presets (styles/*.json).
  std::set<std::string> presets;
  for (const Preset& p : presetCatalogue()) presets.insert(p.name);
  for (const char* name :
       {"cel-thesis-1", "cel-thesis-2", "cel-thesis-3", "pencil-thesis", "watercolor-thesis"})
    EXPECT_TRUE(presets.count(name)) << name;
}

TEST(StyleSchema, PublishedJsonDescribesEveryParameter) {
  const nlohmann::json doc = nlohmann::json::parse(styleSchemaJson());
  ASSERT_EQ(doc["styles"].size(), styleCatalogue().size());
  std::set<std::string> names;
  std::size_t index = 0;
  for (const auto& s : doc["styles"]) {
    names.insert(s["name"].get<std::string>());
    // Display order, and each style's parameters in the order the style declares them.
    const StyleInfo& info = styleCatalogue()[index++];
    EXPECT_EQ(s["name"], info.name);
    ASSERT_EQ(s["params"].size(), info.params.size()) << info.name;
    for (std::size_t i = 0; i < info.params.size(); ++i)
      EXPECT_EQ(s["params"][i]["name"], info.params[i].name) << info.name;
    for (const auto& p : s["params"]) {
      EXPECT_TRUE(p.contains("type") && p.contains("default") && p.contains("description"))
          << p.dump();
      if (p["type"] == "number") {
        EXPECT_TRUE(p.contains("min") && p.contains("max")) << p.dump();
      }
      if (p["type"] == "enum") {
        EXPECT_FALSE(p["choices"].empty()) << p.dump();
      }
    }
  }
  for (const char* style : {"phong", "cel", "pencil", "watercolor", "gooch"})
    EXPECT_TRUE(names.count(style)) << style;
  EXPECT_EQ(doc["presets"].size(), presetCatalogue().size());
}

TEST(Procedural, SeededAndDeterministic) {
  EXPECT_EQ(makePaper(7).texels, makePaper(7).texels);
  EXPECT_NE(makePaper(7).texels, makePaper(8).texels);
  EXPECT_EQ(makeNoise(3, 128, 4, 2).texels, makeNoise(3, 128, 4, 2).texels);
  Random a(42), b(42);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(a.next(), b.next());
}

TEST(Procedural, TonalArtMapIsNestedAndDarkens) {
  const std::vector<GreyTexture> tam = makeTonalArtMap(5, 128, 6);
  ASSERT_EQ(tam.size(), 6u);
  for (size_t level = 1; level < tam.size(); ++level) {
    EXPECT_GT(tam[level].mean(), tam[level - 1].mean() + 0.03) << level;
    // Nested: every stroke of the lighter level is still there.
    for (size_t i = 0; i < tam[level].texels.size(); ++i)
      ASSERT_GE(tam[level].texels[i], tam[level - 1].texels[i])
          << "level " << level << " texel " << i;
  }
  EXPECT_LT(tam[0].mean(), 0.25);
  EXPECT_GT(tam.back().mean(), 0.55);
}

}  // namespace
}  // namespace atelier
