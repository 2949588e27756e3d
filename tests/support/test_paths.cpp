#include "test_paths.hpp"

#include <unistd.h>

#include <cstdlib>
#include <string>

namespace atelier::test {

std::filesystem::path sourceDir() {
  return ATELIER_SOURCE_DIR;
}
std::filesystem::path samplePath(const std::string& name) {
  return sourceDir() / "samples" / name;
}
std::filesystem::path goldenDir() {
  return sourceDir() / "tests" / "golden";
}
std::filesystem::path outputDir(const std::string& sub) {
  std::filesystem::path p = std::filesystem::path(ATELIER_TEST_OUTPUT) / sub;
  std::filesystem::create_directories(p);
  return p;
}
std::filesystem::path processOutputDir(const std::string& sub) {
  return outputDir(sub + "-" + std::to_string(getpid()));
}
std::filesystem::path atelierBinary() {
  // ATELIER_TEST_BINARY runs the tests against another build (an older commit's, to see a new
  // test fail before its fix).
  const char* other = std::getenv("ATELIER_TEST_BINARY");
  return other && *other ? std::filesystem::path(other) : std::filesystem::path(ATELIER_BINARY);
}

}  // namespace atelier::test
