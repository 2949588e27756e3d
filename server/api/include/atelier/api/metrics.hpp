#pragma once
// Prometheus metrics, named after its conventions (units in the name, counters end in _total):
// request durations by route template and status class, render, encode, queue-wait and import
// duration histograms, cache hits and misses, dropped renders; gauges and counters the
// server computes at scrape time; and the standard process_* series. Thread-safe. Label values
// come from fixed sets (route templates, technique names, reasons), so the series are bounded;
// they are escaped all the same.
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

namespace atelier::server {

class Metrics {
 public:
  // `route` is a route template ("/api/v1/models/{id...}"), "unmatched" or "rejected";
  // `seconds` from the request's arrival to its answer.
  void countRequest(const std::string& route, int status, double seconds);
  void observeRender(const std::string& style, double renderSeconds, double encodeSeconds);
  void observeQueueWait(double seconds);
  void observeImport(double seconds);
  void countCache(bool hit);       // the response cache
  void countModelCache(bool hit);  // the model cache: an imported scene found, or an import
  // A render not finished: `reason` is "client_gone" or "superseded" (dropped from the queue),
  // "deadline" (stopped between passes) or "too_late" (not started: its deadline left less
  // than it costs).
  void countDropped(const std::string& reason);
  // A gauge or a counter (whose name ends in _total) computed when /metrics is scraped.
  void addGauge(const std::string& name, const std::string& help, std::function<double()> value);
  void addCounter(const std::string& name, const std::string& help, std::function<double()> value);
  // A gauge with one label: one series per value `values` returns, at scrape time.
  using LabelledValues = std::vector<std::pair<std::string, double>>;
  void addLabelledGauge(const std::string& name, const std::string& help, const std::string& label,
                        std::function<LabelledValues()> values);
  // The Prometheus text exposition format (version 0.0.4).
  std::string render() const;
  // A label value escaped per that format (backslash, double quote, line feed).
  static std::string escapeLabel(const std::string& value);
  // The histograms' upper bounds in seconds: up to 60, past the default 30 s deadline.
  static const std::vector<double>& buckets();

 private:
  struct Histogram {
    std::vector<std::uint64_t> counts;  // per bucket (cumulative at render time)
    double sum = 0;
    std::uint64_t count = 0;
  };
  struct Computed {
    std::string name, help, type, label;
    std::function<LabelledValues()> values;
  };
  static void observe(Histogram& h, double v);
  void addComputed(Computed c);

  mutable std::mutex mutex_;
  std::map<std::pair<std::string, int>, std::uint64_t> requests_;
  // By their labels as written ("route=\"/x\",status_class=\"2xx\"", "style=\"cel\"", "").
  std::map<std::string, Histogram> requestDurations_, render_, encode_, queueWait_, imports_;
  std::uint64_t hits_ = 0, misses_ = 0, modelHits_ = 0, modelMisses_ = 0;
  std::map<std::string, std::uint64_t> dropped_;
  std::vector<Computed> computed_;
};

}  // namespace atelier::server
