#pragma once
// The JSON resources under /api/v1 (speakers, phonemes, texts, clips, heads; sign-in, users and the audit log of
// api/auth_routes.hpp) and the OpenAPI document that
// describes them (server/api/openapi.json, compiled in; a test checks that it names exactly these routes).
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>

#include "api/work_queue.hpp"
#include "auth/failure_limiter.hpp"
#include "http/api.hpp"
#include "http/metrics.hpp"
#include "http/router.hpp"
#include "rooms/room_hub.hpp"
#include "store/database.hpp"
#include "stream/clip_cache.hpp"
#include "stream/clip_maker.hpp"

namespace fayin::render {
class RenderService;
}

namespace fayin::api {

struct Services {
  stream::ClipMaker& maker;
  stream::ClipCache& cache;
  http::Metrics& metrics;
  WorkQueue& work;
  store::Database& db;  // reads of speakers, sessions, users, the audit log; guarded by db_mutex
  std::mutex& db_mutex;
  store::Database& slow_db;  // sign-in's argon2 work (api/auth_routes.hpp); guarded by slow_mutex
  std::mutex& slow_mutex;
  auth::FailureLimiter& failures;                   // failed sign-ins, counted in memory (auth/failure_limiter.hpp)
  std::shared_ptr<rooms::RoomHub> rooms = nullptr;  // tele-rehab rooms (api/room_routes.hpp); null: they answer 503
  // PNGs of clips and the reports' contact sheets (api/render_routes.hpp); null: 503 rendering_unavailable
  render::RenderService* render = nullptr;
  // Makes the frames of a clip after its first (stream::ClipMaker::start), once POST /api/v1/clips has its answer:
  // one thread, so that a request that needs all of a clip's frames, posted after it, runs once they are made.
  // Null: every frame is made before the answer.
  WorkQueue* frames = nullptr;
};

void add_routes(http::Router& router, Services services);

// The OpenAPI 3 document served at /api/v1/openapi.json.
std::string_view openapi_document();

}  // namespace fayin::api
