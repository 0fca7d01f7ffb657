#pragma once
// What the routes that serve a cached clip, and those that make one off the network threads, share: the 404 of
// a clip that is not (or no longer) cached, and the metrics of a cache lookup. No Beast.
#include <expected>
#include <memory>
#include <string>

#include "http/api.hpp"
#include "http/metrics.hpp"
#include "stream/clip_cache.hpp"

namespace fayin::api {

// The clip whose id is the path's {id}, or 404 not_found telling the client to POST /api/v1/clips again.
std::expected<std::shared_ptr<const stream::Clip>, http::ApiResponse> cached_clip(stream::ClipCache& cache, const http::ApiRequest& req);

// Counts one get_or_make that found or made a clip (a hit, or a miss and a synthesis) and updates the cache's
// byte and eviction gauges.
void count_clip_lookup(http::Metrics& metrics, const stream::ClipCache& cache, bool hit);

}  // namespace fayin::api
