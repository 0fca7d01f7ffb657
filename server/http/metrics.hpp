#pragma once
// Counters of the running server, shown at GET /metrics in the Prometheus text format (version 0.0.4).
// Lock-free: every counter is an atomic that any thread may bump. No health data: counts and timings only.
#include <array>
#include <atomic>
#include <cstdint>
#include <string>

namespace fayin::http {

class Metrics {
 public:
  // Upper bounds (seconds) of the request latency histogram's buckets; +Inf is implied.
  static constexpr std::array<double, 12> kLatencyBuckets = {0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 0.5, 1.0, 2.5, 10.0};

  std::atomic<std::int64_t> connections_open{0};      // HTTP and WebSocket connections now open (gauge)
  std::atomic<std::uint64_t> connections_total{0};    // accepted since start
  std::atomic<std::uint64_t> connections_refused{0};  // refused at the connection limit
  std::atomic<std::int64_t> viewers_open{0};          // WebSocket stream sessions now open (gauge)
  std::atomic<std::uint64_t> requests_total{0};
  std::atomic<std::uint64_t> responses_4xx{0};
  std::atomic<std::uint64_t> responses_5xx{0};
  std::atomic<std::uint64_t> clips_synthesized{0};
  std::atomic<std::uint64_t> clip_cache_hits{0};
  std::atomic<std::uint64_t> clip_cache_misses{0};
  std::atomic<std::uint64_t> clip_cache_evictions{0};
  std::atomic<std::int64_t> clip_cache_bytes{0};  // gauge
  std::atomic<std::uint64_t> frames_sent{0};
  std::atomic<std::uint64_t> bytes_sent{0};      // WebSocket frame payload bytes
  std::atomic<std::uint64_t> frames_dropped{0};  // frames a slow viewer did not get
  std::atomic<std::uint64_t> viewers_closed_lagging{0};
  std::atomic<std::int64_t> rooms_open{0};          // tele-rehab rooms open now (gauge)
  std::atomic<std::int64_t> room_members{0};        // room members with a live channel now (gauge)
  std::atomic<std::uint64_t> renders{0};            // PNGs drawn on the server (frames, contact sheets)
  std::atomic<std::uint64_t> render_queue_busy{0};  // render requests refused because the queue was full

  // Records one request's latency (from its first byte read to its response written).
  void observe_request_seconds(double seconds);

  std::string prometheus_text() const;

 private:
  std::array<std::atomic<std::uint64_t>, kLatencyBuckets.size() + 1> latency_counts_{};  // last: +Inf
  std::atomic<std::uint64_t> latency_sum_us_{0};
};

}  // namespace fayin::http
