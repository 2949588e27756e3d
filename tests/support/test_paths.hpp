#pragma once
// Where the tests find the repository's files and put their outputs.
#include <filesystem>
#include <string>

namespace atelier::test {

std::filesystem::path sourceDir();
std::filesystem::path samplePath(const std::string& name);  // samples/<name>
std::filesystem::path goldenDir();                          // tests/golden
// build/test-output/<sub>, created on demand.
std::filesystem::path outputDir(const std::string& sub);
// build/test-output/<sub>-<pid>: for fixtures a process writes and reads back. CTest runs test
// processes in parallel; a directory shared between them would be rewritten under their feet.
std::filesystem::path processOutputDir(const std::string& sub);
std::filesystem::path atelierBinary();

}  // namespace atelier::test
