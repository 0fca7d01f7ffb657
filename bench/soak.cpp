// Soak (issue 9, docs/reliability.md): spawns `fayin serve` on loopback with a fresh store and, for a bounded time,
// runs at once V WebSocket viewers looping clips (each hangs up after 5-30 s and comes back, so sessions open and
// close all along), L staff signing in and out, and W teachers writing error records (audio on every fifth,
// deleting one of every ten again and the oldest beyond --records-kept, listing the child's records every 25th). Every second it samples
// the server's RSS (VmRSS, and its parts RssAnon, RssFile, RssShmem), open descriptors (/proc/PID/fd) and CPU; every 10 s it prints a row;
// at the end a verdict:
//
//   - growth after warm-up: the first third of the run is warm-up; the median of the last third against the
//     median of the second third, within kRssGrowthTolerance (RSS) and kFdGrowthTolerance (descriptors). Medians,
//     not means: each sign-in hashes its password with argon2id, which takes 64 MiB for a few hundred ms, and a
//     sample that falls in one would move a mean by chance (the means are printed beside them);
//   - errors: non-2xx answers, failed connections, WebSocket handshakes refused, viewers the server dropped (closed
//     without being asked), `error` messages on the stream; all must be 0, and the server must exit 0 on SIGTERM.
//
// Writes a CSV of the samples and an SVG plot of RSS and descriptors over time. Exit status 0 when the verdict
// passes. Client and server share the machine. Timing is printed, never judged.
//
//   fayin_soak [--fayin PATH] [--seconds 300] [--viewers 50] [--logins 2] [--writers 2] [--records-kept 200]
//              [--threads 2] [--server-threads 2] [--csv fayin_soak.csv] [--svg fayin_soak.svg] [--ignore-rss]
//
// --records-kept bounds each child's records, so the run is a steady state: a child's list was read whole (and each
// record read audited), so with no bound every list read cost more memory than the last and RSS rose with the
// list, not with time (docs/reliability.md, Soak). The list is paged now (its first 50 read), but the store still
// grows with every record kept. 0 keeps them all, as the soak did before.
#include <fmt/format.h>
#include <boost/asio/executor_work_guard.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <memory>
#include <mutex>
#include <numeric>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "bench_client.hpp"
#include "support/test_bytes.hpp"  // the WAV a writer uploads

namespace {

using namespace fayin::bench;  // Server, http, Socket, sample_process, open_fds (bench_client.hpp)
using Clock = std::chrono::steady_clock;

#ifndef FAYIN_BINARY
#define FAYIN_BINARY "fayin"
#endif

constexpr double kMaxSeconds = 24 * 3600;
constexpr std::size_t kMaxViewers = 1000;
constexpr std::size_t kMaxWorkers = 32;
constexpr std::size_t kMaxRecordsKept = 1'000'000;
constexpr double kRssGrowthTolerance = 0.10;    // the last third's median RSS at most 10 % over the second third's
constexpr double kFdGrowthTolerance = 5;        // and its median descriptor count at most 5 over it
constexpr int kHoldMin_s = 5, kHoldMax_s = 30;  // a viewer's connection, before it hangs up and comes back
constexpr auto kWritePause = std::chrono::milliseconds(50);
constexpr auto kLoginPause = std::chrono::milliseconds(250);
constexpr auto kSampleInterval = std::chrono::seconds(1);
constexpr int kRowEvery = 10;  // samples per printed row
constexpr std::size_t kKeptErrors = 10;
const std::vector<std::string> kTexts = {"zhi1 shi4", "chi1 fan4", "lao3 shi1", "ni3 hao3"};

struct Options {
  std::string fayin = FAYIN_BINARY;
  double seconds = 300;
  std::size_t viewers = 50, logins = 2, writers = 2;
  std::size_t records_kept = 200;  // per child; 0: no bound
  int threads = 2, server_threads = 2;
  std::string csv = "fayin_soak.csv", svg = "fayin_soak.svg";
  bool judge_rss = true;  // --ignore-rss: a short run, whose RSS is still warming up, judges descriptors and errors only
};

[[noreturn]] void usage(const std::string& error) {
  fmt::print(
      stderr,
      "fayin_soak: {}\nusage: fayin_soak [--fayin PATH] [--seconds 300] [--viewers 50] [--logins 2] [--writers 2] [--records-kept 200]\n"
      "                  [--threads 2] [--server-threads 2] [--csv fayin_soak.csv] [--svg fayin_soak.svg] [--ignore-rss]\n"
      "  10 <= seconds <= {}, viewers <= {}, logins and writers <= {}, records kept <= {} (0: all)\n",
      error, kMaxSeconds, kMaxViewers, kMaxWorkers, kMaxRecordsKept);
  std::exit(2);
}

Options parse_options(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "-h" || arg == "--help") usage("the options");
    if (arg == "--ignore-rss") {
      o.judge_rss = false;
      continue;
    }
    if (i + 1 >= argc) usage(arg + " needs a value");
    const std::string value = argv[++i];
    const auto whole = [&](std::size_t lo, std::size_t hi) { return whole_option(arg, value, lo, hi, usage); };
    if (arg == "--fayin")
      o.fayin = value;
    else if (arg == "--seconds") {
      o.seconds = number_option(arg, value, usage);
      if (!(o.seconds >= 10 && o.seconds <= kMaxSeconds)) usage(fmt::format("--seconds must be in [10, {}]", kMaxSeconds));
    } else if (arg == "--viewers")
      o.viewers = whole(0, kMaxViewers);
    else if (arg == "--logins")
      o.logins = whole(0, kMaxWorkers);
    else if (arg == "--writers")
      o.writers = whole(0, kMaxWorkers);
    else if (arg == "--records-kept")
      o.records_kept = whole(0, kMaxRecordsKept);
    else if (arg == "--threads")
      o.threads = static_cast<int>(whole(1, 64));
    else if (arg == "--server-threads")
      o.server_threads = static_cast<int>(whole(1, 64));
    else if (arg == "--csv")
      o.csv = value;
    else if (arg == "--svg")
      o.svg = value;
    else
      usage("unknown option " + arg);
  }
  return o;
}

// ---------------------------------------------------------------------------------------------- counters

struct Counters {
  std::atomic<std::uint64_t> writes{0}, logins{0}, frames{0}, viewer_sessions{0};
  std::atomic<std::uint64_t> non_2xx{0}, http_failed{0}, ws_refused{0}, ws_dropped{0}, ws_error_messages{0};
  std::atomic<int> viewers_open{0};
  std::mutex mutex;
  std::vector<std::string> first_errors;  // the first kKeptErrors, for the report

  void error(std::atomic<std::uint64_t>& kind, std::string what) {
    kind.fetch_add(1);
    std::lock_guard lock(mutex);
    if (first_errors.size() < kKeptErrors) first_errors.push_back(std::move(what));
  }
  std::uint64_t errors() const { return non_2xx + http_failed + ws_refused + ws_dropped + ws_error_messages; }
};

// A request whose answer must be status; an error counted otherwise. The answer, or nullopt.
std::optional<Answer> call(Counters& c, unsigned short port, bhttp::verb verb, const std::string& target, const json& body,
                           const std::string& cookie, unsigned status, const std::string& raw = "", const std::string& type = "") {
  try {
    Answer a = http(port, verb, target, body, cookie, "", raw, type);
    if (a.status != status) {
      c.error(c.non_2xx, fmt::format("{} {}: {} (expected {}) {}", std::string(bhttp::to_string(verb)), target, a.status, status,
                                     a.body.dump().substr(0, 200)));
      return std::nullopt;
    }
    return a;
  } catch (const std::exception& e) {
    c.error(c.http_failed, fmt::format("{} {}: {}", std::string(bhttp::to_string(verb)), target, e.what()));
    return std::nullopt;
  }
}

// ---------------------------------------------------------------------------------------------- the workers

// A teacher writing one child's records until stop; beyond kept (0: no bound), the oldest is deleted.
void writer(unsigned short port, const std::string& cookie, std::int64_t child, std::size_t kept, const std::atomic<bool>& stop,
            Counters& c) {
  const std::string base = fmt::format("/api/v1/children/{}/records", child);
  const std::string audio = fayin::testing::pcm16_wav(4000);  // 8 kB
  std::vector<std::int64_t> made;
  for (std::uint64_t i = 0; !stop.load(); ++i) {
    const auto r = call(c, port, bhttp::verb::post, base,
                        {{"target", "zhi1"}, {"produced", i % 3 ? "zi1" : "zhi1"}, {"date", "2024-03-04"}, {"note", "soak"}}, cookie, 201);
    if (r && r->body.contains("record")) {
      made.push_back(r->body["record"]["id"].get<std::int64_t>());
      c.writes.fetch_add(1);
      if (i % 5 == 4 &&
          call(c, port, bhttp::verb::put, fmt::format("{}/{}/audio", base, made.back()), nullptr, cookie, 200, audio, "audio/wav"))
        c.writes.fetch_add(1);
    }
    if (i % 10 == 9 && made.size() > 10 &&
        call(c, port, bhttp::verb::delete_, fmt::format("{}/{}", base, made[made.size() - 10]), nullptr, cookie, 204)) {
      made.erase(made.end() - 10);
      c.writes.fetch_add(1);
    }
    if (kept > 0 && made.size() > kept &&
        call(c, port, bhttp::verb::delete_, fmt::format("{}/{}", base, made.front()), nullptr, cookie, 204)) {
      made.erase(made.begin());
      c.writes.fetch_add(1);
    }
    if (i % 25 == 24) call(c, port, bhttp::verb::get, base, nullptr, cookie, 200);
    std::this_thread::sleep_for(kWritePause);
  }
}

// A staff user signing in, looking at its session and signing out, until stop.
void login_loop(unsigned short port, const std::string& name, const std::string& password, const std::atomic<bool>& stop, Counters& c) {
  while (!stop.load()) {
    const auto in = call(c, port, bhttp::verb::post, "/api/v1/session", {{"name", name}, {"password", password}}, "", 201);
    if (in && !in->cookie.empty()) {
      call(c, port, bhttp::verb::get, "/api/v1/session", nullptr, in->cookie, 200);
      if (call(c, port, bhttp::verb::delete_, "/api/v1/session", nullptr, in->cookie, 204)) c.logins.fetch_add(1);
    }
    std::this_thread::sleep_for(kLoginPause);
  }
}

struct Clip {
  std::string id;
};

// One viewer slot: a stream socket at a time, hung up after its hold and opened again by the manager.
struct Viewer {
  std::shared_ptr<Socket> socket;
  Clock::time_point hang_up_at;
  std::atomic<bool> done{true};  // no socket, or its close has completed: the manager may open the next
  bool hung_up = false;
};

void open_viewer(Viewer& v, net::io_context& ioc, const tcp::endpoint& ep, const std::string& cookie, const Clip& clip, std::mt19937& rng,
                 Counters& c) {
  v.done = false;
  v.hung_up = false;
  v.hang_up_at = Clock::now() + std::chrono::seconds(std::uniform_int_distribution<int>(kHoldMin_s, kHoldMax_s)(rng));
  Viewer* vp = &v;
  Counters* cp = &c;
  auto socket = std::make_shared<Socket>(
      ioc,
      [cp](bool binary, const std::string& data) {
        if (binary) {
          cp->frames.fetch_add(1, std::memory_order_relaxed);
          return;
        }
        const json m = json::parse(data, nullptr, false);
        if (m.is_object() && m.value("type", "") == "error")
          cp->error(cp->ws_error_messages, "stream error message: " + data.substr(0, 200));
      },
      [vp, cp](beast::error_code ec) {
        cp->viewers_open.fetch_sub(1);
        // Closed as asked: the close began here and the server answered it (the pending read then ends with
        // `closed`, or `operation_aborted` when the close handshake completed first).
        const bool asked = vp->socket->closing() && (ec == websocket::error::closed || ec == net::error::operation_aborted);
        if (!asked)
          cp->error(cp->ws_dropped,
                    fmt::format("viewer dropped: {} (close code {}, '{}')", ec.message(), static_cast<int>(vp->socket->reason().code),
                                std::string(vp->socket->reason().reason.data(), vp->socket->reason().reason.size())));
        vp->done = true;
      });
  v.socket = socket;
  const std::string play = json{{"type", "play"}, {"clip", clip.id}, {"speed", 1}, {"loop", true}}.dump();
  socket->start(ep, "/api/v1/stream", cookie, [vp, cp, socket, play](bool ok) {
    if (!ok) {
      cp->error(cp->ws_refused, "viewer: WebSocket connect or handshake failed");
      vp->done = true;
      return;
    }
    cp->viewers_open.fetch_add(1);
    cp->viewer_sessions.fetch_add(1);
    socket->send(play);
  });
}

// ---------------------------------------------------------------------------------------------- samples

struct Sample {
  double t_s = 0, rss_mb = 0, anon_mb = 0, file_mb = 0, shmem_mb = 0, cpu_pct = 0;
  int fds = 0, threads = 0, viewers_open = 0;
  std::uint64_t frames = 0, writes = 0, logins = 0, errors = 0;
};

int threads_of(pid_t pid) {
  std::ifstream status(fmt::format("/proc/{}/status", pid));
  for (std::string line; std::getline(status, line);)
    if (line.starts_with("Threads:")) return std::stoi(line.substr(8));
  return -1;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}
double mean(const std::vector<double>& v) {
  return v.empty() ? 0 : std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

// The sum of a Prometheus metric's samples in /metrics text; -1 when absent.
double metric(const std::string& text, const std::string& name) {
  double sum = -1;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (!line.starts_with(name) || line.size() <= name.size() || (line[name.size()] != ' ' && line[name.size()] != '{')) continue;
    sum = std::max(sum, 0.0) + std::stod(line.substr(line.rfind(' ') + 1));
  }
  return sum;
}

std::string metrics_text(unsigned short port) {
  try {
    net::io_context io;
    beast::tcp_stream stream(io);
    stream.expires_after(std::chrono::seconds(30));
    stream.connect(tcp::endpoint(net::ip::make_address("127.0.0.1"), port));
    bhttp::request<bhttp::string_body> req{bhttp::verb::get, "/metrics", 11};
    req.set(bhttp::field::host, "127.0.0.1");
    bhttp::write(stream, req);
    beast::flat_buffer buffer;
    bhttp::response<bhttp::string_body> res;
    bhttp::read(stream, buffer, res);
    return res.body();
  } catch (const std::exception&) { return ""; }
}

void write_csv(const std::string& path, const std::vector<Sample>& samples) {
  std::ofstream out(path);
  out << "t_s,rss_mb,rss_anon_mb,rss_file_mb,rss_shmem_mb,fds,threads,cpu_pct,viewers_open,frames,writes,logins,errors\n";
  for (const Sample& s : samples)
    out << fmt::format("{:.1f},{:.2f},{:.2f},{:.2f},{:.2f},{},{},{:.1f},{},{},{},{},{}\n", s.t_s, s.rss_mb, s.anon_mb, s.file_mb,
                       s.shmem_mb, s.fds, s.threads, s.cpu_pct, s.viewers_open, s.frames, s.writes, s.logins, s.errors);
}

// Two panels, RSS (MB) and its parts above descriptors, against time; the thirds of the run marked.
struct Series {
  const char* label;
  const char* colour;
  double (*value)(const Sample&);
};

void write_svg(const std::string& path, const std::vector<Sample>& samples, const std::string& title) {
  constexpr double kW = 900, kPanelH = 220, kLeft = 70, kRight = 20, kTop = 40, kGap = 50;
  std::ofstream out(path);
  const double t_max = samples.empty() ? 1 : std::max(1.0, samples.back().t_s);
  out << fmt::format(
      R"(<svg xmlns="http://www.w3.org/2000/svg" width="{0}" height="{1}" viewBox="0 0 {0} {1}" font-family="sans-serif" font-size="12">)"
      "\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n<text x=\"{2}\" y=\"22\" font-size=\"14\">{3}</text>\n",
      kW, kTop + 2 * kPanelH + kGap + 40, kLeft, title);
  const auto panel = [&](double top, const std::vector<Series>& series) {
    double lo = 1e300, hi = -1e300;
    for (const Series& line : series)
      for (const Sample& s : samples) {
        lo = std::min(lo, line.value(s));
        hi = std::max(hi, line.value(s));
      }
    if (samples.empty()) lo = 0, hi = 1;
    const double pad = std::max(1.0, (hi - lo) * 0.1);
    lo = std::max(0.0, lo - pad);
    hi += pad;
    const double plot_w = kW - kLeft - kRight;
    const auto x = [&](double t) { return kLeft + plot_w * t / t_max; };
    const auto y = [&](double v) { return top + kPanelH * (1 - (v - lo) / (hi - lo)); };
    out << fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"#999\"/>\n", kLeft, top, plot_w, kPanelH);
    for (int k = 0; k <= 4; ++k) {
      const double v = lo + (hi - lo) * k / 4;
      out << fmt::format("<text x=\"{}\" y=\"{:.1f}\" text-anchor=\"end\">{:.1f}</text>\n", kLeft - 6, y(v) + 4, v);
    }
    for (int k = 1; k <= 2; ++k)
      out << fmt::format("<line x1=\"{0:.1f}\" x2=\"{0:.1f}\" y1=\"{1}\" y2=\"{2}\" stroke=\"#ccc\" stroke-dasharray=\"4 4\"/>\n",
                         x(t_max * k / 3), top, top + kPanelH);
    double label_x = kLeft + 6;
    for (const Series& line : series) {
      out << fmt::format(
          "<text x=\"{:.0f}\" y=\"{}\" fill=\"{}\">{}</text>\n<polyline fill=\"none\" stroke=\"{}\" stroke-width=\"1.2\" points=\"",
          label_x, top + 16, line.colour, line.label, line.colour);
      label_x += 9.0 * static_cast<double>(std::string_view(line.label).size()) + 16;
      for (const Sample& s : samples) out << fmt::format("{:.1f},{:.1f} ", x(s.t_s), y(line.value(s)));
      out << "\"/>\n";
    }
    for (int k = 0; k <= 5; ++k)
      out << fmt::format("<text x=\"{:.1f}\" y=\"{}\" text-anchor=\"middle\">{:.0f} s</text>\n", x(t_max * k / 5), top + kPanelH + 16,
                         t_max * k / 5);
  };
  panel(kTop, {{"server RSS (MB)", "#c0392b", [](const Sample& s) { return s.rss_mb; }},
               {"RssAnon", "#e67e22", [](const Sample& s) { return s.anon_mb; }},
               {"RssFile", "#27ae60", [](const Sample& s) { return s.file_mb; }},
               {"RssShmem", "#8e44ad", [](const Sample& s) { return s.shmem_mb; }}});
  panel(kTop + kPanelH + kGap, {{"server open file descriptors", "#2471a3", [](const Sample& s) { return static_cast<double>(s.fds); }}});
  out << "</svg>\n";
}

// ---------------------------------------------------------------------------------------------- the run

int run(const Options& o) {
  std::signal(SIGPIPE, SIG_IGN);
  raise_nofile();
  fmt::print(
      "fayin_soak: {} s; {} viewers (each hangs up after {}-{} s and comes back), {} sign-in loops, {} record writers "
      "(keeping {} records each); client threads {}, server threads {}; {} cores\n",
      o.seconds, o.viewers, kHoldMin_s, kHoldMax_s, o.logins, o.writers,
      o.records_kept ? std::to_string(o.records_kept) : std::string("all"), o.threads, o.server_threads, sysconf(_SC_NPROCESSORS_ONLN));
  std::fflush(stdout);
  Server server(o.fayin, "fayin_soak", {"--threads", std::to_string(o.server_threads)});
  const unsigned short port = server.port();
  const tcp::endpoint ep(net::ip::make_address_v4("127.0.0.1"), port);

  constexpr std::string_view kPassword = "fayin soak password";
  add_user(o.fayin, server.db(), "teacher", "soak", kPassword);
  for (std::size_t i = 0; i < o.logins; ++i) add_user(o.fayin, server.db(), "rater", fmt::format("soak.login{}", i), kPassword);
  const std::string teacher =
      expect(http(port, bhttp::verb::post, "/api/v1/session", {{"name", "soak"}, {"password", kPassword}}, ""), 201, "sign-in").cookie;
  std::vector<Clip> clips;
  for (const std::string& text : kTexts) {
    const Answer made = http(port, bhttp::verb::post, "/api/v1/clips", {{"text", text}, {"fps", 60}}, teacher);
    if (made.status != 200 && made.status != 201)
      throw std::runtime_error(fmt::format("clip {}: {} {}", text, made.status, made.body.dump()));
    clips.push_back({made.body["id"].get<std::string>()});
  }
  std::vector<std::int64_t> children;
  for (std::size_t i = 0; i < o.writers; ++i)
    children.push_back(expect(http(port, bhttp::verb::post, "/api/v1/children",
                                   {{"pseudonym", fmt::format("soak-{}", i)},
                                    {"birth_year", 2018},
                                    {"hearing", "none"},
                                    {"consent", {{"given_by", "parent"}, {"date", "2024-01-01"}}}},
                                   teacher),
                              201, "child")
                           .body["child"]["id"]
                           .get<std::int64_t>());

  Counters counters;
  std::atomic<bool> stop{false};
  net::io_context ioc(o.threads);
  auto guard = net::make_work_guard(ioc);
  std::vector<std::thread> io_threads;
  for (int i = 0; i < o.threads; ++i) io_threads.emplace_back([&ioc] { ioc.run(); });
  std::vector<std::thread> workers;
  for (std::size_t i = 0; i < o.writers; ++i)
    workers.emplace_back(writer, port, teacher, children[i], o.records_kept, std::cref(stop), std::ref(counters));
  for (std::size_t i = 0; i < o.logins; ++i)
    workers.emplace_back(login_loop, port, fmt::format("soak.login{}", i), std::string(kPassword), std::cref(stop), std::ref(counters));
  std::vector<std::unique_ptr<Viewer>> viewers;
  for (std::size_t i = 0; i < o.viewers; ++i) viewers.push_back(std::make_unique<Viewer>());
  std::thread manager([&] {
    std::mt19937 rng(12345);
    std::size_t next_clip = 0;
    while (!stop.load()) {
      const auto now = Clock::now();
      for (auto& v : viewers) {
        if (v->done.load()) {
          open_viewer(*v, ioc, ep, teacher, clips[next_clip++ % clips.size()], rng, counters);
        } else if (!v->hung_up && now >= v->hang_up_at && v->socket->open()) {
          v->hung_up = true;
          v->socket->close();
        }
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  });

  fmt::print("{:>6} {:>9} {:>8} {:>8} {:>8} {:>5} {:>7} {:>8} {:>9} {:>8} {:>8} {:>7} {:>7} {:>6}\n", "t s", "RSS MB", "anon MB", "shm MB",
             "HWM MB", "fds", "threads", "CPU %", "viewers", "frames/s", "writes", "logins", "errors", "conns");
  std::vector<Sample> samples;
  const auto t0 = Clock::now();
  ProcSample last = sample_process(server.pid());
  auto last_t = t0;
  std::uint64_t frames_at_row = 0;
  auto row_t = t0;
  for (auto tick = t0 + kSampleInterval; tick - t0 <= std::chrono::duration<double>(o.seconds); tick += kSampleInterval) {
    std::this_thread::sleep_until(tick);
    if (server.exited()) {
      fmt::print("the server exited during the soak; see {}\n", server.log_path().string());
      break;
    }
    const auto now = Clock::now();
    const ProcSample p = sample_process(server.pid());
    Sample s;
    s.t_s = std::chrono::duration<double>(now - t0).count();
    s.rss_mb = p.rss_mb;
    s.anon_mb = p.anon_mb;
    s.file_mb = p.file_mb;
    s.shmem_mb = p.shmem_mb;
    s.cpu_pct = 100 * (p.cpu_s - last.cpu_s) / std::chrono::duration<double>(now - last_t).count();
    s.fds = open_fds(server.pid());
    s.threads = threads_of(server.pid());
    s.viewers_open = counters.viewers_open.load();
    s.frames = counters.frames.load();
    s.writes = counters.writes.load();
    s.logins = counters.logins.load();
    s.errors = counters.errors();
    samples.push_back(s);
    last = p;
    last_t = now;
    if (samples.size() % kRowEvery == 0) {
      const double conns = metric(metrics_text(port), "fayin_connections_open");
      const double fps = static_cast<double>(s.frames - frames_at_row) / std::chrono::duration<double>(now - row_t).count();
      fmt::print("{:>6.0f} {:>9.1f} {:>8.1f} {:>8.1f} {:>8.1f} {:>5} {:>7} {:>8.1f} {:>9} {:>8.0f} {:>8} {:>7} {:>7} {:>6.0f}\n", s.t_s,
                 s.rss_mb, s.anon_mb, s.shmem_mb, p.hwm_mb, s.fds, s.threads, s.cpu_pct, s.viewers_open, fps, s.writes, s.logins, s.errors,
                 conns);
      std::fflush(stdout);
      frames_at_row = s.frames;
      row_t = now;
    }
  }

  // Wind down: workers stop, viewers hang up (a close both sides agree on, not a drop), then the server stops.
  stop = true;
  manager.join();
  for (auto& w : workers) w.join();
  for (auto& v : viewers)
    if (v->socket && !v->done.load()) v->socket->close();
  const auto close_deadline = Clock::now() + std::chrono::seconds(10);
  while (Clock::now() < close_deadline &&
         std::any_of(viewers.begin(), viewers.end(), [](const auto& v) { return v->socket && !v->done.load(); }))
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const std::size_t not_closed =
      static_cast<std::size_t>(std::count_if(viewers.begin(), viewers.end(), [](const auto& v) { return v->socket && !v->done.load(); }));
  const std::string final_metrics = metrics_text(port);
  const ProcSample end = sample_process(server.pid());
  guard.reset();
  ioc.stop();
  for (auto& t : io_threads) t.join();
  const int status = server.stop();

  // The verdict.
  const std::size_t n = samples.size();
  std::vector<double> rss2, rss3, fd2, fd3, anon2, anon3, file2, file3, shm2, shm3;
  for (std::size_t i = n / 3; i < n; ++i) {
    const bool second = i < 2 * n / 3;
    (second ? rss2 : rss3).push_back(samples[i].rss_mb);
    (second ? fd2 : fd3).push_back(samples[i].fds);
    (second ? anon2 : anon3).push_back(samples[i].anon_mb);
    (second ? file2 : file3).push_back(samples[i].file_mb);
    (second ? shm2 : shm3).push_back(samples[i].shmem_mb);
  }
  const double rss_growth = median(rss2) > 0 ? (median(rss3) - median(rss2)) / median(rss2) : 0;
  const double fd_growth = median(fd3) - median(fd2);
  // The least-squares slope, in MB per minute, of each 10 s window's highest RSS after warm-up: printed, not judged.
  // A growth within the tolerance over a short run can still be a steady one; the peaks, not every sample, since
  // samples jump by the 64 MiB of a sign-in's argon2id and back.
  double sx = 0, sy = 0, sxx = 0, sxy = 0, m = 0;
  for (std::size_t i = n / 3; i + kRowEvery <= n; i += kRowEvery, ++m) {
    double peak = 0;
    for (std::size_t k = i; k < i + kRowEvery; ++k) peak = std::max(peak, samples[k].rss_mb);
    const double t = samples[i + kRowEvery - 1].t_s;
    sx += t;
    sy += peak;
    sxx += t * t;
    sxy += t * peak;
  }
  const double rss_slope = m > 1 && m * sxx - sx * sx > 0 ? 60 * (m * sxy - sx * sy) / (m * sxx - sx * sx) : 0;
  const double window_s = n ? samples.back().t_s : 0;
  fmt::print("\nsoak of {:.0f} s ({} samples): {} viewer sessions opened, {} frames ({:.0f}/s), {} writes, {} sign-in/out cycles\n",
             window_s, n, counters.viewer_sessions.load(), counters.frames.load(),
             n ? static_cast<double>(counters.frames.load()) / window_s : 0.0, counters.writes.load(), counters.logins.load());
  fmt::print(
      "  RSS MB       second third median {:.1f} (mean {:.1f}), last third median {:.1f} (mean {:.1f}): {:+.1f} % (tolerance {:.0f} %{}); "
      "peak {:.1f};\n"
      "               slope of the 10 s peaks after warm-up {:+.2f} MB/min (not judged)\n",
      median(rss2), mean(rss2), median(rss3), mean(rss3), 100 * rss_growth, 100 * kRssGrowthTolerance, o.judge_rss ? "" : ", not judged",
      end.hwm_mb, rss_slope);
  fmt::print(
      "               of which, second third -> last third medians: anon {:.1f} -> {:.1f}, file {:.1f} -> {:.1f}, shmem {:.1f} -> {:.1f}\n",
      median(anon2), median(anon3), median(file2), median(file3), median(shm2), median(shm3));
  fmt::print(
      "  descriptors  second third median {:.1f} (mean {:.1f}), last third median {:.1f} (mean {:.1f}): {:+.1f} (tolerance {:.0f})\n",
      median(fd2), mean(fd2), median(fd3), mean(fd3), fd_growth, kFdGrowthTolerance);
  fmt::print(
      "  errors: non-2xx {}, failed requests {}, WebSocket refused {}, viewers dropped {}, stream error messages {}; viewers not closed at "
      "the end {}\n",
      counters.non_2xx.load(), counters.http_failed.load(), counters.ws_refused.load(), counters.ws_dropped.load(),
      counters.ws_error_messages.load(), not_closed);
  fmt::print("  server counters: frames dropped {:.0f}, viewers closed lagging {:.0f}, 5xx {:.0f}; exit status on SIGTERM {}\n",
             metric(final_metrics, "fayin_frames_dropped_total"), metric(final_metrics, "fayin_viewers_closed_lagging_total"),
             metric(final_metrics, "fayin_responses_5xx_total"), status);
  for (const std::string& e : counters.first_errors) fmt::print("  error: {}\n", e);
  write_csv(o.csv, samples);
  write_svg(o.svg, samples,
            fmt::format("fayin soak: {} viewers, {} sign-in loops, {} writers, {:.0f} s (dashed: thirds)", o.viewers, o.logins, o.writers,
                        window_s));
  fmt::print("  samples: {}   plot: {}\n", o.csv, o.svg);
  const bool grew = (o.judge_rss && rss_growth > kRssGrowthTolerance) || fd_growth > kFdGrowthTolerance;
  const bool ok = !grew && counters.errors() == 0 && not_closed == 0 && status == 0 && n >= 3;
  fmt::print("verdict: {}\n", ok ? "PASS"
                                 : fmt::format("FAIL ({}{}{}{})", grew ? "growth " : "", counters.errors() ? "errors " : "",
                                               not_closed ? "viewers not closed " : "", status ? "server exit status" : ""));
  return ok ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(parse_options(argc, argv));
  } catch (const std::exception& e) {
    fmt::print(stderr, "fayin_soak: {}\n", e.what());
    return 1;
  }
}
