// Tele-rehab room load benchmark (docs/rooms.md): spawns `fayin serve` on loopback, opens R rooms of one teacher,
// and gives each V viewers that join with an invite of their own (a member holds at most 4 connections) and hold the room's live channel
// and a frame stream
// (/api/v1/stream). Every viewer follows the room state as docs/rooms.md says a page does: it estimates the
// server's clock from pongs (the offset of the round trip with the smallest delay) and, on each state, plays its
// stream from the frame the state gives at the estimated server time (then pauses when the state is paused).
// Each room's owner plays a clip at speed 0.25 (loop) and changes the state a few times (pause, seek, play).
//
// Printed: the sync spread (per room, every 50 ms while playing, max - min of the latest frame index across its
// viewers, circular on the looping clip): p50, p99, max and the fraction within 1 frame; the state-change
// propagation latency (the owner's control sent -> each viewer's state received); frames/s delivered; server CPU
// (% of one core) and RSS; the client's own CPU. Client and server share the machine. Standalone; prints figures.
//
//   fayin_room_bench [--fayin PATH] [--rooms 100] [--viewers 5] [--seconds 20] [--threads 2] [--server-threads 2]
#include <fmt/format.h>
#include <boost/asio/connect.hpp>
#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/strand.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <stdlib.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "bench_client.hpp"
#include "rooms/room_state.hpp"

namespace {

using namespace fayin::bench;  // Server, http, Socket, sample_process (bench_client.hpp)
using Clock = std::chrono::steady_clock;

#ifndef FAYIN_BINARY
#define FAYIN_BINARY "fayin"
#endif

constexpr std::size_t kMaxRooms = 500;
constexpr std::size_t kMaxViewers = 20;
constexpr double kMaxSeconds = 120;
constexpr auto kSampleInterval = std::chrono::milliseconds(50);
constexpr int kPings = 8;  // per viewer, before it follows: the clock offset's estimate
constexpr double kSpeed = 0.25;
constexpr std::size_t kMaxConnectsInFlight = 64;

double ms_between(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }
double unix_ms_exact() { return std::chrono::duration<double, std::milli>(std::chrono::system_clock::now().time_since_epoch()).count(); }

struct Options {
  std::string fayin = FAYIN_BINARY;
  std::size_t rooms = 100;
  std::size_t viewers = 5;
  double seconds = 20;
  int threads = 2;
  int server_threads = 2;
  std::string text = "zhi1 shi4";
};

[[noreturn]] void usage(const std::string& error) {
  fmt::print(stderr,
             "fayin_room_bench: {}\nusage: fayin_room_bench [--fayin PATH] [--rooms R] [--viewers V] [--seconds T] [--threads N]\n"
             "                        [--server-threads N]   (R <= {}, V <= {}, T <= {} s)\n",
             error, kMaxRooms, kMaxViewers, kMaxSeconds);
  std::exit(2);
}

Options parse_options(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "-h" || arg == "--help") {
      fmt::print("usage: fayin_room_bench [--fayin PATH] [--rooms 100] [--viewers 5] [--seconds 20] [--threads 2] [--server-threads 2]\n");
      std::exit(0);
    }
    if (i + 1 >= argc) usage(arg + " needs a value");
    const std::string value = argv[++i];
    const auto whole = [&](std::size_t lo, std::size_t hi) { return whole_option(arg, value, lo, hi, usage); };
    if (arg == "--fayin")
      o.fayin = value;
    else if (arg == "--rooms")
      o.rooms = whole(1, kMaxRooms);
    else if (arg == "--viewers")
      o.viewers = whole(1, kMaxViewers);
    else if (arg == "--threads")
      o.threads = static_cast<int>(whole(1, 64));
    else if (arg == "--server-threads")
      o.server_threads = static_cast<int>(whole(1, 64));
    else if (arg == "--seconds") {
      o.seconds = number_option(arg, value, usage);
      if (!(o.seconds >= 5 && o.seconds <= kMaxSeconds)) usage(fmt::format("--seconds must be in [5, {}]", kMaxSeconds));
    } else
      usage("unknown option " + arg);
  }
  return o;
}

// ---------------------------------------------------------------------------------------------- rooms

struct Clip {
  std::string id;
  std::int64_t frames = 0;
  double fps = 0;
};

// The state's frame at server time t: the server's own formula (rooms::frame_at, docs/rooms.md) on the fields of
// the STATE message that it reads.
std::int64_t frame_at(const json& s, double t_ms) {
  fayin::rooms::RoomState state;
  state.playing = s["playing"].get<bool>();
  state.frame = s["frame"].get<std::int64_t>();
  state.anchor_ms = s["anchor_ms"].get<std::int64_t>();
  state.speed = s["speed"].get<double>();
  state.loop = s["loop"].get<bool>();
  for (const json& c : s["clips"])
    state.clips.push_back({c["id"].get<std::string>(), "", c["frames"].get<std::int64_t>(), c["fps"].get<double>()});
  return fayin::rooms::frame_at(state, static_cast<std::int64_t>(std::floor(t_ms)));
}

struct Receipt {
  std::uint64_t seq = 0;
  Clock::time_point at;
};

struct Viewer {
  std::size_t room = 0;
  std::shared_ptr<Socket> live, stream;
  // On the live socket's strand:
  int pings_answered = 0;
  double best_rtt = 1e18, offset_ms = 0;  // server_ms - client ms, from the fastest round trip
  std::optional<json> pending_state;      // a state that came before the clock was estimated
  std::vector<Receipt> receipts;
  // Written on the stream's strand, read by the sampler:
  std::atomic<std::int64_t> latest_frame{-1};
  std::atomic<std::uint64_t> frames{0};
};

struct Room {
  std::int64_t id = 0;
  std::shared_ptr<Socket> owner;
  std::mutex mutex;
  std::map<std::uint64_t, Clock::time_point> sent;  // seq -> when the owner sent the control that made it
  bool playing = false;
  Clock::time_point changed;
  std::uint64_t seq = 0;
  std::atomic<std::size_t> errors{0};  // `error` replies to the owner's controls
};

void follow(Viewer& v, const json& state, const Clip& clip) {
  const double server_now = unix_ms_exact() + v.offset_ms;
  const std::int64_t frame = frame_at(state, server_now);
  v.stream->send(json{{"type", "play"}, {"clip", clip.id}, {"frame", frame}, {"speed", state["speed"]}, {"loop", state["loop"]}}.dump());
  if (!state["playing"].get<bool>()) v.stream->send(R"({"type":"pause"})");
}

struct Summary {
  double p50 = 0, p99 = 0, max = 0;
  std::size_t n = 0;
};

Summary summarize(std::vector<double> v) {
  Summary s;
  s.n = v.size();
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  // Nearest rank: the smallest value with at least q of the samples at or below it, v[ceil(q n) - 1].
  const auto at = [&](double q) {
    const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())));
    return v[std::clamp<std::size_t>(rank, 1, v.size()) - 1];
  };
  s.p50 = at(0.5);
  s.p99 = at(0.99);
  s.max = v.back();
  return s;
}

// max - min of frame indices on a loop of n frames: n minus the largest gap between neighbours, around the circle.
std::int64_t circular_spread(std::vector<std::int64_t> f, std::int64_t n) {
  std::sort(f.begin(), f.end());
  std::int64_t gap = f.front() + n - f.back();
  for (std::size_t i = 1; i < f.size(); ++i) gap = std::max(gap, f[i] - f[i - 1]);
  return n - gap;
}

bool wait_for(const std::function<bool()>& done, std::chrono::seconds timeout) {
  const auto end = Clock::now() + timeout;
  while (!done()) {
    if (Clock::now() > end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

int run(const Options& o) {
  std::signal(SIGPIPE, SIG_IGN);
  raise_nofile();
  fmt::print("fayin_room_bench: {} rooms x {} viewers, {} s, clip \"{}\" at speed {}; client threads {}, server threads {}; {} cores\n",
             o.rooms, o.viewers, o.seconds, o.text, kSpeed, o.threads, o.server_threads, sysconf(_SC_NPROCESSORS_ONLN));
  std::fflush(stdout);
  Server server(o.fayin, "fayin_room_bench", {"--threads", std::to_string(o.server_threads)});
  const unsigned short port = server.port();
  const tcp::endpoint ep(net::ip::make_address_v4("127.0.0.1"), port);

  // A teacher, R children, R rooms, V invites and joins each (a member and a child session per viewer).
  constexpr std::string_view kPassword = "fayin room bench password";
  add_user(o.fayin, server.db(), "teacher", "bench", kPassword);
  const std::string teacher =
      expect(http(port, bhttp::verb::post, "/api/v1/session", {{"name", "bench"}, {"password", kPassword}}, ""), 201, "sign-in").cookie;
  const json clip_json = http(port, bhttp::verb::post, "/api/v1/clips", {{"text", o.text}, {"fps", 60}}, teacher).body;
  const Clip clip{clip_json["id"].get<std::string>(), clip_json["frame_count"].get<std::int64_t>(), clip_json["fps"].get<double>()};
  fmt::print("clip {}: {} frames at {} fps ({:.1f} s at speed {})\n", clip.id, clip.frames, clip.fps,
             static_cast<double>(clip.frames) / clip.fps / kSpeed, kSpeed);
  std::fflush(stdout);

  // Before the rooms and viewers: their sockets must be destroyed before the io_context they belong to.
  net::io_context ioc(o.threads);
  std::vector<std::unique_ptr<Room>> rooms;
  std::vector<std::unique_ptr<Viewer>> viewers;
  std::vector<std::vector<std::string>> cookies(o.rooms);
  for (std::size_t r = 0; r < o.rooms; ++r) {
    const json child = expect(http(port, bhttp::verb::post, "/api/v1/children",
                                   {{"pseudonym", fmt::format("bench-{}", r)},
                                    {"birth_year", 2018},
                                    {"hearing", "none"},
                                    {"consent", {{"given_by", "parent"}, {"date", "2024-01-01"}}}},
                                   teacher),
                              201, "child")
                           .body;
    auto room = std::make_unique<Room>();
    room->id = expect(http(port, bhttp::verb::post, "/api/v1/rooms", {{"child", child["child"]["id"]}}, teacher), 201, "room")
                   .body["room"]["id"]
                   .get<std::int64_t>();
    const auto new_token = [&] {
      return expect(http(port, bhttp::verb::post, fmt::format("/api/v1/rooms/{}/invites", room->id), {{"as", "parent"}}, teacher), 201,
                    "invite")
          .body["token"]
          .get<std::string>();
    };
    // Every join counts against its address (docs/rooms.md): each room's family joins from a loopback address
    // of its own, as families do from their own homes.
    const std::string from = fmt::format("127.1.{}.{}", r / 250, r % 250 + 1);
    for (std::size_t v = 0; v < o.viewers; ++v)
      cookies[r].push_back(
          expect(http(port, bhttp::verb::post, "/api/v1/rooms/join", {{"token", new_token()}}, "", from), 200, "join").cookie);
    rooms.push_back(std::move(room));
  }

  auto guard = net::make_work_guard(ioc);
  std::vector<std::thread> threads;
  for (int i = 0; i < o.threads; ++i) threads.emplace_back([&ioc] { ioc.run(); });

  std::atomic<std::size_t> opened{0}, failed{0};
  const auto on_open = [&](bool ok) { (ok ? opened : failed).fetch_add(1); };
  const auto throttle = [&](std::size_t started) {
    while (started - opened.load() - failed.load() >= kMaxConnectsInFlight) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  };
  std::size_t started = 0;
  // Owners first: a room whose owner is away for 20 s closes.
  for (auto& room : rooms) {
    Room* rp = room.get();
    room->owner = std::make_shared<Socket>(ioc, [rp](bool binary, const std::string& data) {
      if (binary) return;
      const json m = json::parse(data, nullptr, false);
      if (!m.is_object()) return;
      if (m["type"] == "error") rp->errors.fetch_add(1, std::memory_order_relaxed);  // a control the server refused
      if (m["type"] != "state") return;
      std::lock_guard lock(rp->mutex);
      rp->playing = m["state"]["playing"].get<bool>();
      rp->seq = m["state"]["seq"].get<std::uint64_t>();
      rp->changed = Clock::now();
    });
    throttle(started++);
    room->owner->start(ep, fmt::format("/api/v1/rooms/live?room={}", room->id), teacher, on_open);
  }
  for (std::size_t r = 0; r < o.rooms; ++r)
    for (std::size_t i = 0; i < o.viewers; ++i) {
      auto v = std::make_unique<Viewer>();
      Viewer* vp = v.get();
      v->room = r;
      v->stream = std::make_shared<Socket>(ioc, [vp](bool binary, const std::string& data) {
        if (!binary || data.size() < 32) return;
        const auto* p = reinterpret_cast<const unsigned char*>(data.data());
        const std::uint32_t index = p[16] | p[17] << 8 | p[18] << 16 | static_cast<std::uint32_t>(p[19]) << 24;
        vp->latest_frame.store(index, std::memory_order_relaxed);
        vp->frames.fetch_add(1, std::memory_order_relaxed);
      });
      v->live = std::make_shared<Socket>(ioc, [vp, &clip](bool binary, const std::string& data) {
        if (binary) return;
        const json m = json::parse(data, nullptr, false);
        if (!m.is_object()) return;
        const double now = unix_ms_exact();
        // Pings one after another, each once the previous pong came (as the page's ClockSync does): a burst
        // would queue behind itself and measure the queue, not the path.
        if (m["type"] == "welcome") {
          vp->live->send(json{{"type", "ping"}, {"t", now}}.dump());
          vp->pending_state = m["state"];
        } else if (m["type"] == "pong") {
          const double rtt = now - m["t"].get<double>();
          if (rtt < vp->best_rtt) {
            vp->best_rtt = rtt;
            vp->offset_ms = m["server_ms"].get<double>() - (m["t"].get<double>() + now) / 2;
          }
          if (vp->pings_answered + 1 < kPings) vp->live->send(json{{"type", "ping"}, {"t", unix_ms_exact()}}.dump());
          if (++vp->pings_answered == kPings && vp->pending_state && !(*vp->pending_state)["clips"].empty())
            follow(*vp, *vp->pending_state, clip);
        } else if (m["type"] == "state") {
          vp->receipts.push_back({m["state"]["seq"].get<std::uint64_t>(), Clock::now()});
          if (vp->pings_answered < kPings)
            vp->pending_state = m["state"];
          else
            follow(*vp, m["state"], clip);
        }
      });
      throttle(started++);
      v->stream->start(ep, "/api/v1/stream", cookies[r][i], on_open);
      throttle(started++);
      v->live->start(ep, fmt::format("/api/v1/rooms/live?room={}", rooms[r]->id), cookies[r][i], on_open);
      viewers.push_back(std::move(v));
    }
  const std::size_t sockets = o.rooms * (1 + 2 * o.viewers);
  wait_for([&] { return opened.load() + failed.load() >= sockets; }, std::chrono::seconds(120));
  fmt::print("{} of {} WebSockets open ({} failed)\n", opened.load(), sockets, failed.load());
  std::fflush(stdout);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // the pings of the last viewers

  // The owners' script: load, play at 0.25 with loop; then every 4 s: pause at +1.5, seek at +2, play at +2.5.
  const auto control = [&](Room& room, json c) {
    c["type"] = "control";
    std::lock_guard lock(room.mutex);
    room.sent[room.sent.size() + 1] = Clock::now();  // each control makes the next seq (the script sends no bad ones)
    room.owner->send(c.dump());
  };
  for (auto& room : rooms) {
    control(*room, {{"action", "load"}, {"clips", {{{"id", clip.id}, {"text", o.text}, {"frames", clip.frames}, {"fps", clip.fps}}}}});
    control(*room, {{"action", "play"}, {"speed", kSpeed}, {"loop", true}});
  }
  const ProcSample p0 = sample_process(server.pid());
  const double c0 = self_cpu_s();
  std::uint64_t frames0 = 0;
  for (auto& v : viewers) frames0 += v->frames.load();
  const auto t0 = Clock::now();
  std::vector<double> spread_playing, spread_steady;
  std::size_t within_one = 0, steady_within_one = 0;
  int phase = 0;  // 0 playing, 1 paused, 2 seeked (paused), 3 playing again
  auto next_change = t0 + std::chrono::milliseconds(1500);
  std::size_t cycle = 0;
  for (auto tick = t0; Clock::now() - t0 < std::chrono::duration<double>(o.seconds); tick += kSampleInterval) {
    std::this_thread::sleep_until(tick);
    const auto now = Clock::now();
    if (now >= next_change) {
      for (auto& room : rooms) {
        if (phase == 0)
          control(*room, {{"action", "pause"}});
        else if (phase == 1)
          control(*room, {{"action", "seek"}, {"frame", static_cast<std::int64_t>((cycle * 13 + 7) % clip.frames)}});
        else
          control(*room, {{"action", "play"}});
      }
      phase = (phase + 1) % 3;
      if (phase == 0) ++cycle;
      next_change += std::chrono::milliseconds(phase == 0 ? 2500 : 500);
    }
    for (std::size_t r = 0; r < rooms.size(); ++r) {
      bool playing = false;
      Clock::time_point changed;
      {
        std::lock_guard lock(rooms[r]->mutex);
        playing = rooms[r]->playing;
        changed = rooms[r]->changed;
      }
      if (!playing) continue;
      std::vector<std::int64_t> frames;
      for (std::size_t i = 0; i < o.viewers; ++i)
        frames.push_back(viewers[r * o.viewers + i]->latest_frame.load(std::memory_order_relaxed));
      if (std::any_of(frames.begin(), frames.end(), [](std::int64_t f) { return f < 0; })) continue;
      const auto spread = static_cast<double>(circular_spread(frames, clip.frames));
      spread_playing.push_back(spread);
      within_one += spread <= 1 ? 1 : 0;
      // Steady: 300 ms after the owner saw the change, every follower has had time to act on it.
      if (ms_between(changed, now) >= 300) {
        spread_steady.push_back(spread);
        steady_within_one += spread <= 1 ? 1 : 0;
      }
    }
  }
  const double window_s = ms_between(t0, Clock::now()) / 1000.0;
  const ProcSample p1 = sample_process(server.pid());
  const double c1 = self_cpu_s();
  std::uint64_t frames1 = 0;
  for (auto& v : viewers) frames1 += v->frames.load();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // the last states arrive

  for (auto& room : rooms) room->owner->send(R"({"type":"leave"})");
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  for (auto& v : viewers) {
    v->stream->close();
    v->live->close();
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  guard.reset();
  ioc.stop();
  for (auto& t : threads) t.join();

  std::vector<double> latency;
  std::size_t missing = 0;
  for (auto& v : viewers) {
    Room& room = *rooms[v->room];
    for (const Receipt& r : v->receipts)
      if (auto it = room.sent.find(r.seq); it != room.sent.end()) latency.push_back(ms_between(it->second, r.at));
    for (const auto& [seq, when] : room.sent)
      missing += std::none_of(v->receipts.begin(), v->receipts.end(), [seq = seq](const Receipt& r) { return r.seq == seq; }) ? 1 : 0;
  }
  const Summary s = summarize(spread_playing), st = summarize(spread_steady), l = summarize(latency);
  const auto pct = [](std::size_t a, std::size_t n) { return n ? 100.0 * static_cast<double>(a) / static_cast<double>(n) : 0.0; };
  fmt::print("\nR = {} rooms x V = {} viewers, {:.1f} s window, speed {}, owner: pause/seek/play every 4 s\n", o.rooms, o.viewers, window_s,
             kSpeed);
  fmt::print("  sync spread, frames (max - min across a room's viewers, 50 ms samples while playing)\n");
  fmt::print("    all samples        p50 {:.0f}  p99 {:.0f}  max {:.0f}   within 1 frame {:.2f}%   (n={})\n", s.p50, s.p99, s.max,
             pct(within_one, s.n), s.n);
  fmt::print("    >= 300 ms after a change  p50 {:.0f}  p99 {:.0f}  max {:.0f}   within 1 frame {:.2f}%   (n={})\n", st.p50, st.p99, st.max,
             pct(steady_within_one, st.n), st.n);
  std::size_t control_errors = 0;
  for (auto& room : rooms) control_errors += room->errors.load();
  fmt::print("  control errors (the owners' controls the server refused)  {}\n", control_errors);
  fmt::print("  state propagation ms (control sent -> state received)  p50 {:.2f}  p99 {:.2f}  max {:.2f}   (n={}, not received {})\n",
             l.p50, l.p99, l.max, l.n, missing);
  fmt::print("  frames delivered /s (all viewers)   {:.0f}   ({:.1f} per viewer; the clip at speed {} is {:.0f} fps)\n",
             static_cast<double>(frames1 - frames0) / window_s,
             static_cast<double>(frames1 - frames0) / window_s / static_cast<double>(viewers.size()), kSpeed, clip.fps * kSpeed);
  fmt::print("  server CPU (% of one core)  {:.1f}    RSS MB now / peak  {:.1f} / {:.1f}\n", 100.0 * (p1.cpu_s - p0.cpu_s) / window_s,
             p1.rss_mb, p1.hwm_mb);
  fmt::print("  bench client CPU (% of one core)  {:.1f}\n", 100.0 * (c1 - c0) / window_s);
  const int status = server.stop();
  fmt::print("server exited with status {}\n", status);
  return status == 0 && failed.load() == 0 && control_errors == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(parse_options(argc, argv));
  } catch (const std::exception& e) {
    fmt::print(stderr, "fayin_room_bench: {}\n", e.what());
    return 1;
  }
}
