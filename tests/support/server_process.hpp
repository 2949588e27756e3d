#pragma once
// A real `atelier serve` child process on an ephemeral loopback port, for HTTP tests.
#include <sys/types.h>

#include <string>
#include <vector>

namespace atelier::test {

// Resident memory of process `pid` in MiB (VmRSS from /proc), -1 when it cannot be read.
double residentMb(pid_t pid);

class ServerProcess {
 public:
  // Starts `atelier serve --port 0 --no-warmup --drain-delay 0 <args>` (without those when args
  // hold --warmup or --drain-delay) and waits until it prints its URL.
  // Throws std::runtime_error when it exits or stays silent for 60 s.
  explicit ServerProcess(const std::vector<std::string>& args);
  ~ServerProcess();  // SIGKILL if still running
  ServerProcess(const ServerProcess&) = delete;
  ServerProcess& operator=(const ServerProcess&) = delete;

  int port() const { return port_; }
  pid_t pid() const { return pid_; }
  // Sends SIGTERM and waits (up to `seconds`); returns the exit status, -1 on timeout or signal.
  int terminate(double seconds = 30);
  // Waits (up to `seconds`) for an exit the test caused; the exit status, -1 as above.
  int wait(double seconds = 30);
  // What the server wrote to stderr so far (the request log).
  std::string log();

 private:
  pid_t pid_ = -1;
  int port_ = 0;
  int stderrFd_ = -1;
  std::string log_;
};

}  // namespace atelier::test
