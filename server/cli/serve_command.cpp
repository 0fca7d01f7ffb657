// fayin serve: the therapy server (docs/server.md). Opens the store, binds the default speaker's head, and
// serves the API, the web client and the frame stream until SIGINT or SIGTERM.
#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <any>
#include <charconv>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <mutex>
#include <thread>

#include "api/auth_routes.hpp"
#include "api/retention.hpp"
#include "api/room_routes.hpp"
#include "api/route_helpers.hpp"
#include "api/routes.hpp"
#include "api/work_queue.hpp"
#include "auth/accounts.hpp"
#include "auth/token_key.hpp"
#include "cli/bind_progress.hpp"
#include "cli/command.hpp"
#include "cli/subcommand.hpp"
#include "http/forwarded.hpp"
#include "http/log.hpp"
#include "http/metrics.hpp"
#include "http/router.hpp"
#include "http/server.hpp"
#include "render/render_service.hpp"
#include "rooms/room_hub.hpp"
#include "rooms/room_session.hpp"
#include "rooms/room_ticker.hpp"
#include "store/default_speaker.hpp"
#include "stream/clip_cache.hpp"
#include "stream/clip_maker.hpp"
#include "ws/viewer_session.hpp"

namespace fayin::cli {
namespace {

// --render-queue: a few hundred waiting pictures are minutes of drawing (docs/render.md), longer than any client waits.
constexpr std::size_t kMaxRenderQueue = 256;
// How often ended windows of failed sign-ins are looked for and audited (api::append_failure_reports).
constexpr std::chrono::milliseconds kFailureReportInterval{60'000};

// --metrics-token-file: a token short enough to guess is no better than none.
constexpr std::size_t kMinMetricsTokenChars = 16;
constexpr std::size_t kMaxMetricsTokenChars = 256;

std::expected<std::string, CommandError> read_metrics_token(const std::string& path) {
  std::ifstream in(path);
  std::string token;
  if (!in || !std::getline(in, token))
    return std::unexpected(CommandError{kExitBadInput, "--metrics-token-file " + path + ": cannot be read"});
  const bool printable =
      std::ranges::all_of(token, [](char c) { return static_cast<unsigned char>(c) > 0x20 && static_cast<unsigned char>(c) < 0x7f; });
  if (token.size() < kMinMetricsTokenChars || token.size() > kMaxMetricsTokenChars || !printable)
    return std::unexpected(
        CommandError{kExitBadInput, fmt::format("--metrics-token-file {}: the first line must be {}-{} printable characters without spaces",
                                                path, kMinMetricsTokenChars, kMaxMetricsTokenChars)});
  return token;
}

struct ServeArgs {
  std::string listen = "127.0.0.1:8080";
  std::string db = kDefaultDbPath;
  std::string web = "web";
  int threads = 2;
  int workers = 1;
  std::string tls_cert, tls_key;
  std::vector<std::string> public_hosts;
  std::vector<std::string> trusted_proxies;
  std::string metrics_token_file;
  std::size_t clip_cache_mb = stream::kDefaultClipCacheBytes >> 20;
  int audio_retention_days = api::kDefaultAudioRetentionDays;
  bool no_render = false;  // pictures off without trying EGL (docs/render.md; FAYIN_RENDER=off does the same)
  std::size_t render_queue = render::kMaxPendingRenders;
  http::Limits limits;
  ws::ViewerLimits viewer;
  long request_timeout_ms = 15000, idle_timeout_ms = 60000, handshake_timeout_ms = 10000, max_lag_ms = 3000;
  // Rooms (docs/rooms.md): closed after this long without a control or chat; the seconds options (hidden,
  // for tests) override the minutes and the owner's 20 s grace.
  long room_idle_minutes = rooms::kDefaultIdle_ms / 60'000;
  long room_idle_seconds = 0;
  long room_owner_grace_seconds = rooms::kDefaultOwnerGrace_ms / 1000;
  long room_session_check_seconds = rooms::kDefaultSessionCheck_ms / 1000;  // live channels' sessions re-checked
};

std::expected<std::pair<std::string, unsigned short>, std::string> parse_listen(const std::string& s) {
  const auto colon = s.rfind(':');
  if (colon == std::string::npos || colon == 0) return std::unexpected("--listen: '" + s + "' is not HOST:PORT");
  unsigned port = 0;
  const char* first = s.data() + colon + 1;
  const char* last = s.data() + s.size();
  auto [end, ec] = std::from_chars(first, last, port);
  if (ec != std::errc{} || end != last || port > 65535) return std::unexpected("--listen: port in '" + s + "' is not 0-65535");
  std::string host = s.substr(0, colon);
  if (host.size() > 2 && host.front() == '[' && host.back() == ']') host = host.substr(1, host.size() - 2);
  return std::pair{host, static_cast<unsigned short>(port)};
}

CommandResult run_serve(ServeArgs a, std::ostream& out, std::ostream& err) {
  auto listen = parse_listen(a.listen);
  if (!listen) return std::unexpected(CommandError{kExitBadInput, listen.error()});
  if (a.threads < 1 || a.threads > 64) return std::unexpected(CommandError{kExitBadInput, "--threads: must be 1-64"});
  if (a.workers < 1 || a.workers > 64) return std::unexpected(CommandError{kExitBadInput, "--workers: must be 1-64"});
  if (a.tls_cert.empty() != a.tls_key.empty())
    return std::unexpected(CommandError{kExitBadInput, "--tls-cert and --tls-key: give both or neither"});
  for (const auto& [flag, path] : {std::pair{"--tls-cert", &a.tls_cert}, std::pair{"--tls-key", &a.tls_key}}) {
    std::error_code ec;
    if (!path->empty() && !std::filesystem::is_regular_file(*path, ec))
      return std::unexpected(CommandError{kExitBadInput, std::string(flag) + ": " + *path + " is not a readable file"});
  }
  for (const auto& [flag, value] :
       {std::pair{"--handshake-timeout-ms", a.handshake_timeout_ms}, std::pair{"--request-timeout-ms", a.request_timeout_ms},
        std::pair{"--idle-timeout-ms", a.idle_timeout_ms}, std::pair{"--max-lag-ms", a.max_lag_ms}})
    if (value < 1 || value > 3'600'000) return std::unexpected(CommandError{kExitBadInput, std::string(flag) + ": must be 1-3600000"});
  for (const std::string& name : a.public_hosts)
    if (name.empty() || name.size() > 253 ||
        name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789.-") != std::string::npos)
      return std::unexpected(CommandError{kExitBadInput, "--public-host: '" + name.substr(0, 64) + "' is not a DNS name"});
  std::vector<std::string> trusted_proxies;
  for (const std::string& proxy : a.trusted_proxies) {
    auto address = http::canonical_address(proxy);
    if (!address)
      return std::unexpected(CommandError{kExitBadInput, "--trusted-proxy: '" + proxy.substr(0, 64) + "' is not an IPv4 or IPv6 address"});
    trusted_proxies.push_back(std::move(*address));
  }
  std::string metrics_token;
  if (!a.metrics_token_file.empty()) {
    auto token = read_metrics_token(a.metrics_token_file);
    if (!token) return std::unexpected(token.error());
    metrics_token = std::move(*token);
  }
  if (a.audio_retention_days < 0 || a.audio_retention_days > api::kMaxAudioRetentionDays)
    return std::unexpected(CommandError{
        kExitBadInput, fmt::format("--audio-retention-days: must be 0-{} (0 keeps audio forever)", api::kMaxAudioRetentionDays)});
  if (a.room_idle_minutes < 1 || a.room_idle_minutes > 1440)
    return std::unexpected(CommandError{kExitBadInput, "--room-idle-minutes: must be 1-1440"});
  if (a.room_idle_seconds < 0 || a.room_idle_seconds > 86400)
    return std::unexpected(CommandError{kExitBadInput, "--room-idle-seconds: must be 0-86400 (0: use --room-idle-minutes)"});
  if (a.room_owner_grace_seconds < 1 || a.room_owner_grace_seconds > 3600)
    return std::unexpected(CommandError{kExitBadInput, "--room-owner-grace-seconds: must be 1-3600"});
  if (a.room_session_check_seconds < 1 || a.room_session_check_seconds > 3600)
    return std::unexpected(CommandError{kExitBadInput, "--room-session-check-seconds: must be 1-3600"});
  if (a.render_queue > kMaxRenderQueue)
    return std::unexpected(CommandError{kExitBadInput, fmt::format("--render-queue: must be 0-{}", kMaxRenderQueue)});
  if (a.clip_cache_mb < 1) return std::unexpected(CommandError{kExitBadInput, "--clip-cache-mb: must be at least 1"});
  if (a.viewer.max_queued_frames < 1) return std::unexpected(CommandError{kExitBadInput, "--max-queued-frames: must be at least 1"});
  if (a.limits.max_connections < 1 || a.limits.header_bytes < 1024 || a.limits.body_bytes < 1024 || a.limits.ws_message_bytes < 1024)
    return std::unexpected(CommandError{
        kExitBadInput,
        "--max-connections must be at least 1; --max-header-bytes, --max-body-bytes and --ws-max-message-bytes at least 1024"});

  // Every event of the server (the stream's, the rooms', retention's) goes where the request lines go: stderr, as
  // key=value lines. spdlog's own default writes to stdout, which a supervisor or a test may stop reading once it
  // has the "listening" line; a full pipe then blocks the writing thread, and through the logger every other one.
  spdlog::set_default_logger(http::http_log());
  auto maker = stream::ClipMaker::open(a.db, bind_progress(err));
  if (!maker) return std::unexpected(CommandError{kExitFailure, maker.error()});
  // The default speaker's head is bound before the first viewer arrives, so no request waits for it.
  if (auto head = (*maker)->head(store::kDefaultSpeakerId); !head) return std::unexpected(CommandError{kExitFailure, head.error().message});
  // espeak-ng loads its voice on the first synthesis (~20 ms): pay that now, not on a child's first request.
  stream::ClipRequest warm_up;
  warm_up.text = "a1";
  (void)(*maker)->make(warm_up);
  auto db = store::open_store(a.db);
  if (!db) return std::unexpected(CommandError{kExitFailure, db.error().message});
  auto slow_db = store::open_store(a.db);  // sign-in's argon2 work, so it never holds db_mutex
  if (!slow_db) return std::unexpected(CommandError{kExitFailure, slow_db.error().message});
  // Sessions, child codes and invites are stored as hashes keyed with a file beside the store. A new key makes the
  // hashes stored before it (unkeyed, before this key existed, or of a lost key) unverifiable: they are deleted,
  // so every device signs in again and every child code is issued again.
  auto key = auth::load_token_key(a.db);
  if (!key) return std::unexpected(CommandError{kExitFailure, key.error()});
  if (key->created) {
    auto forgotten = auth::Accounts(*db).forget_hashed_secrets();
    if (!forgotten) return std::unexpected(CommandError{kExitFailure, forgotten.error().message});
    spdlog::warn("event=token_key_created file=\"{}\" sessions_and_codes_deleted={}", key->path.string(), *forgotten);
  }

  http::Metrics metrics;
  stream::ClipCache cache(a.clip_cache_mb << 20);
  // Destroyed (its jobs finished) before the server: a job's response then goes to a stopped io_context.
  auto work = std::make_unique<api::WorkQueue>(static_cast<std::size_t>(a.workers));
  // The frames of clips after their first, made after their POST is answered (api::Services::frames); one thread, and
  // destroyed (its jobs finished) before the cache and after the work queue, which posts to it.
  auto frames = std::make_unique<api::WorkQueue>(1);
  std::mutex db_mutex;
  std::mutex slow_mutex;
  // Failed sign-ins are counted here, not in the store; the counts of the last window come back from the store,
  // where the last clean shutdown left them (a crash loses them: docs/accounts.md).
  auth::FailureLimiter failures;
  if (auto loaded = auth::Accounts(*db).load_failures(failures, api::now_s()); !loaded)
    return std::unexpected(CommandError{kExitFailure, loaded.error().message});
  else if (*loaded > 0)
    spdlog::info("event=sign_in_failures_restored rows={}", *loaded);
  http::Router router;
  // Rooms live in memory, on the server's clock (Unix ms: the anchor of every room's state).
  const rooms::HubOptions room_options{.idle_ms = (a.room_idle_seconds > 0 ? a.room_idle_seconds : a.room_idle_minutes * 60) * 1000,
                                       .owner_grace_ms = a.room_owner_grace_seconds * 1000,
                                       .session_check_ms = a.room_session_check_seconds * 1000};
  auto room_hub = std::make_shared<rooms::RoomHub>(
      room_options,
      [] { return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::system_clock::now().time_since_epoch()).count(); },
      &metrics);
  const api::AuthServices room_auth{*db, db_mutex, *slow_db, slow_mutex, *work, failures};
  room_hub->on_ended([room_auth](const rooms::Ended& ended) { api::end_room_sessions(room_auth, ended); });
  // A channel outlives no session: one signed out (or expired) elsewhere closes with 4403 within the check.
  room_hub->on_session_check([room_auth](const rooms::LiveSession& live) { return api::room_session_alive(room_auth, live); });
  // Nor its child or its teacher: a room whose child was erased or whose owner was disabled closes at the check.
  room_hub->on_room_check([room_auth](const rooms::RoomInfo& room) { return api::room_may_continue(room_auth, room); });
  rooms::RoomTicker room_ticker(*room_hub);
  // Server-side pictures (docs/render.md) on a thread and EGL context of their own. A machine without EGL
  // still serves everything else: the picture routes answer 503 and reports say their pictures are off.
  // --no-render makes no service at all (the routes say so).
  std::unique_ptr<render::RenderService> renderer;
  if (a.no_render) {
    spdlog::warn("rendering off: --no-render");
  } else {
    renderer = std::make_unique<render::RenderService>(render::RenderService::Options{.max_pending = a.render_queue});
    if (!renderer->available()) spdlog::warn("{}", renderer->unavailable_reason());
  }
  const api::Services services{**maker,    cache,    metrics,  *work,          *db,         db_mutex, *slow_db,
                               slow_mutex, failures, room_hub, renderer.get(), frames.get()};
  api::add_routes(router, services);
  // Purges old audio and expired sign-ins now, before the first request, then hourly until shutdown.
  api::RetentionTimer retention(*db, db_mutex, a.audio_retention_days);

  a.viewer.message_bytes = a.limits.ws_message_bytes;
  a.viewer.max_lag = std::chrono::milliseconds(a.max_lag_ms);
  a.viewer.idle_timeout = std::chrono::seconds(std::max(1L, a.idle_timeout_ms / 1000));
  a.viewer.handshake_timeout = std::chrono::seconds(std::max(1L, a.handshake_timeout_ms / 1000));
  auto hub = std::make_shared<ws::StreamHub>(cache, metrics, a.viewer);

  http::ServerOptions options;
  options.host = listen->first;
  options.port = listen->second;
  options.threads = a.threads;
  options.web_dir = a.web;
  options.limits = a.limits;
  options.limits.request_timeout = std::chrono::milliseconds(a.request_timeout_ms);
  options.limits.idle_timeout = std::chrono::milliseconds(a.idle_timeout_ms);
  options.limits.handshake_timeout = std::chrono::milliseconds(a.handshake_timeout_ms);
  if (!a.tls_cert.empty()) options.tls = http::TlsFiles{a.tls_cert, a.tls_key};
  options.handle_signals = true;
  options.public_hosts = a.public_hosts;
  options.trusted_proxies = std::move(trusted_proxies);
  options.metrics_token = std::move(metrics_token);
  http::WebSocketHandlers websocket = ws::websocket_handlers(hub);
  // The frame stream is for signed-in users, like the clips it plays: the handshake's cookie is checked, and the
  // session it found is checked again as the rooms' channels are (below).
  websocket.admit_with = [room_auth](const http::HttpRequest& handshake) -> std::expected<std::any, http::ApiResponse> {
    http::ApiRequest request;
    request.cookie = std::string(handshake[boost::beast::http::field::cookie]);
    auto who = api::room_identity(room_auth, request);
    if (!who) return std::unexpected(std::move(who.error()));
    return std::any(ws::AdmittedSession{who->session_id, who->session_hash});
  };
  // A stream outlives no session: one signed out, revoked, expired or of a disabled user closes with 4403 within
  // the rooms' check interval, by the rooms' check.
  rooms::RoomTicker stream_sessions(
      [hub, room_auth] {
        hub->check_sessions([&room_auth](const ws::AdmittedSession& s) {
          return api::room_session_alive(room_auth, rooms::LiveSession{s.session_id, s.session_hash, false});
        });
      },
      std::chrono::milliseconds(room_options.session_check_ms));
  rooms::ChannelLimits channel;
  channel.idle_timeout = a.viewer.idle_timeout;
  channel.handshake_timeout = a.viewer.handshake_timeout;
  // The identity's lookup is the cookie check too (one lookup): 401 without a live session, before the upgrade.
  http::WebSocketHandlers room_channel =
      rooms::room_websocket_handlers(room_hub, metrics, channel, [room_auth](const http::HttpRequest& handshake) {
        http::ApiRequest request;
        request.cookie = std::string(handshake[boost::beast::http::field::cookie]);
        return api::room_identity(room_auth, request);
      });
  std::vector<http::WebSocketHandlers> endpoints;
  endpoints.push_back(std::move(websocket));
  endpoints.push_back(std::move(room_channel));
  http::Server server(options, router, metrics, std::move(endpoints));
  server.on_shutdown([hub, queue = work.get(), &stream_sessions] {
    stream_sessions.stop();
    queue->drop_pending();
    hub->close_all();
  });
  // Every room's members are told `closed` (shutdown) and get close 1001; the invites' sessions are revoked.
  server.on_shutdown([room_hub, &room_ticker] {
    room_ticker.stop();
    room_hub->close_all();
  });
  server.on_shutdown([&retention] { retention.stop(); });
  // A window of failed sign-ins that has ended is audited within a minute, even when no sign-in comes after it.
  rooms::RoomTicker failure_reports(
      [&] {
        std::lock_guard lock(db_mutex);
        api::append_failure_reports(*db, failures, api::now_s());
      },
      kFailureReportInterval);
  server.on_shutdown([&failure_reports] { failure_reports.stop(); });
  // Renders still queued at shutdown are answered unavailable rather than drawn for connections that are closing.
  if (renderer) server.on_shutdown([service = renderer.get()] { service->stop(); });
  if (auto ok = server.start(); !ok) return std::unexpected(CommandError{kExitFailure, ok.error()});
  const std::string host = listen->first.find(':') != std::string::npos ? "[" + listen->first + "]" : listen->first;
  out << fmt::format("fayin: listening on {}://{}:{}", options.tls ? "https" : "http", host, server.port()) << std::endl;
  server.run();
  work.reset();
  frames.reset();
  // The windows still open are audited with what they counted so far, and the failures still in the window are
  // kept for the next start.
  {
    std::lock_guard lock(db_mutex);
    api::append_failure_reports(*db, failures, api::now_s(), /*all=*/true);
    if (auto saved = auth::Accounts(*db).save_failures(failures, api::now_s()); !saved)
      spdlog::error("event=sign_in_failures_not_saved error=\"{}\"", saved.error().message);
  }
  // After the work queue (its jobs ask for pictures); its queued jobs are answered unavailable.
  renderer.reset();
  out << "fayin: stopped" << std::endl;
  return {};
}

}  // namespace

void add_serve_command(CLI::App& app, Action& action) {
  auto [cmd, args] = add_subcommand<ServeArgs>(
      app, action, "serve", "Run the therapy server: JSON API under /api/v1, the web client, the frame stream", run_serve);
  cmd->add_option("--listen", args->listen, "HOST:PORT to listen on (port 0: any free port, printed at start)")->capture_default_str();
  add_db_option(cmd, args->db);
  cmd->add_option("--web", args->web, "Directory of the web client's static files (missing: API only)")->capture_default_str();
  cmd->add_option("--threads", args->threads, "Network threads")->capture_default_str();
  cmd->add_option("--workers", args->workers, "Threads that synthesize clips")->capture_default_str();
  cmd->add_option("--tls-cert", args->tls_cert, "PEM certificate chain: serve HTTPS and wss:// only");
  cmd->add_option("--tls-key", args->tls_key, "PEM private key of --tls-cert");
  cmd->add_option("--public-host", args->public_hosts,
                  "A DNS name browsers reach this server by (repeatable); IP addresses and localhost always work, other "
                  "Host headers get 421 (DNS rebinding)");
  cmd->add_option("--trusted-proxy", args->trusted_proxies,
                  "IP address of a reverse proxy in front (repeatable): a request from it is from the last address of its "
                  "X-Forwarded-For (sign-in limits, audit log); other peers' X-Forwarded-For is ignored");
  cmd->add_option("--metrics-token-file", args->metrics_token_file,
                  "File whose first line is a token (16-256 printable characters): GET /metrics also answers "
                  "Authorization: Bearer TOKEN; without it /metrics answers loopback peers only");
  cmd->add_option("--clip-cache-mb", args->clip_cache_mb, "Memory bound of the clip cache, MiB")->capture_default_str();
  cmd->add_option("--audio-retention-days", args->audio_retention_days,
                  "Attempt audio stored longer ago is deleted, at start and hourly (records stay); 0-36500, 0 keeps it forever")
      ->capture_default_str();
  cmd->add_flag("--no-render", args->no_render, "Serve without server-side pictures (PNG routes answer 503; reports have none)");
  cmd->add_option(
         "--render-queue", args->render_queue,
         fmt::format("Pictures waiting for the render thread; more answer 503 render_busy (0-{}; 0 refuses every one)", kMaxRenderQueue))
      ->capture_default_str();
  cmd->add_option("--max-connections", args->limits.max_connections, "Connections open at once (HTTP + WebSocket); more get 503")
      ->capture_default_str();
  cmd->add_option("--max-header-bytes", args->limits.header_bytes, "Request line + headers; more get 431")->capture_default_str();
  cmd->add_option("--max-body-bytes", args->limits.body_bytes, "Request body; more get 413")->capture_default_str();
  cmd->add_option("--ws-max-message-bytes", args->limits.ws_message_bytes, "Largest WebSocket message a viewer may send")
      ->capture_default_str();
  cmd->add_option("--handshake-timeout-ms", args->handshake_timeout_ms, "Accept to first request byte (and TLS/WebSocket handshakes)")
      ->capture_default_str();
  cmd->add_option("--request-timeout-ms", args->request_timeout_ms, "First to last byte of a request (slowloris bound)")
      ->capture_default_str();
  cmd->add_option("--idle-timeout-ms", args->idle_timeout_ms, "Keep-alive and WebSocket idle time")->capture_default_str();
  cmd->add_option("--max-queued-frames", args->viewer.max_queued_frames, "Frames queued per viewer before deltas are dropped")
      ->capture_default_str();
  cmd->add_option("--max-lag-ms", args->max_lag_ms, "A viewer that lost every delta (or had a write pending) this long is closed")
      ->capture_default_str();
  cmd->add_option("--room-idle-minutes", args->room_idle_minutes,
                  "A tele-rehab room without a control or chat message this long closes (1-1440)")
      ->capture_default_str();
  // For tests: the idle time, the owner's grace and the session check in seconds (docs/rooms.md); not in --help.
  cmd->add_option("--room-idle-seconds", args->room_idle_seconds, "")->group("");
  cmd->add_option("--room-owner-grace-seconds", args->room_owner_grace_seconds, "")->group("");
  cmd->add_option("--room-session-check-seconds", args->room_session_check_seconds, "")->group("");
}

}  // namespace fayin::cli
