#include "server_process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <stdexcept>
#include <thread>

#include "test_paths.hpp"

namespace atelier::test {

ServerProcess::ServerProcess(const std::vector<std::string>& args) {
  int out[2], err[2];
  if (pipe2(out, O_CLOEXEC) != 0 || pipe2(err, O_CLOEXEC) != 0) throw std::runtime_error("pipe");
  pid_ = fork();
  if (pid_ == 0) {
    dup2(out[1], 1);
    dup2(err[1], 2);
    std::vector<std::string> argv = {atelierBinary().string(), "serve", "--port", "0"};
    // Warm-up adds up to a second to each test server; the test of it asks for it.
    if (std::find(args.begin(), args.end(), "--warmup") == args.end())
      argv.emplace_back("--no-warmup");
    // SIGTERM's drain delay would add 5 s to every terminate(); the test of it asks for it.
    if (std::find(args.begin(), args.end(), "--drain-delay") == args.end())
      argv.insert(argv.end(), {"--drain-delay", "0"});
    argv.insert(argv.end(), args.begin(), args.end());
    std::vector<char*> c;
    for (auto& a : argv) c.push_back(a.data());
    c.push_back(nullptr);
    execv(c[0], c.data());
    _exit(127);
  }
  close(out[1]);
  close(err[1]);
  stderrFd_ = err[0];
  fcntl(stderrFd_, F_SETFL, O_NONBLOCK);
  std::string text;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (text.find('\n') == std::string::npos) {
    pollfd p{out[0], POLLIN, 0};
    if (std::chrono::steady_clock::now() > deadline || poll(&p, 1, 200) < 0) break;
    char buf[512];
    if (p.revents & (POLLIN | POLLHUP)) {
      const ssize_t n = read(out[0], buf, sizeof buf);
      if (n <= 0) break;
      text.append(buf, static_cast<size_t>(n));
    }
  }
  close(out[0]);
  const auto at = text.find("http://127.0.0.1:");
  if (at == std::string::npos) {
    const std::string why = log();
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
    pid_ = -1;
    throw std::runtime_error("atelier serve did not start: " + text + why);
  }
  port_ = std::stoi(text.substr(at + 17));
}

ServerProcess::~ServerProcess() {
  if (pid_ > 0) {
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
  }
  if (stderrFd_ >= 0) close(stderrFd_);
}

std::string ServerProcess::log() {
  char buf[65536];
  for (ssize_t n; (n = read(stderrFd_, buf, sizeof buf)) > 0;)
    log_.append(buf, static_cast<size_t>(n));
  return log_;
}

int ServerProcess::terminate(double seconds) {
  if (pid_ <= 0) return -1;
  kill(pid_, SIGTERM);
  return wait(seconds);
}

int ServerProcess::wait(double seconds) {
  if (pid_ <= 0) return -1;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  int status = 0;
  while (std::chrono::steady_clock::now() < deadline) {
    log();  // keep the pipe drained so the server never blocks on stderr
    if (waitpid(pid_, &status, WNOHANG) == pid_) {
      pid_ = -1;
      return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return -1;
}

double residentMb(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("VmRSS:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  return -1;
}

}  // namespace atelier::test
