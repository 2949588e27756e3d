#pragma once
// What every test of the `atelier` executable starts from: a fresh output directory of its own
// (build/test-output/cli/<suite>/<test>) and a way to run the binary.
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "run_process.hpp"
#include "test_paths.hpp"

namespace atelier::test {

class CliFixture : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir = outputDir("cli") / info->test_suite_name() / info->name();
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
  }
  // Runs `atelier ARGS...` (with extra environment variables "NAME=value").
  ProcessResult atelier(std::vector<std::string> args,
                        const std::vector<std::string>& env = {}) const {
    args.insert(args.begin(), atelierBinary().string());
    return runProcess(args, timeoutSeconds, env);
  }
  static std::vector<std::uint8_t> fileBytes(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::vector<std::uint8_t>(std::istreambuf_iterator<char>(in), {});
  }
  std::filesystem::path dir;
  double timeoutSeconds = 120;  // a run that takes longer is killed (and fails)
};

}  // namespace atelier::test
