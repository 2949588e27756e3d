#pragma once
// The standard process_* series every Prometheus client library exports (CPU seconds,
// resident and virtual memory, open and maximum file descriptors, start time), read from
// /proc and getrusage at scrape time, so dashboards built for them work unchanged.
#include <string>

namespace atelier::server {

// Their exposition text (HELP, TYPE and value of each); a series that cannot be read is left
// out, never reported as 0.
std::string processMetrics();

}  // namespace atelier::server
