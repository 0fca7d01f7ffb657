#include "api/clip_lookup.hpp"

namespace fayin::api {

std::expected<std::shared_ptr<const stream::Clip>, http::ApiResponse> cached_clip(stream::ClipCache& cache, const http::ApiRequest& req) {
  const std::string& id = req.params.at("id");
  if (auto clip = cache.find(id)) return clip;
  return std::unexpected(http::error_response(
      404, "not_found", "clip '" + id.substr(0, 64) + "' is not in the cache (never made, or evicted): POST /api/v1/clips again"));
}

void count_clip_lookup(http::Metrics& metrics, const stream::ClipCache& cache, bool hit) {
  (hit ? metrics.clip_cache_hits : metrics.clip_cache_misses).fetch_add(1, std::memory_order_relaxed);
  if (!hit) metrics.clips_synthesized.fetch_add(1, std::memory_order_relaxed);
  const stream::ClipCache::Stats st = cache.stats();
  metrics.clip_cache_bytes.store(static_cast<std::int64_t>(st.bytes), std::memory_order_relaxed);
  metrics.clip_cache_evictions.store(st.evictions, std::memory_order_relaxed);
}

}  // namespace fayin::api
