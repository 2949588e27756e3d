#pragma once
// Runs a program with arguments, capturing stdout and stderr, with a wall-clock limit.
#include <string>
#include <vector>

namespace atelier::test {

struct ProcessResult {
  int exitCode = -1;      // valid when !signaled && !timedOut
  bool signaled = false;  // killed by a signal (crash)
  int signal = 0;
  bool timedOut = false;
  std::string out;
  std::string err;
  double seconds = 0;
};

ProcessResult runProcess(const std::vector<std::string>& argv, double timeoutSeconds = 60,
                         const std::vector<std::string>& extraEnv = {});

}  // namespace atelier::test
