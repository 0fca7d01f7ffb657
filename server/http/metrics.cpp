#include "http/metrics.hpp"

#include <fmt/format.h>

namespace fayin::http {

void Metrics::observe_request_seconds(double seconds) {
  std::size_t bucket = kLatencyBuckets.size();
  for (std::size_t i = 0; i < kLatencyBuckets.size(); ++i)
    if (seconds <= kLatencyBuckets[i]) {
      bucket = i;
      break;
    }
  latency_counts_[bucket].fetch_add(1, std::memory_order_relaxed);
  latency_sum_us_.fetch_add(static_cast<std::uint64_t>(seconds * 1e6), std::memory_order_relaxed);
}

std::string Metrics::prometheus_text() const {
  std::string out;
  auto metric = [&out](std::string_view name, std::string_view type, std::string_view help, const auto& value) {
    out += fmt::format("# HELP fayin_{0} {1}\n# TYPE fayin_{0} {2}\nfayin_{0} {3}\n", name, help, type, value.load());
  };
  metric("connections_open", "gauge", "HTTP and WebSocket connections open now.", connections_open);
  metric("connections_total", "counter", "Connections accepted since start.", connections_total);
  metric("connections_refused_total", "counter", "Connections refused at the connection limit.", connections_refused);
  metric("viewers_open", "gauge", "WebSocket stream viewers connected now.", viewers_open);
  metric("requests_total", "counter", "HTTP requests answered.", requests_total);
  metric("responses_4xx_total", "counter", "HTTP responses with a 4xx status.", responses_4xx);
  metric("responses_5xx_total", "counter", "HTTP responses with a 5xx status.", responses_5xx);
  metric("clips_synthesized_total", "counter", "Clips synthesized, deformed and encoded.", clips_synthesized);
  metric("clip_cache_hits_total", "counter", "Clip requests served from the cache.", clip_cache_hits);
  metric("clip_cache_misses_total", "counter", "Clip requests that had to be synthesized.", clip_cache_misses);
  metric("clip_cache_evictions_total", "counter", "Clips evicted from the cache to stay within its memory bound.", clip_cache_evictions);
  metric("clip_cache_bytes", "gauge", "Bytes held by cached clips.", clip_cache_bytes);
  metric("frames_sent_total", "counter", "Binary frame messages sent to viewers.", frames_sent);
  metric("bytes_sent_total", "counter", "Bytes of frame messages sent to viewers.", bytes_sent);
  metric("frames_dropped_total", "counter", "Frames not sent to a viewer that could not keep up.", frames_dropped);
  metric("viewers_closed_lagging_total", "counter", "Viewers closed because they lagged too far behind.", viewers_closed_lagging);
  metric("rooms_open", "gauge", "Tele-rehab rooms open now.", rooms_open);
  metric("room_members", "gauge", "Room members with a live channel open now.", room_members);
  metric("renders_total", "counter", "PNG images drawn on the server (frames and contact sheets).", renders);
  metric("render_queue_busy_total", "counter", "Render requests refused because the render queue was full.", render_queue_busy);

  out +=
      "# HELP fayin_request_duration_seconds HTTP request latency, first byte read to response written.\n"
      "# TYPE fayin_request_duration_seconds histogram\n";
  std::uint64_t cumulative = 0;
  for (std::size_t i = 0; i < kLatencyBuckets.size(); ++i) {
    cumulative += latency_counts_[i].load(std::memory_order_relaxed);
    out += fmt::format("fayin_request_duration_seconds_bucket{{le=\"{}\"}} {}\n", kLatencyBuckets[i], cumulative);
  }
  cumulative += latency_counts_.back().load(std::memory_order_relaxed);
  out += fmt::format("fayin_request_duration_seconds_bucket{{le=\"+Inf\"}} {}\n", cumulative);
  out += fmt::format("fayin_request_duration_seconds_sum {}\n", static_cast<double>(latency_sum_us_.load()) / 1e6);
  out += fmt::format("fayin_request_duration_seconds_count {}\n", cumulative);
  return out;
}

}  // namespace fayin::http
