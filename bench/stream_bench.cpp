// Streaming load benchmark: spawns `fayin serve` on loopback, measures the first-frame latency of uncached
// clips, then holds N WebSocket viewers of one cached clip for T seconds and reports delivered frames/s,
// per-frame lateness against the ideal schedule, bytes, server CPU/RSS and the server's drop counters.
// Standalone (no Google Benchmark); prints figures. Client and server share the machine: on a small box
// the client's own CPU (printed) is part of what is measured.
//
//   fayin_stream_bench [--fayin PATH] [--viewers 100,1000] [--seconds 10] [--text "zhi1 shi4"] [--fps 60]
//                      [--threads 2] [--server-threads 2] [--peer] [--node PATH] [--first-frames 5] [--ahead-ms 70]
//
// --node-client: the viewers are one Node process of `ws` clients (bench/peer/viewer_client.mjs) instead of this
// program's, for both servers: a client of another make, the same for both.
// --ahead-ms A[,A...]: each viewer's play asks for frames up to A ms ahead of their time, bundled several to a
// message (docs/streaming.md, "Frames ahead"; the browser asks for 70); each value is a run of fayin per N.
// --peer: the same client also measures a minimal Node `ws` server (bench/peer/peer_server.mjs, its `ws` installed
// by deploy/install.sh) that serves the frames fayin sent for the clip, recorded here, to every viewer from one
// shared timer; each viewer count runs against fayin, then against the peer, and a table sets them side by side.
#include <fmt/format.h>
#include <fmt/ranges.h>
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
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <deque>
#include <expected>
#include <filesystem>
#include <fstream>
#include <functional>
#include <future>
#include <iterator>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "bench_client.hpp"
#include "stream/wire.hpp"

namespace {

// The server's CPU and RSS from /proc, as the other load programs read them (bench_client.hpp).
using fayin::bench::ProcSample;
using fayin::bench::sample_process;
using fayin::bench::self_cpu_s;

namespace net = boost::asio;
namespace beast = boost::beast;
namespace bhttp = boost::beast::http;
namespace websocket = boost::beast::websocket;
using tcp = boost::asio::ip::tcp;
using Clock = std::chrono::steady_clock;
using json = nlohmann::json;

#ifndef FAYIN_BINARY
#define FAYIN_BINARY "fayin"
#endif
#ifndef FAYIN_PEER_SCRIPT
#define FAYIN_PEER_SCRIPT "bench/peer/peer_server.mjs"
#endif

constexpr std::size_t kMaxViewers = 2000;
constexpr double kMaxSeconds = 60.0;
constexpr std::size_t kMaxConnectsInFlight = 128;

double ms_between(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }

// ---------------------------------------------------------------------------------------------- options

struct Options {
  std::string fayin = FAYIN_BINARY;
  std::vector<std::size_t> viewers = {100, 1000};
  double seconds = 10.0;
  std::string text = "zhi1 shi4";
  double fps = 60.0;
  int threads = 2;
  int server_threads = 2;
  bool peer = false;
  bool node_client = false;  // the viewers are bench/peer/viewer_client.mjs, not this program's
  std::string node = "node";
  std::size_t first_frames = 5;           // uncached one-syllable clips whose first frame is timed
  std::vector<double> ahead_ms = {70.0};  // play's ahead_ms, a fayin run per value (the browser's is 70)
};

[[noreturn]] void usage(const std::string& error) {
  fmt::print(stderr,
             "fayin_stream_bench: {}\n"
             "usage: fayin_stream_bench [--fayin PATH] [--viewers N[,N...]] [--seconds T] [--text TEXT] [--fps F]\n"
             "                          [--threads N] [--server-threads N] [--peer] [--node PATH]\n"
             "                          [--first-frames N] [--ahead-ms A[,A...]] [--node-client]\n"
             "  N <= {} viewers, T <= {} s; the server listens on 127.0.0.1 only.\n",
             error, kMaxViewers, kMaxSeconds);
  std::exit(2);
}

long parse_long(const std::string& s, const char* what) {
  const std::optional<double> v = fayin::bench::whole_number(s);
  if (!v || *v != std::floor(*v) || std::abs(*v) > 1e9) usage(fmt::format("{}: '{}' is not an integer", what, s));
  return static_cast<long>(*v);
}

Options parse_options(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "-h" || arg == "--help") {
      fmt::print(
          "usage: fayin_stream_bench [--fayin PATH] [--viewers N[,N...]] [--seconds T] [--text TEXT] [--fps F]\n"
          "                          [--threads N] [--server-threads N] [--peer] [--node PATH]\n"
          "                          [--first-frames N] [--ahead-ms A[,A...]] [--node-client]\n"
          "defaults: --fayin {} --viewers 100,1000 --seconds 10 --text \"zhi1 shi4\" --fps 60 --threads 2 "
          "--server-threads 2 --node node --first-frames 5 (of 40 one-syllable texts) --ahead-ms 70\n"
          "--peer: also measure the Node ws peer ({}) on the same recorded frames, side by side\n"
          "--ahead-ms: frames may come up to A ms early, several to a message, as the browser asks (0: one frame a\n"
          "  message); a list runs fayin once per value for each N\n"
          "--node-client: the viewers are one node process ({}), for fayin and the peer alike\n",
          FAYIN_BINARY, FAYIN_PEER_SCRIPT, FAYIN_NODE_CLIENT_SCRIPT);
      std::exit(0);
    }
    if (arg == "--peer") {
      o.peer = true;
      continue;
    }
    if (arg == "--node-client") {
      o.node_client = true;
      continue;
    }
    if (i + 1 >= argc) usage(arg + " needs a value");
    const std::string value = argv[++i];
    if (arg == "--fayin") {
      o.fayin = value;
    } else if (arg == "--viewers") {
      o.viewers.clear();
      std::stringstream ss(value);
      std::string item;
      while (std::getline(ss, item, ',')) {
        const long n = parse_long(item, "--viewers");
        if (n < 1 || static_cast<std::size_t>(n) > kMaxViewers) usage(fmt::format("--viewers: {} is outside 1..{}", n, kMaxViewers));
        o.viewers.push_back(static_cast<std::size_t>(n));
      }
      if (o.viewers.empty()) usage("--viewers: empty list");
    } else if (arg == "--seconds") {
      o.seconds = fayin::bench::number_option(arg, value, usage);
      if (!(o.seconds > 0 && o.seconds <= kMaxSeconds)) usage(fmt::format("--seconds must be in (0, {}]", kMaxSeconds));
    } else if (arg == "--ahead-ms") {
      o.ahead_ms.clear();
      std::stringstream ss(value);
      std::string item;
      while (std::getline(ss, item, ',')) {
        const double a = fayin::bench::number_option(arg, item, usage);
        if (!(a >= 0 && a <= 100)) usage(fmt::format("--ahead-ms: {} is outside 0..100", item));
        o.ahead_ms.push_back(a);
      }
      if (o.ahead_ms.empty()) usage("--ahead-ms: empty list");
    } else if (arg == "--first-frames") {
      const long n = parse_long(value, "--first-frames");
      if (n < 1 || n > 40) usage("--first-frames must be in 1..40");
      o.first_frames = static_cast<std::size_t>(n);
    } else if (arg == "--node") {
      o.node = value;
    } else if (arg == "--text") {
      o.text = value;
    } else if (arg == "--fps") {
      o.fps = fayin::bench::number_option(arg, value, usage);
      if (!(o.fps > 0 && o.fps <= 240)) usage("--fps must be in (0, 240]");
    } else if (arg == "--threads") {
      o.threads = static_cast<int>(parse_long(value, "--threads"));
      if (o.threads < 1 || o.threads > 64) usage("--threads must be in 1..64");
    } else if (arg == "--server-threads") {
      o.server_threads = static_cast<int>(parse_long(value, "--server-threads"));
      if (o.server_threads < 1 || o.server_threads > 64) usage("--server-threads must be in 1..64");
    } else {
      usage("unknown option " + arg);
    }
  }
  return o;
}

// ---------------------------------------------------------------------------------------------- server process

class TempDir {
 public:
  TempDir() {
    std::string templ = (std::filesystem::temp_directory_path() / "fayin_stream_bench.XXXXXX").string();
    if (!mkdtemp(templ.data())) throw std::runtime_error(fmt::format("mkdtemp: {}", std::strerror(errno)));
    path_ = templ;
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// A server the bench spawns (fayin serve, or the Node peer): stdout is read for its "listening on" line.
class ServerProcess {
 public:
  ServerProcess(const Options& o, const std::filesystem::path& dir)
      : ServerProcess({o.fayin, "serve", "--listen", "127.0.0.1:0", "--db", (dir / "bench.db").string(), "--threads",
                       std::to_string(o.server_threads)},
                      dir / "server.log") {
    db_ = (dir / "bench.db").string();
  }
  ServerProcess(std::vector<std::string> args, std::filesystem::path log_path) : log_path_(std::move(log_path)) {
    int fds[2];
    if (pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error(fmt::format("pipe: {}", std::strerror(errno)));
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);

    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_adddup2(&actions, fds[1], 1);
    posix_spawn_file_actions_addopen(&actions, 2, log_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int rc = posix_spawnp(&pid_, args[0].c_str(), &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    close(fds[1]);
    if (rc != 0) {
      close(fds[0]);
      throw std::runtime_error(fmt::format("spawning {}: {}", args[0], std::strerror(rc)));
    }
    read_fd_ = fds[0];
    reader_ = std::thread([this] { read_stdout(); });
  }

  ~ServerProcess() {
    if (!waited_) stop();
    if (reader_.joinable()) reader_.join();
    if (read_fd_ >= 0) close(read_fd_);
  }
  ServerProcess(const ServerProcess&) = delete;
  ServerProcess& operator=(const ServerProcess&) = delete;

  pid_t pid() const { return pid_; }
  const std::filesystem::path& log_path() const { return log_path_; }
  const std::string& db() const { return db_; }

  // The port of "fayin: listening on http://127.0.0.1:PORT", or nullopt if the server exited or timed out.
  std::optional<unsigned short> wait_listening(std::chrono::seconds timeout) {
    if (port_future_.wait_for(timeout) != std::future_status::ready) return std::nullopt;
    const int port = port_future_.get();
    if (port <= 0 || port > 65535) return std::nullopt;
    return static_cast<unsigned short>(port);
  }

  // SIGTERM, then wait up to 20 s (SIGKILL after). Describes the exit status.
  std::string stop() {
    if (waited_) return status_;
    waited_ = true;
    kill(pid_, SIGTERM);
    const auto t0 = Clock::now();
    int status = 0;
    bool killed = false;
    for (;;) {
      const pid_t r = waitpid(pid_, &status, WNOHANG);
      if (r == pid_) break;
      if (r < 0) {
        status_ = fmt::format("waitpid: {}", std::strerror(errno));
        return status_;
      }
      if (!killed && Clock::now() - t0 > std::chrono::seconds(20)) {
        kill(pid_, SIGKILL);
        killed = true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    const double ms = ms_between(t0, Clock::now());
    if (WIFEXITED(status))
      status_ = fmt::format("exited with status {} {:.0f} ms after SIGTERM", WEXITSTATUS(status), ms);
    else if (WIFSIGNALED(status))
      status_ = fmt::format("killed by signal {}{} {:.0f} ms after SIGTERM", WTERMSIG(status), killed ? " (SIGKILL after 20 s)" : "", ms);
    else
      status_ = fmt::format("wait status {:#x}", status);
    return status_;
  }

  // True if the server has exited (reaps it).
  bool exited() {
    if (waited_) return true;
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) == pid_) {
      waited_ = true;
      status_ = WIFEXITED(status) ? fmt::format("exited early with status {}", WEXITSTATUS(status))
                                  : fmt::format("died early of signal {}", WIFSIGNALED(status) ? WTERMSIG(status) : 0);
      return true;
    }
    return false;
  }

 private:
  void read_stdout() {
    std::ofstream out(std::filesystem::path(log_path_).replace_extension(".stdout"));
    std::string pending;
    bool found = false;
    char buf[4096];
    for (;;) {
      const ssize_t n = read(read_fd_, buf, sizeof buf);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) break;
      out.write(buf, n);
      out.flush();
      if (found) continue;
      pending.append(buf, static_cast<std::size_t>(n));
      std::size_t nl;
      while (!found && (nl = pending.find('\n')) != std::string::npos) {
        const std::string line = pending.substr(0, nl);
        pending.erase(0, nl + 1);
        constexpr std::string_view kPrefix = "listening on http://127.0.0.1:";
        const auto at = line.find(kPrefix);
        if (at != std::string::npos) {
          found = true;
          port_promise_.set_value(std::atoi(line.c_str() + at + kPrefix.size()));
        }
      }
    }
    if (!found) port_promise_.set_value(-1);
  }

  std::filesystem::path log_path_;
  std::string db_;
  pid_t pid_ = -1;
  int read_fd_ = -1;
  std::promise<int> port_promise_;
  std::future<int> port_future_ = port_promise_.get_future();
  std::thread reader_;
  bool waited_ = false;
  std::string status_;
};

std::string tail_of_file(const std::filesystem::path& p, std::size_t max_bytes) {
  std::ifstream in(p, std::ios::binary);
  std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (s.size() > max_bytes) s = "..." + s.substr(s.size() - max_bytes);
  return s;
}

// ---------------------------------------------------------------------------------------------- HTTP client

struct HttpResult {
  std::string error;  // empty: a response arrived
  unsigned status = 0;
  std::string body;
  std::string set_cookie;  // the Set-Cookie header, when there was one
  double ms = 0;           // request start to response read
};

// The bench's session ("name=value" of the session cookie), set once by sign_in() before any load: every
// request and every viewer's handshake carries it with this server's Origin, as a signed-in browser does.
std::string& session_cookie() {
  static std::string cookie;
  return cookie;
}

void add_session(auto& request, unsigned short port) {
  if (session_cookie().empty()) return;
  request.set(bhttp::field::cookie, session_cookie());
  request.set(bhttp::field::origin, fmt::format("http://127.0.0.1:{}", port));
}

class HttpCall : public std::enable_shared_from_this<HttpCall> {
 public:
  HttpCall(net::io_context& ioc, tcp::endpoint ep, bhttp::verb verb, std::string target, std::string body, std::chrono::seconds timeout)
      : stream_(net::make_strand(ioc)), ep_(ep), timeout_(timeout) {
    req_.method(verb);
    req_.target(target);
    req_.version(11);
    req_.set(bhttp::field::host, fmt::format("127.0.0.1:{}", ep.port()));
    req_.set(bhttp::field::user_agent, "fayin_stream_bench");
    add_session(req_, ep.port());
    req_.keep_alive(false);
    if (!body.empty()) {
      req_.set(bhttp::field::content_type, "application/json");
      req_.body() = std::move(body);
    }
    req_.prepare_payload();
  }

  std::future<HttpResult> start() {
    auto f = done_.get_future();
    t0_ = Clock::now();
    stream_.expires_after(timeout_);
    stream_.async_connect(ep_, beast::bind_front_handler(&HttpCall::on_connect, shared_from_this()));
    return f;
  }

 private:
  void on_connect(beast::error_code ec) {
    if (ec) return finish(ec, "connect");
    beast::error_code ignored;
    stream_.socket().set_option(tcp::no_delay(true), ignored);
    bhttp::async_write(stream_, req_, beast::bind_front_handler(&HttpCall::on_write, shared_from_this()));
  }
  void on_write(beast::error_code ec, std::size_t) {
    if (ec) return finish(ec, "write");
    bhttp::async_read(stream_, buffer_, res_, beast::bind_front_handler(&HttpCall::on_read, shared_from_this()));
  }
  void on_read(beast::error_code ec, std::size_t) { finish(ec, "read"); }
  void finish(beast::error_code ec, const char* what) {
    HttpResult r;
    r.ms = ms_between(t0_, Clock::now());
    if (ec) {
      r.error = fmt::format("{}: {}", what, ec.message());
    } else {
      r.status = res_.result_int();
      r.body = std::move(res_.body());
      r.set_cookie = std::string(res_[bhttp::field::set_cookie]);
    }
    beast::error_code ignored;
    stream_.socket().shutdown(tcp::socket::shutdown_both, ignored);
    done_.set_value(std::move(r));
  }

  beast::tcp_stream stream_;
  tcp::endpoint ep_;
  std::chrono::seconds timeout_;
  bhttp::request<bhttp::string_body> req_;
  bhttp::response<bhttp::string_body> res_;
  beast::flat_buffer buffer_;
  std::promise<HttpResult> done_;
  Clock::time_point t0_;
};

HttpResult http_call(net::io_context& ioc, tcp::endpoint ep, bhttp::verb verb, std::string target, std::string body = {},
                     std::chrono::seconds timeout = std::chrono::seconds(120)) {
  return std::make_shared<HttpCall>(ioc, ep, verb, std::move(target), std::move(body), timeout)->start().get();
}

// Sum of every sample of a Prometheus metric (with or without labels); nullopt when absent.
std::optional<double> prometheus_value(const std::string& text, std::string_view name) {
  std::optional<double> sum;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || !line.starts_with(name)) continue;
    const char next = line.size() > name.size() ? line[name.size()] : '\0';
    if (next != ' ' && next != '{') continue;
    const auto space = line.rfind(' ');
    if (space == std::string::npos) continue;
    try {
      sum = sum.value_or(0.0) + std::stod(line.substr(space + 1));
    } catch (const std::exception&) {}
  }
  return sum;
}

struct MetricsSnapshot {
  bool ok = false;
  double frames_sent = 0, frames_dropped = 0, bytes_sent = 0, closed_lagging = 0, viewers_open = 0;
};

MetricsSnapshot read_metrics(net::io_context& ioc, tcp::endpoint ep) {
  MetricsSnapshot m;
  const HttpResult r = http_call(ioc, ep, bhttp::verb::get, "/metrics", {}, std::chrono::seconds(30));
  if (!r.error.empty() || r.status != 200) return m;
  m.ok = true;
  m.frames_sent = prometheus_value(r.body, "fayin_frames_sent_total").value_or(0);
  m.frames_dropped = prometheus_value(r.body, "fayin_frames_dropped_total").value_or(0);
  m.bytes_sent = prometheus_value(r.body, "fayin_bytes_sent_total").value_or(0);
  m.closed_lagging = prometheus_value(r.body, "fayin_viewers_closed_lagging_total").value_or(0);
  m.viewers_open = prometheus_value(r.body, "fayin_viewers_open").value_or(0);
  return m;
}

// ---------------------------------------------------------------------------------------------- frames

struct FrameInfo {
  std::uint8_t flags = 0;
  std::uint64_t clip_key = 0;
  std::uint32_t index = 0;
  std::uint32_t time_us = 0;
};

template <typename T>
T load_le(const unsigned char* p) {
  T v = 0;
  for (std::size_t i = 0; i < sizeof(T); ++i) v = static_cast<T>(v | (static_cast<T>(p[i]) << (8 * i)));
  return v;
}

// The frame version the server writes (stream::kWireVersion, docs/streaming.md) is read, and the versions before it
// too, so that a server from before it can be measured with --fayin: the header fields read here are the same in all.
std::optional<FrameInfo> parse_frame(const unsigned char* p, std::size_t n) {
  if (n < 32 || std::memcmp(p, "FYFR", 4) != 0 || p[4] < 1 || p[4] > fayin::stream::kWireVersion) return std::nullopt;
  const auto header = load_le<std::uint16_t>(p + 6);
  if (header < 32 || header > n) return std::nullopt;
  FrameInfo f;
  f.flags = p[5];
  f.clip_key = load_le<std::uint64_t>(p + 8);
  f.index = load_le<std::uint32_t>(p + 16);
  f.time_us = load_le<std::uint32_t>(p + 20);
  return f;
}

std::optional<std::uint64_t> clip_key_of(const std::string& id) {
  if (id.size() != 16) return std::nullopt;
  try {
    std::size_t used = 0;
    const unsigned long long v = std::stoull(id, &used, 16);
    if (used != 16) return std::nullopt;
    return static_cast<std::uint64_t>(v);
  } catch (const std::exception&) { return std::nullopt; }
}

// ---------------------------------------------------------------------------------------------- viewers

// State shared by the viewers of one load step; the main thread flips `measuring` to open and close the window.
struct Step {
  std::atomic<bool> measuring{false};
  std::atomic<std::size_t> handshaken{0};  // handshake done (or failed)
  std::atomic<std::size_t> playing{0};     // "playing" received
  std::atomic<std::size_t> failed{0};      // connect/handshake/play failed before playing
  std::atomic<std::size_t> finished{0};    // read loop ended (any reason)
  std::atomic<std::size_t> closed_by_server{0};
};

struct ViewerStats {
  std::uint64_t frames = 0;                         // in the window
  std::uint64_t bytes = 0;                          // in the window (WebSocket message payload bytes)
  std::uint64_t keyframes = 0, keyframe_bytes = 0;  // of those, the keyframes'
  std::uint64_t frames_total = 0;
  std::uint64_t index_gaps = 0;    // frames missing between consecutive received indices (drops seen here)
  std::vector<float> lateness_ms;  // in the window
  bool playing = false;
  bool closed_by_server = false;
  std::string error;  // first failure / error message
};

// Invoked on the viewer's strand for each binary frame: clip key and arrival time.
using FrameHook = std::function<void(std::uint64_t, Clock::time_point)>;

class Viewer : public std::enable_shared_from_this<Viewer> {
 public:
  Viewer(net::io_context& ioc, Step& step, tcp::endpoint ep, std::size_t expected_samples)
      : ws_(net::make_strand(ioc)), step_(step), ep_(ep) {
    stats_.lateness_ms.reserve(expected_samples);
  }

  void set_frame_hook(FrameHook hook) { hook_ = std::move(hook); }

  void start(std::string first_message) {
    first_message_ = std::move(first_message);
    beast::get_lowest_layer(ws_).expires_after(std::chrono::seconds(30));
    beast::get_lowest_layer(ws_).async_connect(ep_, beast::bind_front_handler(&Viewer::on_connect, shared_from_this()));
  }

  void send(std::string text) {
    net::post(ws_.get_executor(), [self = shared_from_this(), text = std::move(text)]() mutable {
      self->outbox_.push_back(std::move(text));
      if (!self->writing_) self->do_write();
    });
  }

  void close() {
    net::post(ws_.get_executor(), [self = shared_from_this()] {
      self->closing_ = true;
      if (self->done_) return;
      if (!self->ws_.is_open()) {
        beast::error_code ignored;
        beast::get_lowest_layer(self->ws_).socket().close(ignored);
        return;
      }
      self->ws_.async_close(websocket::close_code::normal, [self](beast::error_code) {});
    });
  }

  // For viewers that do not answer a close: cut the TCP connection.
  void force_close() {
    net::post(ws_.get_executor(), [self = shared_from_this()] {
      self->closing_ = true;
      beast::error_code ignored;
      beast::get_lowest_layer(self->ws_).socket().close(ignored);
    });
  }

  ViewerStats take_stats() {
    std::lock_guard lock(mutex_);
    return std::move(stats_);
  }

 private:
  void fail_early(beast::error_code ec, const char* what) {
    {
      std::lock_guard lock(mutex_);
      if (stats_.error.empty()) stats_.error = fmt::format("{}: {}", what, ec.message());
    }
    step_.handshaken.fetch_add(1);
    step_.failed.fetch_add(1);
    finish();
  }

  void finish() {
    if (done_) return;
    done_ = true;
    step_.finished.fetch_add(1, std::memory_order_acq_rel);
  }

  void on_connect(beast::error_code ec) {
    if (ec) return fail_early(ec, "connect");
    // As browsers do for WebSockets: our small control messages must not wait for a delayed ACK (Nagle).
    beast::error_code ignored;
    beast::get_lowest_layer(ws_).socket().set_option(tcp::no_delay(true), ignored);
    beast::get_lowest_layer(ws_).expires_never();
    ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::client));
    ws_.set_option(websocket::stream_base::decorator([port = ep_.port()](websocket::request_type& req) {
      req.set(bhttp::field::user_agent, "fayin_stream_bench");
      add_session(req, port);
    }));
    ws_.async_handshake(fmt::format("127.0.0.1:{}", ep_.port()), "/api/v1/stream",
                        beast::bind_front_handler(&Viewer::on_handshake, shared_from_this()));
  }

  void on_handshake(beast::error_code ec) {
    if (ec) return fail_early(ec, "handshake");
    step_.handshaken.fetch_add(1);
    handshake_done_ = true;
    if (!first_message_.empty()) outbox_.push_back(std::move(first_message_));
    if (!outbox_.empty() && !writing_) do_write();
    do_read();
  }

  void do_write() {
    if (!handshake_done_ || outbox_.empty() || done_) return;
    writing_ = true;
    ws_.text(true);
    ws_.async_write(net::buffer(outbox_.front()), beast::bind_front_handler(&Viewer::on_write, shared_from_this()));
  }

  void on_write(beast::error_code ec, std::size_t) {
    writing_ = false;
    outbox_.pop_front();
    if (ec) {
      std::lock_guard lock(mutex_);
      if (stats_.error.empty()) stats_.error = fmt::format("write: {}", ec.message());
      return;
    }
    if (!outbox_.empty()) do_write();
  }

  void do_read() { ws_.async_read(buffer_, beast::bind_front_handler(&Viewer::on_read, shared_from_this())); }

  void on_read(beast::error_code ec, std::size_t bytes) {
    const Clock::time_point arrival = Clock::now();
    if (ec) {
      std::lock_guard lock(mutex_);
      if (!closing_) {
        stats_.closed_by_server = true;
        step_.closed_by_server.fetch_add(1);
        if (stats_.error.empty()) stats_.error = fmt::format("read: {}", ec.message());
      }
      if (!stats_.playing && !counted_fail_) {
        counted_fail_ = true;
        step_.failed.fetch_add(1);
      }
      finish();
      return;
    }
    const auto data = buffer_.cdata();
    const auto* p = static_cast<const unsigned char*>(data.data());
    if (ws_.got_text()) {
      on_text(std::string_view(reinterpret_cast<const char*>(p), data.size()), arrival);
    } else if (const std::string_view message(reinterpret_cast<const char*>(p), data.size()); fayin::stream::is_bundle(message)) {
      // Every frame of a bundle arrives with it; the bundle's header is shared out among its frames' bytes.
      if (const auto frames = fayin::stream::parse_bundle(message)) {
        std::size_t framed = 0;
        for (const auto& b : *frames) framed += b.message.size();
        for (const auto& b : *frames)
          if (auto f = parse_frame(reinterpret_cast<const unsigned char*>(b.message.data()), b.message.size()))
            on_frame(*f, b.message.size() + (bytes - framed) / frames->size(), arrival);
      }
    } else if (auto f = parse_frame(p, data.size())) {
      on_frame(*f, bytes, arrival);
    }
    buffer_.consume(buffer_.size());
    do_read();
  }

  void on_text(std::string_view text, Clock::time_point arrival) {
    const json m = json::parse(text, nullptr, false);
    if (m.is_discarded() || !m.is_object()) return;
    const std::string type = m.value("type", "");
    std::lock_guard lock(mutex_);
    if (type == "playing") {
      frames_in_clip_ = m.value("frames", std::uint64_t{0});
      const double fps = m.value("fps", 0.0);
      const double speed = m.value("speed", 1.0);
      rate_ = fps * speed;
      start_frame_ = m.value("frame", std::uint64_t{0});
      clip_key_ = clip_key_of(m.value("clip", std::string{})).value_or(0);
      t_playing_ = arrival;
      have_last_ = false;
      loops_ = 0;
      if (!stats_.playing) {
        stats_.playing = true;
        step_.playing.fetch_add(1);
      }
    } else if (type == "error") {
      if (stats_.error.empty()) stats_.error = fmt::format("server error message: {}", text.substr(0, 200));
      if (!stats_.playing && !counted_fail_) {
        counted_fail_ = true;
        step_.failed.fetch_add(1);
      }
    }
  }

  void on_frame(const FrameInfo& f, std::size_t bytes, Clock::time_point arrival) {
    if (hook_) hook_(f.clip_key, arrival);
    std::lock_guard lock(mutex_);
    if (!stats_.playing || f.clip_key != clip_key_ || rate_ <= 0) return;
    ++stats_.frames_total;
    if (have_last_) {
      if (f.index < last_index_) {
        ++loops_;
        stats_.index_gaps += (frames_in_clip_ - 1 - last_index_) + f.index;
      } else if (f.index > last_index_ + 1) {
        stats_.index_gaps += f.index - last_index_ - 1;
      }
    }
    have_last_ = true;
    last_index_ = f.index;
    if (!step_.measuring.load(std::memory_order_acquire)) return;
    const double position = static_cast<double>(loops_ * frames_in_clip_ + f.index) - static_cast<double>(start_frame_);
    const auto expected = t_playing_ + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(position / rate_));
    ++stats_.frames;
    stats_.bytes += bytes;
    if ((f.flags & 1) != 0) {  // a keyframe
      ++stats_.keyframes;
      stats_.keyframe_bytes += bytes;
    }
    stats_.lateness_ms.push_back(static_cast<float>(ms_between(expected, arrival)));
  }

  websocket::stream<beast::tcp_stream> ws_;
  Step& step_;
  tcp::endpoint ep_;
  beast::flat_buffer buffer_;
  std::deque<std::string> outbox_;
  std::string first_message_;
  FrameHook hook_;
  bool writing_ = false;
  bool handshake_done_ = false;
  bool closing_ = false;
  bool done_ = false;
  bool counted_fail_ = false;

  std::mutex mutex_;  // stats_ and playback state (read by the main thread after the step)
  ViewerStats stats_;
  std::uint64_t frames_in_clip_ = 0;
  std::uint64_t start_frame_ = 0;
  std::uint64_t clip_key_ = 0;
  double rate_ = 0;
  Clock::time_point t_playing_;
  bool have_last_ = false;
  std::uint32_t last_index_ = 0;
  std::uint64_t loops_ = 0;
};

template <typename Pred>
bool wait_until(Pred pred, std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  while (!pred()) {
    if (Clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

// ---------------------------------------------------------------------------------------------- statistics

struct Summary {
  double p50 = 0, p99 = 0, max = 0;
  std::size_t count = 0;
  std::size_t over_20ms = 0;  // frames arriving more than 20 ms after their time
};

Summary summarize(std::vector<float>& v) {
  Summary s;
  s.count = v.size();
  if (v.empty()) return s;
  auto at = [&v](double q) {
    const auto k =
        static_cast<std::size_t>(std::min<double>(static_cast<double>(v.size() - 1), std::floor(q * static_cast<double>(v.size()))));
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
    return static_cast<double>(v[k]);
  };
  s.p50 = at(0.50);
  s.p99 = at(0.99);
  s.max = static_cast<double>(*std::max_element(v.begin(), v.end()));
  s.over_20ms = static_cast<std::size_t>(std::count_if(v.begin(), v.end(), [](float x) { return x > 20.0f; }));
  return s;
}

double median_of(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2.0;
}

// ---------------------------------------------------------------------------------------------- phases

struct Clip {
  std::string id;
  std::uint64_t frames = 0;
  double duration_ms = 0;
  std::uint64_t keyframe_interval = 0;
  std::uint64_t vertex_count = 0;
};

std::string clip_request(const std::string& text, double fps) { return json{{"text", text}, {"fps", fps}}.dump(); }

std::optional<Clip> parse_clip(const HttpResult& r) {
  if (!r.error.empty() || (r.status != 200 && r.status != 201)) return std::nullopt;
  const json j = json::parse(r.body, nullptr, false);
  if (j.is_discarded() || !j.is_object() || !j.contains("id") || !j["id"].is_string()) return std::nullopt;
  Clip c;
  c.id = j["id"].get<std::string>();
  c.frames = j.value("frame_count", std::uint64_t{0});
  c.duration_ms = j.value("duration_ms", 0.0);
  c.keyframe_interval = j.value("keyframe_interval", std::uint64_t{0});
  if (j.contains("layout") && j["layout"].is_object()) c.vertex_count = j["layout"].value("vertex_count", std::uint64_t{0});
  return c;
}

std::string describe(const HttpResult& r) {
  if (!r.error.empty()) return r.error;
  return fmt::format("HTTP {}: {}", r.status, r.body.substr(0, 300));
}

// First-frame latency of uncached clips over one already-open WebSocket.
bool latency_phase(net::io_context& ioc, tcp::endpoint ep, const Options& o) {
  // Uncached one-syllable clips: the first --first-frames of these (the first five were the only ones until issue 21).
  static const std::vector<std::string> kTexts = {"ba1", "pa2",  "ma3",  "fa4",  "da1",  "ta2", "na3", "la4", "ga1", "ka2",
                                                  "ha3", "zha4", "cha1", "sha2", "re4",  "za1", "ca2", "sa3", "bo1", "po2",
                                                  "mo3", "fo2",  "de2",  "te4",  "ne4",  "le4", "ge1", "ke3", "he2", "ji1",
                                                  "qi2", "xi3",  "zhi1", "chi2", "shi4", "ri4", "zi3", "ci2", "si1", "yi1"};
  const std::vector<std::string> texts(kTexts.begin(), kTexts.begin() + static_cast<std::ptrdiff_t>(o.first_frames));
  Step step;
  auto viewer = std::make_shared<Viewer>(ioc, step, ep, 0);

  // Shared with the hook, which may run on an I/O thread until the viewer is gone.
  struct Probe {
    std::mutex m;
    std::optional<std::uint64_t> wanted;
    std::optional<std::promise<Clock::time_point>> promise;
  };
  auto probe = std::make_shared<Probe>();
  viewer->set_frame_hook([probe](std::uint64_t key, Clock::time_point arrival) {
    std::lock_guard lock(probe->m);
    if (probe->wanted && *probe->wanted == key && probe->promise) {
      probe->promise->set_value(arrival);
      probe->promise.reset();
      probe->wanted.reset();
    }
  });
  std::mutex& m = probe->m;
  auto& wanted = probe->wanted;
  auto& promise = probe->promise;
  viewer->start({});
  if (!wait_until([&] { return step.handshaken.load() > 0; }, std::chrono::seconds(30)) || step.failed.load() > 0) {
    fmt::print("first-frame latency: the WebSocket did not open ({})\n", viewer->take_stats().error);
    viewer->force_close();
    wait_until([&] { return step.finished.load() > 0; }, std::chrono::seconds(5));
    return false;
  }

  fmt::print("First-frame latency of uncached clips (POST /api/v1/clips -> first binary frame after play; WebSocket already open)\n");
  fmt::print("  {:<6} {:>7} {:>7} {:>10} {:>11} {:>11}\n", "text", "status", "frames", "POST ms", "play->1st", "total ms");
  std::vector<double> post_ms, total_ms, play_ms;
  bool ok = true;
  for (const std::string& text : texts) {
    std::future<Clock::time_point> first;
    const auto t0 = Clock::now();
    const HttpResult r = http_call(ioc, ep, bhttp::verb::post, "/api/v1/clips", clip_request(text, o.fps));
    const auto t1 = Clock::now();
    const auto clip = parse_clip(r);
    const auto key = clip ? clip_key_of(clip->id) : std::nullopt;
    if (!clip || !key) {
      fmt::print("  {:<6} POST failed: {}\n", text, describe(r));
      ok = false;
      continue;
    }
    {
      std::lock_guard lock(m);
      wanted = *key;
      promise.emplace();
      first = promise->get_future();
    }
    viewer->send(json{{"type", "play"}, {"clip", clip->id}, {"speed", 1}, {"loop", false}, {"ahead_ms", o.ahead_ms.front()}}.dump());
    if (first.wait_for(std::chrono::seconds(30)) != std::future_status::ready) {
      fmt::print("  {:<6} no frame within 30 s of play ({})\n", text, viewer->take_stats().error);
      std::lock_guard lock(m);
      wanted.reset();
      promise.reset();
      ok = false;
      continue;
    }
    const auto t2 = first.get();
    post_ms.push_back(ms_between(t0, t1));
    play_ms.push_back(ms_between(t1, t2));
    total_ms.push_back(ms_between(t0, t2));
    fmt::print("  {:<6} {:>7} {:>7} {:>10.1f} {:>11.2f} {:>11.1f}{}\n", text, r.status, clip->frames, post_ms.back(), play_ms.back(),
               total_ms.back(), r.status == 201 ? "" : "  (not 201: was it cached?)");
    viewer->send(R"({"type":"stop"})");
  }
  auto max_of = [](const std::vector<double>& v) { return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()); };
  if (!total_ms.empty()) {
    fmt::print("  POST latency      p50 {:8.1f} ms   max {:8.1f} ms\n", median_of(post_ms), max_of(post_ms));
    fmt::print("  play->first frame p50 {:8.2f} ms   max {:8.2f} ms\n", median_of(play_ms), max_of(play_ms));
    fmt::print("  POST->first frame p50 {:8.1f} ms   max {:8.1f} ms   (n={}; the max is the p99 for n <= 100)\n", median_of(total_ms),
               max_of(total_ms), total_ms.size());
  }
  fmt::print("\n");
  std::fflush(stdout);
  viewer->close();
  if (!wait_until([&] { return step.finished.load() > 0; }, std::chrono::seconds(10))) {
    viewer->force_close();
    wait_until([&] { return step.finished.load() > 0; }, std::chrono::seconds(5));
  }
  return ok;
}

// The frame messages fayin sends for one play of the clip from frame 0 (no loop), as they arrived: what the Node
// peer serves. Blocking, on a connection of its own.
std::expected<std::vector<std::string>, std::string> record_frames(tcp::endpoint ep, const Clip& clip) {
  try {
    net::io_context ioc;
    websocket::stream<tcp::socket> ws(ioc);
    ws.next_layer().connect(ep);
    ws.set_option(websocket::stream_base::decorator([port = ep.port()](websocket::request_type& req) { add_session(req, port); }));
    ws.handshake(fmt::format("127.0.0.1:{}", ep.port()), "/api/v1/stream");
    ws.text(true);
    ws.write(net::buffer(json{{"type", "play"}, {"clip", clip.id}, {"speed", 4}, {"loop", false}}.dump()));
    std::vector<std::string> frames;
    for (;;) {
      beast::flat_buffer buffer;
      ws.read(buffer);
      std::string message = beast::buffers_to_string(buffer.data());
      if (!ws.got_text()) {
        frames.push_back(std::move(message));
        continue;
      }
      const json m = json::parse(message, nullptr, false);
      if (m.is_object() && m.value("type", "") == "ended") break;
      if (m.is_object() && m.value("type", "") == "error") return std::unexpected("recording the frames: " + message);
    }
    ws.close(websocket::close_code::normal);
    if (frames.size() != clip.frames)
      return std::unexpected(fmt::format("recording the frames: {} frames arrived of {}", frames.size(), clip.frames));
    return frames;
  } catch (const std::exception& e) { return std::unexpected(fmt::format("recording the frames: {}", e.what())); }
}

// Writes the frames for peer_server.mjs: each as a uint32 little-endian length and its bytes.
void write_frames(const std::filesystem::path& path, const std::vector<std::string>& frames) {
  std::ofstream out(path, std::ios::binary);
  for (const std::string& f : frames) {
    const auto n = static_cast<std::uint32_t>(f.size());
    const unsigned char length[4] = {static_cast<unsigned char>(n), static_cast<unsigned char>(n >> 8), static_cast<unsigned char>(n >> 16),
                                     static_cast<unsigned char>(n >> 24)};
    out.write(reinterpret_cast<const char*>(length), 4);
    out.write(f.data(), static_cast<std::streamsize>(f.size()));
  }
  if (!out) throw std::runtime_error(fmt::format("writing {}", path.string()));
}

struct StepResult {
  std::string server = "fayin";
  double ahead_ms = 0;  // fayin's play ahead_ms (the peer ignores it)
  std::size_t viewers = 0;
  std::size_t connected = 0;
  std::size_t failed = 0;
  double window_s = 0;
  double frames_per_s = 0;
  double expected_per_s = 0;
  Summary lateness;
  Summary jitter;  // lateness minus the viewer's own least lateness: free of its t_playing offset
  double bytes_per_frame = 0;
  double bytes_per_keyframe = 0, bytes_per_delta = 0;
  double bytes_per_s_per_viewer = 0;
  double server_cpu_pct = 0;
  double server_cpu_s = 0;  // over the window
  double client_cpu_pct = 0;
  double rss_mb = 0, hwm_mb = 0;
  double dropped = -1;
  double sent = -1;
  double closed_lagging = -1;
  std::size_t closed_by_server = 0;
  std::uint64_t gaps = 0;
  std::size_t unclosed = 0;
  std::string first_error;
};

StepResult load_step(net::io_context& ioc, tcp::endpoint ep, const Options& o, const Clip& clip, pid_t server, std::size_t n,
                     double ahead_ms) {
  StepResult res;
  res.viewers = n;
  res.ahead_ms = ahead_ms;
  Step step;
  const std::string play = json{{"type", "play"}, {"clip", clip.id}, {"speed", 1}, {"loop", true}, {"ahead_ms", ahead_ms}}.dump();
  const auto samples = static_cast<std::size_t>(o.fps * o.seconds * 1.1) + 16;
  std::vector<std::shared_ptr<Viewer>> viewers;
  viewers.reserve(n);

  fmt::print(stderr, "connecting {} viewers...\n", n);
  const auto t_connect = Clock::now();
  auto last_progress = t_connect;
  auto progress = [&](bool force) {
    const auto now = Clock::now();
    if (!force && now - last_progress < std::chrono::milliseconds(500)) return;
    last_progress = now;
    fmt::print(stderr, "connecting {} viewers... {}/{} playing{}\n", n, step.playing.load(), n,
               step.failed.load() ? fmt::format(", {} failed", step.failed.load()) : std::string{});
  };
  for (std::size_t i = 0; i < n; ++i) {
    // Bound the handshakes in flight so the listen backlog is never the bottleneck.
    while (i - step.playing.load() - step.failed.load() >= kMaxConnectsInFlight) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      progress(false);
      if (Clock::now() - t_connect > std::chrono::seconds(120)) break;
    }
    viewers.push_back(std::make_shared<Viewer>(ioc, step, ep, samples));
    viewers.back()->start(play);
  }
  wait_until(
      [&] {
        progress(false);
        return step.playing.load() + step.failed.load() >= n;
      },
      std::chrono::seconds(60));
  progress(true);
  res.connected = step.playing.load();
  res.failed = n - res.connected;
  fmt::print(stderr, "{} of {} viewers playing after {:.1f} s; measuring {} s...\n", res.connected, n,
             ms_between(t_connect, Clock::now()) / 1000.0, o.seconds);

  // Let every viewer's stream settle for a moment (the last ones just started).
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  const MetricsSnapshot m0 = read_metrics(ioc, ep);
  const ProcSample p0 = sample_process(server);
  const double c0 = self_cpu_s();
  const std::size_t closed_before = step.closed_by_server.load();
  const auto w0 = Clock::now();
  step.measuring.store(true, std::memory_order_release);
  const auto window = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.seconds));
  while (Clock::now() - w0 < window) {
    std::this_thread::sleep_for(std::chrono::milliseconds(std::min<long>(
        1000, std::max<long>(1, static_cast<long>(std::chrono::duration<double, std::milli>(window - (Clock::now() - w0)).count())))));
    const double elapsed = ms_between(w0, Clock::now()) / 1000.0;
    if (elapsed < o.seconds) fmt::print(stderr, "  {:.0f}/{:.0f} s\n", elapsed, o.seconds);
  }
  step.measuring.store(false, std::memory_order_release);
  const auto w1 = Clock::now();
  const ProcSample p1 = sample_process(server);
  const double c1 = self_cpu_s();
  const MetricsSnapshot m1 = read_metrics(ioc, ep);
  res.window_s = ms_between(w0, w1) / 1000.0;
  res.closed_by_server = step.closed_by_server.load() - closed_before;

  fmt::print(stderr, "closing {} viewers...\n", n);
  for (auto& v : viewers) v->close();
  if (!wait_until([&] { return step.finished.load() >= n; }, std::chrono::seconds(20))) {
    res.unclosed = n - step.finished.load();
    for (auto& v : viewers) v->force_close();
    wait_until([&] { return step.finished.load() >= n; }, std::chrono::seconds(10));
  }

  std::vector<float> lateness, jitter;
  lateness.reserve(samples * res.connected);
  jitter.reserve(samples * res.connected);
  std::uint64_t frames = 0, bytes = 0, keyframes = 0, keyframe_bytes = 0;
  for (auto& v : viewers) {
    ViewerStats s = v->take_stats();
    frames += s.frames;
    bytes += s.bytes;
    keyframes += s.keyframes;
    keyframe_bytes += s.keyframe_bytes;
    res.gaps += s.index_gaps;
    lateness.insert(lateness.end(), s.lateness_ms.begin(), s.lateness_ms.end());
    if (!s.lateness_ms.empty()) {
      const float least = *std::min_element(s.lateness_ms.begin(), s.lateness_ms.end());
      for (const float x : s.lateness_ms) jitter.push_back(x - least);
    }
    if (res.first_error.empty() && !s.error.empty() && !s.playing) res.first_error = s.error;
  }
  viewers.clear();
  res.frames_per_s = static_cast<double>(frames) / res.window_s;
  res.expected_per_s = static_cast<double>(res.connected) * o.fps;
  res.lateness = summarize(lateness);
  res.jitter = summarize(jitter);
  res.bytes_per_frame = frames ? static_cast<double>(bytes) / static_cast<double>(frames) : 0;
  res.bytes_per_keyframe = keyframes ? static_cast<double>(keyframe_bytes) / static_cast<double>(keyframes) : 0;
  res.bytes_per_delta = frames > keyframes ? static_cast<double>(bytes - keyframe_bytes) / static_cast<double>(frames - keyframes) : 0;
  res.bytes_per_s_per_viewer = res.connected ? static_cast<double>(bytes) / res.window_s / static_cast<double>(res.connected) : 0;
  res.server_cpu_s = p1.cpu_s - p0.cpu_s;
  res.server_cpu_pct = 100.0 * res.server_cpu_s / res.window_s;
  res.client_cpu_pct = 100.0 * (c1 - c0) / res.window_s;
  res.rss_mb = p1.rss_mb;
  res.hwm_mb = p1.hwm_mb;
  if (m0.ok && m1.ok) {
    res.dropped = m1.frames_dropped - m0.frames_dropped;
    res.sent = m1.frames_sent - m0.frames_sent;
    res.closed_lagging = m1.closed_lagging - m0.closed_lagging;
  }
  return res;
}

// One load step with the Node client (bench/peer/viewer_client.mjs) as the viewers: it prints one line of JSON
// with its window's frames, lateness and the server's CPU seconds.
StepResult node_step(const Options& o, unsigned short port, const Clip& clip, pid_t server, std::size_t n, double ahead_ms) {
  StepResult res;
  res.viewers = n;
  res.ahead_ms = ahead_ms;
  const std::string command = fmt::format("'{}' '{}' {} '{}' {} {} {} {} {}", o.node, FAYIN_NODE_CLIENT_SCRIPT, port, session_cookie(),
                                          clip.id, n, o.seconds, ahead_ms, server);
  fmt::print(stderr, "node client: {} viewers for {} s...\n", n, o.seconds);
  FILE* p = popen(command.c_str(), "r");
  if (!p) throw std::runtime_error(fmt::format("node client: {}", std::strerror(errno)));
  std::string out;
  char buf[4096];
  while (const std::size_t got = std::fread(buf, 1, sizeof buf, p)) out.append(buf, got);
  const int status = pclose(p);
  const json r = json::parse(out.substr(out.rfind('{') == std::string::npos ? 0 : out.rfind('{')), nullptr, false);
  if (status != 0 || r.is_discarded() || !r.is_object())
    throw std::runtime_error(
        fmt::format("node client ({}) exited with status {}: {}", FAYIN_NODE_CLIENT_SCRIPT, status, out.substr(0, 400)));
  res.connected = r.value("playing", std::size_t{0});
  res.failed = n - res.connected;
  res.window_s = r.value("window_s", 0.0);
  res.frames_per_s = r.value("frames_per_s", 0.0);
  res.expected_per_s = static_cast<double>(res.connected) * o.fps;
  res.lateness.count = r.value("frames", std::size_t{0});
  res.lateness.p50 = r.value("p50_ms", 0.0);
  res.lateness.p99 = r.value("p99_ms", 0.0);
  res.lateness.max = r.value("max_ms", 0.0);
  res.server_cpu_s = r.value("server_cpu_s", 0.0);
  res.server_cpu_pct = res.window_s > 0 ? 100.0 * res.server_cpu_s / res.window_s : 0.0;
  return res;
}

// The ahead column: fayin's ahead_ms, "-" for the peer (which sends every frame alone).
std::string ahead_label(const StepResult& r) { return r.server == "fayin" ? fmt::format("{}", r.ahead_ms) : std::string("-"); }

void print_step(const StepResult& r, const Options& o) {
  auto metric = [](double v) { return v < 0 ? std::string("n/a") : fmt::format("{:.0f}", v); };
  fmt::print("{}: N = {} viewers, {:.2f} s window, clip at {} fps, speed 1, loop{}\n", r.server, r.viewers, r.window_s, o.fps,
             r.server == "fayin" ? fmt::format(", ahead_ms {}", r.ahead_ms) : std::string{});
  fmt::print("  viewers connected (playing)   {} of {}{}\n", r.connected, r.viewers,
             r.failed ? fmt::format("  ({} failed; first: {})", r.failed, r.first_error) : std::string{});
  fmt::print("  frames delivered /s (total)   {:.1f}\n", r.frames_per_s);
  fmt::print("  expected frames /s (N x fps)  {:.1f}   ({:.2f}% delivered)\n", r.expected_per_s,
             r.expected_per_s > 0 ? 100.0 * r.frames_per_s / r.expected_per_s : 0.0);
  fmt::print("  lateness ms p50 / p99 / max   {:.2f} / {:.2f} / {:.2f}   ({} frames; {:.2f}% over 20 ms late)\n", r.lateness.p50,
             r.lateness.p99, r.lateness.max, r.lateness.count,
             r.lateness.count ? 100.0 * static_cast<double>(r.lateness.over_20ms) / static_cast<double>(r.lateness.count) : 0.0);
  fmt::print("  jitter ms p50 / p99 / max     {:.2f} / {:.2f} / {:.2f}   (lateness minus each viewer's least)\n", r.jitter.p50,
             r.jitter.p99, r.jitter.max);
  fmt::print("  bytes per frame (mean)        {:.0f}   (keyframes {:.0f}, deltas {:.0f})\n", r.bytes_per_frame, r.bytes_per_keyframe,
             r.bytes_per_delta);
  fmt::print("  bytes /s per viewer           {:.0f}   ({:.2f} MB/s total)\n", r.bytes_per_s_per_viewer,
             r.bytes_per_s_per_viewer * static_cast<double>(r.connected) / 1e6);
  fmt::print("  server CPU (% of one core)    {:.1f}   (bench client: {:.1f})\n", r.server_cpu_pct, r.client_cpu_pct);
  fmt::print("  server RSS MB now / peak      {:.1f} / {:.1f}\n", r.rss_mb, r.hwm_mb);
  fmt::print("  frames sent (server metric)   {}\n", metric(r.sent));
  fmt::print("  frames dropped (metric delta) {}   (index gaps seen by viewers over the whole step: {})\n", metric(r.dropped), r.gaps);
  fmt::print("  viewers closed by the server  {}   (lagging metric delta: {})\n", r.closed_by_server, metric(r.closed_lagging));
  if (r.unclosed) fmt::print("  viewers not closed within 20 s of the close frame: {}\n", r.unclosed);
  fmt::print("\n");
  std::fflush(stdout);
}

void print_table(const std::vector<StepResult>& results) {
  fmt::print("{:>6} {:>5} {:>6} {:>6} {:>10} {:>10} {:>8} {:>8} {:>8} {:>8} {:>10} {:>7} {:>7} {:>7} {:>8} {:>7}\n", "server", "ahead", "N",
             "conn", "frames/s", "expected", "p50 ms", "p99 ms", "max ms", "B/frame", "B/s/viewer", "srvCPU%", "RSS MB", "cliCPU%",
             "dropped", "closed");
  for (const auto& r : results)
    fmt::print(
        "{:>6} {:>5} {:>6} {:>6} {:>10.1f} {:>10.1f} {:>8.2f} {:>8.2f} {:>8.2f} {:>8.0f} {:>10.0f} {:>7.1f} {:>7.1f} {:>7.1f} {:>8} "
        "{:>7}\n",
        r.server, ahead_label(r), r.viewers, r.connected, r.frames_per_s, r.expected_per_s, r.lateness.p50, r.lateness.p99, r.lateness.max,
        r.bytes_per_frame, r.bytes_per_s_per_viewer, r.server_cpu_pct, r.rss_mb, r.client_cpu_pct,
        r.dropped < 0 ? std::string("n/a") : fmt::format("{:.0f}", r.dropped), r.closed_by_server);
}

// fayin and the peer side by side: server CPU per delivered frame is the figure issue 21 compares.
void print_comparison(const std::vector<StepResult>& results) {
  fmt::print("\nside by side (same client, same recorded frames; CPU over the window):\n");
  fmt::print("{:>6} {:>6} {:>5} {:>10} {:>10} {:>8} {:>8} {:>8} {:>9} {:>8} {:>12}\n", "N", "server", "ahead", "frames/s", "expected",
             "p50 ms", "p99 ms", "max ms", "window s", "CPU s", "CPU us/frame");
  auto per_frame_us = [](const StepResult& r) {
    const double delivered = r.frames_per_s * r.window_s;
    return delivered > 0 ? 1e6 * r.server_cpu_s / delivered : 0.0;
  };
  for (const auto& r : results)
    fmt::print("{:>6} {:>6} {:>5} {:>10.1f} {:>10.1f} {:>8.2f} {:>8.2f} {:>8.2f} {:>9.2f} {:>8.2f} {:>12.2f}\n", r.viewers, r.server,
               ahead_label(r), r.frames_per_s, r.expected_per_s, r.lateness.p50, r.lateness.p99, r.lateness.max, r.window_s, r.server_cpu_s,
               per_frame_us(r));
  for (const StepResult& f : results) {
    if (f.server != "fayin") continue;
    const auto p =
        std::find_if(results.begin(), results.end(), [&](const StepResult& r) { return r.server == "peer" && r.viewers == f.viewers; });
    if (p != results.end() && per_frame_us(f) > 0 && per_frame_us(*p) > 0)
      fmt::print("N = {}, ahead_ms {}: fayin's CPU per delivered frame is {:.2f} of the peer's\n", f.viewers, f.ahead_ms,
                 per_frame_us(f) / per_frame_us(*p));
  }
}

void raise_nofile(std::size_t need) {
  rlimit rl{};
  if (getrlimit(RLIMIT_NOFILE, &rl) != 0) return;
  const rlim_t before = rl.rlim_cur;
  rl.rlim_cur = rl.rlim_max;
  setrlimit(RLIMIT_NOFILE, &rl);
  getrlimit(RLIMIT_NOFILE, &rl);
  fmt::print(stderr, "RLIMIT_NOFILE soft {} -> {} (hard {})\n", before, rl.rlim_cur, rl.rlim_max);
  if (rl.rlim_cur != RLIM_INFINITY && rl.rlim_cur < need + 64)
    fmt::print(stderr, "warning: {} descriptors may not be enough for {} viewers\n", rl.rlim_cur, need);
}

// The server asks for a session (docs/accounts.md): a teacher "bench" is added to its store with
// `fayin user add --password-stdin` and signed in; session_cookie() holds the result.
std::expected<void, std::string> sign_in(net::io_context& ioc, tcp::endpoint ep, const Options& o, const std::string& db) {
  constexpr std::string_view kPassword = "fayin stream bench password";
  const std::string command = fmt::format("'{}' user add --role teacher bench --password-stdin --db '{}' >/dev/null", o.fayin, db);
  FILE* add = popen(command.c_str(), "w");
  if (!add) return std::unexpected(fmt::format("fayin user add: {}", std::strerror(errno)));
  fmt::print(add, "{}\n", kPassword);
  if (const int status = pclose(add); status != 0) return std::unexpected(fmt::format("fayin user add bench: exit status {}", status));
  const HttpResult r =
      http_call(ioc, ep, bhttp::verb::post, "/api/v1/session", nlohmann::json{{"name", "bench"}, {"password", kPassword}}.dump());
  if (r.status != 201 || r.set_cookie.empty()) return std::unexpected(fmt::format("sign-in as bench failed: {}", describe(r)));
  session_cookie() = r.set_cookie.substr(0, r.set_cookie.find(';'));
  return {};
}

int run(const Options& o) {
  std::signal(SIGPIPE, SIG_IGN);
  const std::size_t max_n = *std::max_element(o.viewers.begin(), o.viewers.end());
  raise_nofile(max_n);  // before spawning: the server inherits the limit

  double load[3] = {0, 0, 0};
  if (getloadavg(load, 3) != 3) load[0] = load[1] = load[2] = -1;
  fmt::print("fayin_stream_bench: server {}; viewers {}; {} s each; text \"{}\" at {} fps; client threads {}, server threads {}\n", o.fayin,
             fmt::join(o.viewers, ","), o.seconds, o.text, o.fps, o.threads, o.server_threads);
  fmt::print("machine: {} cores online, load average at start {:.2f} {:.2f} {:.2f}\n\n", sysconf(_SC_NPROCESSORS_ONLN), load[0], load[1],
             load[2]);
  std::fflush(stdout);

  TempDir dir;
  ServerProcess server(o, dir.path());
  const auto t_spawn = Clock::now();
  const auto port = server.wait_listening(std::chrono::seconds(60));
  if (!port) {
    fmt::print("server did not report listening within 60 s ({}); its log:\n{}\n", server.exited() ? "it exited" : "timeout",
               tail_of_file(server.log_path(), 4000));
    fmt::print("server {}\n", server.stop());
    return 1;
  }
  fmt::print("server pid {} listening on 127.0.0.1:{} after {:.0f} ms\n\n", server.pid(), *port, ms_between(t_spawn, Clock::now()));
  std::fflush(stdout);
  const tcp::endpoint ep(net::ip::make_address_v4("127.0.0.1"), *port);

  net::io_context ioc(o.threads);
  auto guard = net::make_work_guard(ioc);
  std::vector<std::thread> threads;
  for (int i = 0; i < o.threads; ++i) threads.emplace_back([&ioc] { ioc.run(); });
  if (auto signed_in = sign_in(ioc, ep, o, server.db()); !signed_in) {
    fmt::print("{}\n", signed_in.error());
    guard.reset();
    for (auto& t : threads) t.join();
    fmt::print("server {}\n", server.stop());
    return 1;
  }

  int rc = 0;
  try {
    if (!latency_phase(ioc, ep, o)) rc = 1;

    const auto t0 = Clock::now();
    const HttpResult r = http_call(ioc, ep, bhttp::verb::post, "/api/v1/clips", clip_request(o.text, o.fps));
    const auto clip = parse_clip(r);
    if (!clip) {
      fmt::print("POST /api/v1/clips for \"{}\" failed: {}\n", o.text, describe(r));
      rc = 1;
    } else {
      fmt::print("load clip \"{}\": id {}, {} frames ({:.0f} ms), keyframe interval {}, {} vertices; POST {} in {:.1f} ms\n\n", o.text,
                 clip->id, clip->frames, clip->duration_ms, clip->keyframe_interval, clip->vertex_count, r.status,
                 ms_between(t0, Clock::now()));
      std::fflush(stdout);
      std::optional<ServerProcess> peer;
      std::optional<tcp::endpoint> peer_ep;
      if (o.peer) {
        const auto frames = record_frames(ep, *clip);
        if (!frames) throw std::runtime_error(frames.error());
        write_frames(dir.path() / "frames.bin", *frames);
        peer.emplace(std::vector<std::string>{o.node, FAYIN_PEER_SCRIPT, (dir.path() / "frames.bin").string(), fmt::format("{}", o.fps),
                                              clip->id, std::to_string(clip->keyframe_interval), std::to_string(clip->vertex_count)},
                     dir.path() / "peer.log");
        const auto peer_port = peer->wait_listening(std::chrono::seconds(30));
        if (!peer_port)
          throw std::runtime_error(
              fmt::format("the Node peer did not listen ({}): {}", FAYIN_PEER_SCRIPT, tail_of_file(peer->log_path(), 2000)));
        peer_ep = tcp::endpoint(net::ip::make_address_v4("127.0.0.1"), *peer_port);
        fmt::print("peer: node {} pid {} on 127.0.0.1:{}, serving the {} recorded frames\n\n", FAYIN_PEER_SCRIPT, peer->pid(), *peer_port,
                   frames->size());
        std::fflush(stdout);
      }
      std::vector<StepResult> results;
      for (const std::size_t n : o.viewers) {
        if (server.exited() || (peer && peer->exited())) {
          fmt::print("a server exited; stopping\n");
          rc = 1;
          break;
        }
        for (const double ahead : o.ahead_ms) {
          results.push_back(o.node_client ? node_step(o, *port, *clip, server.pid(), n, ahead)
                                          : load_step(ioc, ep, o, *clip, server.pid(), n, ahead));
          print_step(results.back(), o);
        }
        if (!peer) continue;
        results.push_back(o.node_client ? node_step(o, peer_ep->port(), *clip, peer->pid(), n, 0.0)
                                        : load_step(ioc, *peer_ep, o, *clip, peer->pid(), n, 0.0));
        results.back().server = "peer";
        print_step(results.back(), o);
      }
      if (!results.empty()) print_table(results);
      if (peer && !results.empty()) print_comparison(results);
      if (peer) fmt::print("\npeer {}\n", peer->stop());
    }
  } catch (const std::exception& e) {
    fmt::print("error: {}\n", e.what());
    rc = 1;
  }

  guard.reset();
  ioc.stop();
  for (auto& t : threads) t.join();
  const std::string status = server.stop();
  fmt::print("\nserver {}\n", status);
  if (status.find("status 0") == std::string::npos) {
    fmt::print("server log tail:\n{}\n", tail_of_file(server.log_path(), 2000));
    rc = 1;
  }
  return rc;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(parse_options(argc, argv));
  } catch (const std::exception& e) {
    fmt::print(stderr, "fayin_stream_bench: {}\n", e.what());
    return 1;
  }
}
