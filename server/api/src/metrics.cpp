#include "atelier/api/metrics.hpp"

#include <cstdio>
#include <sstream>

#include "process_metrics.hpp"

namespace atelier::server {

namespace {

std::string bucketText(double le) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", le);
  return buf;
}

// "2xx" for 204: a bounded label (a status per series would multiply every route by dozens).
std::string statusClass(int status) {
  return std::to_string(status / 100) + "xx";
}

// One series without labels, in the labelled form every computed series shares.
std::function<Metrics::LabelledValues()> unlabelled(std::function<double()> value) {
  return [value = std::move(value)] { return Metrics::LabelledValues{{"", value()}}; };
}

}  // namespace

const std::vector<double>& Metrics::buckets() {
  static const std::vector<double> b = {0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 0.5,
                                        1,     2.5,  5,     10,   30,  60};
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

void Metrics::countRequest(const std::string& route, int status, double seconds) {
  std::lock_guard lock(mutex_);
  ++requests_[{route, status}];
  observe(requestDurations_["route=\"" + escapeLabel(route) + "\",status_class=\"" +
                            statusClass(status) + "\""],
          seconds);
}

void Metrics::observeRender(const std::string& style, double renderSeconds, double encodeSeconds) {
  std::lock_guard lock(mutex_);
  const std::string labels = "style=\"" + escapeLabel(style) + "\"";
  observe(render_[labels], renderSeconds);
  observe(encode_[labels], encodeSeconds);
}

void Metrics::observeQueueWait(double seconds) {
  std::lock_guard lock(mutex_);
  observe(queueWait_[""], seconds);
}

void Metrics::observeImport(double seconds) {
  std::lock_guard lock(mutex_);
  observe(imports_[""], seconds);
}

void Metrics::countCache(bool hit) {
  std::lock_guard lock(mutex_);
  (hit ? hits_ : misses_) += 1;
}

void Metrics::countModelCache(bool hit) {
  std::lock_guard lock(mutex_);
  (hit ? modelHits_ : modelMisses_) += 1;
}

void Metrics::countDropped(const std::string& reason) {
  std::lock_guard lock(mutex_);
  ++dropped_[reason];
}

void Metrics::addComputed(Computed c) {
  std::lock_guard lock(mutex_);
  computed_.push_back(std::move(c));
}

void Metrics::addGauge(const std::string& name, const std::string& help,
                       std::function<double()> value) {
  addComputed({name, help, "gauge", "", unlabelled(std::move(value))});
}

void Metrics::addCounter(const std::string& name, const std::string& help,
                         std::function<double()> value) {
  addComputed({name, help, "counter", "", unlabelled(std::move(value))});
}

void Metrics::addLabelledGauge(const std::string& name, const std::string& help,
                               const std::string& label, std::function<LabelledValues()> values) {
  addComputed({name, help, "gauge", label, std::move(values)});
}

std::string Metrics::render() const {
  std::lock_guard lock(mutex_);
  std::ostringstream o;
  o.precision(17);  // sums and gauges exactly as held; counters are integers
  const auto head = [&](const char* name, const char* help, const char* type) {
    o << "# HELP " << name << " " << help << "\n# TYPE " << name << " " << type << "\n";
  };
  head("atelier_http_requests_total", "HTTP requests by route and status.", "counter");
  for (const auto& [key, n] : requests_)
    o << "atelier_http_requests_total{route=\"" << escapeLabel(key.first) << "\",status=\""
      << key.second << "\"} " << n << "\n";
  const auto histograms = [&](const char* name, const char* help,
                              const std::map<std::string, Histogram>& hs) {
    head(name, help, "histogram");
    for (const auto& [labels, h] : hs) {
      const std::string before = labels.empty() ? "" : labels + ",";
      const std::string only = labels.empty() ? "" : "{" + labels + "}";
      for (size_t i = 0; i < buckets().size(); ++i)
        o << name << "_bucket{" << before << "le=\"" << bucketText(buckets()[i]) << "\"} "
          << h.counts[i] << "\n";
      o << name << "_bucket{" << before << "le=\"+Inf\"} " << h.count << "\n";
      o << name << "_sum" << only << " " << h.sum << "\n";
      o << name << "_count" << only << " " << h.count << "\n";
    }
  };
  histograms("atelier_http_request_duration_seconds",
             "From a request's arrival to its answer, by route template and status class.",
             requestDurations_);
  histograms("atelier_render_duration_seconds", "Time on the GL thread per render, by style.",
             render_);
  histograms("atelier_encode_duration_seconds", "Image encoding time per render, by style.",
             encode_);
  histograms("atelier_queue_wait_seconds", "Time a render waited in the queue for a worker.",
             queueWait_);
  histograms("atelier_import_duration_seconds", "Time to import a model (sandboxed or not).",
             imports_);
  head("atelier_response_cache_hits_total", "Renders answered from the response cache.", "counter");
  o << "atelier_response_cache_hits_total " << hits_ << "\n";
  head("atelier_response_cache_misses_total", "Renders not in the response cache.", "counter");
  o << "atelier_response_cache_misses_total " << misses_ << "\n";
  head("atelier_model_cache_hits_total", "Requests whose model was already imported.", "counter");
  o << "atelier_model_cache_hits_total " << modelHits_ << "\n";
  head("atelier_model_cache_misses_total", "Requests whose model had to be imported.", "counter");
  o << "atelier_model_cache_misses_total " << modelMisses_ << "\n";
  head("atelier_renders_dropped_total",
       "Renders not finished: client gone or superseded on their X-Atelier-Stream while queued, "
       "stopped at their deadline, or not started because their deadline left too little.",
       "counter");
  for (const char* reason : {"client_gone", "superseded", "deadline", "too_late"}) {
    const auto it = dropped_.find(reason);
    o << "atelier_renders_dropped_total{reason=\"" << reason << "\"} "
      << (it == dropped_.end() ? 0 : it->second) << "\n";
  }
  for (const Computed& c : computed_) {
    head(c.name.c_str(), c.help.c_str(), c.type.c_str());
    for (const auto& [value, number] : c.values()) {
      o << c.name;
      if (!c.label.empty()) o << "{" << c.label << "=\"" << escapeLabel(value) << "\"}";
      o << " " << number << "\n";
    }
  }
  o << processMetrics();
  return o.str();
}

}  // namespace atelier::server
