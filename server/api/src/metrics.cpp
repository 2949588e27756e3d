#include "atelier/api/metrics.hpp"

#include <unistd.h>

#include <cstdio>
#include <sstream>

namespace atelier::server {

namespace {

std::string bucketText(double le) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", le);
  return buf;
}

}  // namespace

const std::vector<double>& Metrics::buckets() {
  static const std::vector<double> b = {0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 0.5, 1, 2.5, 5, 10};
  return b;
}

void Metrics::observe(Histogram& h, double v) {
  if (h.counts.empty()) h.counts.assign(buckets().size(), 0);
  for (size_t i = 0; i < buckets().size(); ++i)
    if (v <= buckets()[i]) ++h.counts[i];
  h.sum += v;
  ++h.count;
}

std::string Metrics::escapeLabel(const std::string& value) {
  std::string out;
  for (char c : value) {
    if (c == '\\')
      out += "\\\\";
    else if (c == '"')
      out += "\\\"";
    else if (c == '\n')
      out += "\\n";
    else
      out += c;
  }
  return out;
}

void Metrics::countRequest(const std::string& route, int status) {
  std::lock_guard lock(mutex_);
  ++requests_[{route, status}];
}

void Metrics::observeRender(const std::string& style, double renderSeconds, double encodeSeconds) {
  std::lock_guard lock(mutex_);
  observe(render_[style], renderSeconds);
  observe(encode_[style], encodeSeconds);
}

void Metrics::countCache(bool hit) {
  std::lock_guard lock(mutex_);
  (hit ? hits_ : misses_) += 1;
}

void Metrics::countDropped(const std::string& reason) {
  std::lock_guard lock(mutex_);
  ++dropped_[reason];
}

void Metrics::addGauge(const std::string& name, const std::string& help,
                       std::function<double()> value) {
  std::lock_guard lock(mutex_);
  gauges_.emplace_back(name, help, std::move(value));
}

std::string Metrics::render() const {
  std::lock_guard lock(mutex_);
  std::ostringstream o;
  o.precision(17);  // sums and gauges exactly as held; counters are integers
  o << "# HELP atelier_http_requests_total HTTP requests by route and status.\n"
       "# TYPE atelier_http_requests_total counter\n";
  for (const auto& [key, n] : requests_)
    o << "atelier_http_requests_total{route=\"" << escapeLabel(key.first) << "\",status=\""
      << key.second << "\"} " << n << "\n";
  const auto histograms = [&](const char* name, const char* help,
                              const std::map<std::string, Histogram>& hs) {
    o << "# HELP " << name << " " << help << "\n# TYPE " << name << " histogram\n";
    for (const auto& [label, h] : hs) {
      const std::string style = escapeLabel(label);
      for (size_t i = 0; i < buckets().size(); ++i)
        o << name << "_bucket{style=\"" << style << "\",le=\"" << bucketText(buckets()[i]) << "\"} "
          << h.counts[i] << "\n";
      o << name << "_bucket{style=\"" << style << "\",le=\"+Inf\"} " << h.count << "\n";
      o << name << "_sum{style=\"" << style << "\"} " << h.sum << "\n";
      o << name << "_count{style=\"" << style << "\"} " << h.count << "\n";
    }
  };
  histograms("atelier_render_duration_seconds", "Time on the GL thread per render, by style.",
             render_);
  histograms("atelier_encode_duration_seconds", "PNG encoding time per render, by style.", encode_);
  o << "# HELP atelier_response_cache_hits_total Renders answered from the response cache.\n"
       "# TYPE atelier_response_cache_hits_total counter\natelier_response_cache_hits_total "
    << hits_ << "\n";
  o << "# HELP atelier_response_cache_misses_total Renders not in the response cache.\n"
       "# TYPE atelier_response_cache_misses_total counter\natelier_response_cache_misses_total "
    << misses_ << "\n";
  o << "# HELP atelier_renders_dropped_total Renders not finished: client gone while queued, "
       "superseded on their X-Atelier-Stream while queued, or stopped at their deadline.\n"
       "# TYPE atelier_renders_dropped_total counter\n";
  for (const char* reason : {"client_gone", "superseded", "deadline"}) {
    const auto it = dropped_.find(reason);
    o << "atelier_renders_dropped_total{reason=\"" << reason << "\"} "
      << (it == dropped_.end() ? 0 : it->second) << "\n";
  }
  for (const auto& [name, help, value] : gauges_)
    o << "# HELP " << name << " " << help << "\n# TYPE " << name << " gauge\n"
      << name << " " << value() << "\n";
  return o.str();
}

}  // namespace atelier::server
