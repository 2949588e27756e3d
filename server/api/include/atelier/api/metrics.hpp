#pragma once
// Prometheus metrics: request counts by route and status, render/encode duration histograms by
// style, cache hits and misses. Thread-safe; gauges are read at scrape time. Label values
// come from fixed sets (route templates, technique names), so the series are bounded; they
// are escaped all the same.
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <vector>

namespace atelier::server {

class Metrics {
 public:
  // `route` is a route template ("/api/v1/models/{id...}"), "unmatched" or "rejected".
  void countRequest(const std::string& route, int status);
  void observeRender(const std::string& style, double renderSeconds, double encodeSeconds);
  void countCache(bool hit);
  // A render not finished: `reason` is "client_gone" (dropped from the queue) or "deadline"
  // (stopped between passes).
  void countDropped(const std::string& reason);
  // Adds a gauge computed when /metrics is scraped.
  void addGauge(const std::string& name, const std::string& help, std::function<double()> value);
  // The Prometheus text exposition format (version 0.0.4).
  std::string render() const;
  // A label value escaped per that format (backslash, double quote, line feed).
  static std::string escapeLabel(const std::string& value);

 private:
  struct Histogram {
    std::vector<std::uint64_t> counts;  // per bucket (cumulative at render time)
    double sum = 0;
    std::uint64_t count = 0;
  };
  static const std::vector<double>& buckets();
  static void observe(Histogram& h, double v);

  mutable std::mutex mutex_;
  std::map<std::pair<std::string, int>, std::uint64_t> requests_;
  std::map<std::string, Histogram> render_, encode_;
  std::uint64_t hits_ = 0, misses_ = 0;
  std::map<std::string, std::uint64_t> dropped_;
  std::vector<std::tuple<std::string, std::string, std::function<double()>>> gauges_;
};

}  // namespace atelier::server
