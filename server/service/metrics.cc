#include "server/service/metrics.h"

#include <cstdio>

namespace odori::service {
namespace {

void Line(std::string* out, const std::string& name, const std::string& labels, double value) {
  char number[64];
  std::snprintf(number, sizeof number, "%.17g", value);
  *out += name;
  if (!labels.empty()) *out += "{" + labels + "}";
  *out += " ";
  *out += number;
  *out += "\n";
}

void Header(std::string* out, const std::string& name, const char* type, const char* help) {
  *out += "# HELP " + name + " " + help + "\n# TYPE " + name + " " + type + "\n";
}

// Appends the histogram `name` with `labels` ("" or `key="value"`) in text format.
void WriteHistogram(const LatencyHistogram& h, const std::string& name, const std::string& labels,
                    std::string* out) {
  const std::string sep = labels.empty() ? "" : labels + ",";
  for (std::size_t i = 0; i < LatencyHistogram::kBounds.size(); ++i) {
    char bound[32];
    std::snprintf(bound, sizeof bound, "%g", LatencyHistogram::kBounds[i]);
    Line(out, name + "_bucket", sep + "le=\"" + bound + "\"",
         static_cast<double>(h.counts()[i]));
  }
  Line(out, name + "_bucket", sep + "le=\"+Inf\"", static_cast<double>(h.count()));
  Line(out, name + "_sum", labels, h.sum());
  Line(out, name + "_count", labels, static_cast<double>(h.count()));
}

}  // namespace

void Metrics::ConnectionOpened() {
  std::lock_guard lock(mutex_);
  ++open_;
  ++opened_;
}
void Metrics::ConnectionClosed() {
  std::lock_guard lock(mutex_);
  if (open_ > 0) --open_;
}
void Metrics::Message(const std::string& type) {
  std::lock_guard lock(mutex_);
  ++messages_[type];
}
void Metrics::ErrorReply(const std::string& code) {
  std::lock_guard lock(mutex_);
  ++errors_[code];
}
void Metrics::ScoreAccepted() {
  std::lock_guard lock(mutex_);
  ++scores_;
}
void Metrics::RequestLatency(const std::string& type, double seconds) {
  std::lock_guard lock(mutex_);
  requests_[type].Observe(seconds);
}
void Metrics::RenderLatency(double seconds) {
  std::lock_guard lock(mutex_);
  renders_.Observe(seconds);
}
void Metrics::MachineLearned(double seconds) {
  std::lock_guard lock(mutex_);
  learning_.Observe(seconds);
}
std::uint64_t Metrics::open_connections() const {
  std::lock_guard lock(mutex_);
  return open_;
}

std::string Metrics::Text(const Gauges& g) const {
  std::lock_guard lock(mutex_);
  std::string out;
  Header(&out, "odori_connections", "gauge", "Open WebSocket connections.");
  Line(&out, "odori_connections", "", static_cast<double>(open_));
  Header(&out, "odori_connections_total", "counter", "WebSocket connections accepted.");
  Line(&out, "odori_connections_total", "", static_cast<double>(opened_));
  Header(&out, "odori_messages_total", "counter", "Client messages by type.");
  for (const auto& [type, n] : messages_)
    Line(&out, "odori_messages_total", "type=\"" + type + "\"", static_cast<double>(n));
  Header(&out, "odori_errors_total", "counter", "Error replies by code.");
  for (const auto& [code, n] : errors_)
    Line(&out, "odori_errors_total", "code=\"" + code + "\"", static_cast<double>(n));
  Header(&out, "odori_scores_total", "counter", "Scores durably committed.");
  Line(&out, "odori_scores_total", "", static_cast<double>(scores_));
  Header(&out, "odori_sessions", "gauge", "Sessions in memory.");
  Line(&out, "odori_sessions", "", static_cast<double>(g.sessions));
  Header(&out, "odori_render_queue", "gauge", "Render jobs waiting for a worker.");
  Line(&out, "odori_render_queue", "", static_cast<double>(g.render_queue));
  Header(&out, "odori_render_in_flight", "gauge", "Pictures being drawn or waiting.");
  Line(&out, "odori_render_in_flight", "", static_cast<double>(g.render_in_flight));
  Header(&out, "odori_renders_total", "counter", "Pictures drawn.");
  Line(&out, "odori_renders_total", "", static_cast<double>(g.rendered));
  Header(&out, "odori_render_cache_hits_total", "counter", "Pictures served from the cache.");
  Line(&out, "odori_render_cache_hits_total", "", static_cast<double>(g.render_cache_hits));
  Header(&out, "odori_render_worker_processes", "gauge",
         "Render workers drawing in a process of their own (the others draw in the server's).");
  Line(&out, "odori_render_worker_processes", "", static_cast<double>(g.render_worker_processes));
  Header(&out, "odori_routines_danced_total", "counter",
         "Routines planned and danced in Bullet (checks, videos, reports).");
  Line(&out, "odori_routines_danced_total", "", static_cast<double>(g.routines_danced));
  Header(&out, "odori_routine_dance_seconds_total", "counter",
         "Wall time spent planning routines and dancing them in Bullet.");
  Line(&out, "odori_routine_dance_seconds_total", "", g.routine_dance_seconds);
  Header(&out, "odori_routine_render_seconds_total", "counter",
         "Wall time spent drawing and encoding the danced routines' videos.");
  Line(&out, "odori_routine_render_seconds_total", "", g.routine_render_seconds);
  Header(&out, "odori_routine_cache_bytes", "gauge",
         "Bytes of routine videos and reports kept for the next asking.");
  Line(&out, "odori_routine_cache_bytes", "", static_cast<double>(g.routine_cache_bytes));
  Header(&out, "odori_commit_waiting", "gauge", "Writes waiting for the group commit.");
  Line(&out, "odori_commit_waiting", "", static_cast<double>(g.commit_waiting));
  Header(&out, "odori_commits_total", "counter", "Database transactions committed.");
  Line(&out, "odori_commits_total", "", static_cast<double>(g.commits));
  Header(&out, "odori_committed_writes_total", "counter", "Writes in those transactions.");
  Line(&out, "odori_committed_writes_total", "", static_cast<double>(g.committed_writes));
  Header(&out, "odori_commit_seconds", "histogram",
         "Each database transaction from its start to durable (the disk's sync included).");
  WriteHistogram(g.commit_seconds, "odori_commit_seconds", "", &out);
  Header(&out, "odori_writer_checkpoint_seconds", "histogram",
         "Checkpoint work the writer does itself between transactions (commits wait meanwhile).");
  WriteHistogram(g.writer_checkpoint_seconds, "odori_writer_checkpoint_seconds", "", &out);
  Header(&out, "odori_request_seconds", "histogram",
         "From a request's arrival to its reply, commit included, by type.");
  for (const auto& [type, h] : requests_)
    WriteHistogram(h, "odori_request_seconds", "type=\"" + type + "\"", &out);
  Header(&out, "odori_render_seconds", "histogram", "Time to answer a render request.");
  WriteHistogram(renders_, "odori_render_seconds", "", &out);
  Header(&out, "odori_machine_learning_seconds", "histogram",
         "Time to train a semi-interactive session's machine evaluator, away from the service "
         "thread, at the end of a generation.");
  WriteHistogram(learning_, "odori_machine_learning_seconds", "", &out);
  return out;
}

}  // namespace odori::service
