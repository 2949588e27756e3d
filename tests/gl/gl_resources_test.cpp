// The GL resource layer's checks that keep style code honest.
#include <gtest/gtest.h>

#include <string>

#include "atelier/core/error.hpp"
#include "gl_resources.hpp"
#include "gl_test_environment.hpp"

namespace atelier::test {
namespace {

TEST(Program, AMisspeltUniformIsAnErrorNamingIt) {
  sharedRenderer();  // a current context
  ASSERT_TRUE(gl::strictUniforms());
  const gl::Program program("fullscreen.vert", "blur_box.frag");
  glUseProgram(program.id());
  try {
    program.set("uNoSuchUniform", 1.0f);
    FAIL() << "a uniform the shaders do not mention was set silently";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'uNoSuchUniform'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("blur_box.frag"), std::string::npos) << e.what();
  }
  program.set("uRadius", 2);  // declared: fine
  glUseProgram(0);
}

}  // namespace
}  // namespace atelier::test
