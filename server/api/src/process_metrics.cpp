#include "process_metrics.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

#include "atelier/core/resident_memory.hpp"

namespace atelier::server {

namespace {

// This process's start, in seconds since the epoch: the boot time (/proc/stat's btime) plus
// the start in clock ticks after boot (/proc/self/stat's 22nd field).
std::optional<double> startTimeSeconds() {
  std::ifstream stat("/proc/self/stat");
  std::string line;
  if (!std::getline(stat, line)) return std::nullopt;
  const auto close = line.rfind(')');  // the command name may hold spaces and parentheses
  if (close == std::string::npos) return std::nullopt;
  std::istringstream fields(line.substr(close + 2));
  std::string field;
  for (int i = 3; i <= 22 && fields >> field; ++i) {
    if (i < 22) continue;
    std::ifstream boot("/proc/stat");
    for (std::string key; boot >> key;) {
      if (key != "btime") continue;
      double btime = 0;
      boot >> btime;
      return btime + std::stod(field) / static_cast<double>(sysconf(_SC_CLK_TCK));
    }
  }
  return std::nullopt;
}

std::optional<double> virtualBytes() {
  std::ifstream statm("/proc/self/statm");
  double pages = 0;
  if (!(statm >> pages)) return std::nullopt;
  return pages * static_cast<double>(sysconf(_SC_PAGESIZE));
}

std::optional<double> openFds() {
  std::error_code ec;
  double n = 0;
  for (auto it = std::filesystem::directory_iterator("/proc/self/fd", ec);
       !ec && it != std::filesystem::directory_iterator(); it.increment(ec))
    ++n;
  if (ec) return std::nullopt;
  return n - 1;  // less the descriptor the listing itself holds open
}

}  // namespace

std::string processMetrics() {
  std::ostringstream o;
  o.precision(17);
  const auto series = [&](const char* name, const char* help, const char* type,
                          std::optional<double> value) {
    if (!value) return;
    o << "# HELP " << name << " " << help << "\n# TYPE " << name << " " << type << "\n"
      << name << " " << *value << "\n";
  };
  rusage usage{};
  std::optional<double> cpu;
  if (getrusage(RUSAGE_SELF, &usage) == 0)
    cpu = static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
          static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec) / 1e6;
  series("process_cpu_seconds_total", "Total user and system CPU time spent in seconds.", "counter",
         cpu);
  const std::size_t rss = residentBytes();
  series("process_resident_memory_bytes", "Resident memory size in bytes.", "gauge",
         rss ? std::optional<double>(static_cast<double>(rss)) : std::nullopt);
  series("process_virtual_memory_bytes", "Virtual memory size in bytes.", "gauge", virtualBytes());
  series("process_open_fds", "Number of open file descriptors.", "gauge", openFds());
  rlimit files{};
  series("process_max_fds", "Maximum number of open file descriptors.", "gauge",
         getrlimit(RLIMIT_NOFILE, &files) == 0 && files.rlim_cur != RLIM_INFINITY
             ? std::optional<double>(static_cast<double>(files.rlim_cur))
             : std::nullopt);
  series("process_start_time_seconds", "Start time of the process since unix epoch in seconds.",
         "gauge", startTimeSeconds());
  return o.str();
}

}  // namespace atelier::server
