#include "test_paths.hpp"

#include <unistd.h>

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
  return ATELIER_BINARY;
}

}  // namespace atelier::test
