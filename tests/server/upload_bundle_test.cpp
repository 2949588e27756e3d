// What one upload holds: safe paths, zips unpacked within limits, the model to render.
#include <gtest/gtest.h>

#include "atelier/core/error.hpp"
#include "upload_bundle.hpp"
#include "zip_archive.hpp"

using atelier::Error;
using atelier::ErrorCode;
using atelier::test::makeZip;
namespace s = atelier::server;

namespace {

ErrorCode codeOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.code();
  }
  ADD_FAILURE() << "no error";
  return ErrorCode::kInternal;
}

}  // namespace

TEST(UploadPath, KeepsNamesAsTheModelReferencesThem) {
  EXPECT_EQ(s::uploadPath("Box Textured.gltf"), "Box Textured.gltf");
  EXPECT_EQ(s::uploadPath("duck/./textures//duck.png"), "duck/textures/duck.png");
  EXPECT_EQ(s::uploadPath("ü-model.obj"), "ü-model.obj");
  EXPECT_EQ(s::uploadPath("__MACOSX/._duck.gltf"), "") << "the packer's metadata is skipped";
  EXPECT_EQ(s::uploadPath("a/.git/config"), "");
}

TEST(UploadPath, RefusesPathsThatLeaveTheFolderOrCannotBeFiles) {
  for (const char* bad : {"../evil.obj", "a/../../evil.obj", "/etc/passwd", "\\\\server\\x.obj",
                          "a\\..\\b.obj", "c:evil.obj", "tab\there.obj", "", "/", "./"}) {
    try {
      s::uploadPath(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::kInvalidArgument) << bad;
      EXPECT_EQ(e.field(), "file");
    }
  }
  EXPECT_EQ(codeOf([] { s::uploadPath(std::string("bad\xff.obj")); }), ErrorCode::kInvalidArgument);
  EXPECT_EQ(codeOf([] { s::uploadPath(std::string(300, 'a') + ".obj"); }),
            ErrorCode::kInvalidArgument);
}

TEST(UnpackZip, GivesTheFilesWithTheirPaths) {
  const std::string zip = makeZip({{"duck/duck.gltf", "{}"},
                                   {"duck/duck0.bin", std::string(100000, 'b')},
                                   {"__MACOSX/duck/._duck.gltf", "junk"},
                                   {".DS_Store", "junk"}});
  const auto files = s::unpackZip(zip, {});
  ASSERT_EQ(files.size(), 2u);
  EXPECT_EQ(files[0].path, "duck/duck.gltf");
  EXPECT_EQ(files[0].bytes, "{}");
  EXPECT_EQ(files[1].path, "duck/duck0.bin");
  EXPECT_EQ(files[1].bytes.size(), 100000u);
}

TEST(UnpackZip, RefusesSlipsBombsAndDamage) {
  EXPECT_EQ(codeOf([] {
              s::unpackZip(makeZip({{"../../evil.obj", "v 0 0 0"}}), {});
            }),
            ErrorCode::kInvalidArgument);
  // 8 MiB of zeros deflate to a few KiB: stopped at the limit while inflating.
  const std::string bomb = makeZip({{"zeros.bin", std::string(8u << 20, '\0')}});
  ASSERT_LT(bomb.size(), 64u << 10);
  EXPECT_EQ(codeOf([&] { s::unpackZip(bomb, {.maxFiles = 10, .maxBytes = 1u << 20}); }),
            ErrorCode::kLimitExceeded);
  std::vector<std::pair<std::string, std::string>> many;
  for (int i = 0; i < 12; ++i) many.emplace_back("f" + std::to_string(i) + ".png", "x");
  EXPECT_EQ(codeOf([&] { s::unpackZip(makeZip(many), {.maxFiles = 10, .maxBytes = 1u << 20}); }),
            ErrorCode::kLimitExceeded);
  EXPECT_EQ(codeOf([] { s::unpackZip("PK\x03\x04 not really", {}); }), ErrorCode::kInvalidArgument);
  std::string cut = makeZip({{"a.obj", std::string(50000, 'v')}});
  cut.resize(cut.size() / 2);
  EXPECT_EQ(codeOf([&] { s::unpackZip(cut, {}); }), ErrorCode::kInvalidArgument);
}

TEST(MainModel, IsTheOneModelFileOrTheNamedOne) {
  const std::vector<s::UploadFile> gltf = {
      {"textures/a.png", "x"}, {"duck.gltf", "{}"}, {"duck0.bin", "b"}};
  EXPECT_EQ(s::mainModelIndex(gltf, ""), 1u);
  const std::vector<s::UploadFile> two = {{"a.obj", "v"}, {"b/b.obj", "v"}, {"a.mtl", "m"}};
  try {
    s::mainModelIndex(two, "");
    ADD_FAILURE() << "two models were accepted without main";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'a.obj', 'b/b.obj'"), std::string::npos) << e.what();
  }
  EXPECT_EQ(s::mainModelIndex(two, "b.obj"), 1u);
  EXPECT_EQ(s::mainModelIndex(two, "b/b.obj"), 1u);
  EXPECT_EQ(codeOf([&] { s::mainModelIndex(two, "c.obj"); }), ErrorCode::kInvalidArgument);
  EXPECT_EQ(codeOf([] {
              s::mainModelIndex({{"notes.txt", "x"}}, "");
            }),
            ErrorCode::kInvalidArgument);
}
