#pragma once
// What the load programs (room_bench, soak) share: a `fayin serve` spawned on loopback with a fresh store, users
// added with `fayin user add --password-stdin`, a blocking HTTP request, a WebSocket on its own strand, and the
// server's CPU, RSS and open descriptors from /proc, and the option parsers' number readers. stream_bench takes the
// /proc part and the readers (its server launcher and its HTTP calls are asynchronous, for the first-frame timings,
// so they stay its own).
#include <fmt/format.h>
#include <boost/asio/connect.hpp>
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

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

extern char** environ;

namespace fayin::bench {

namespace net = boost::asio;
namespace beast = boost::beast;
namespace bhttp = boost::beast::http;
namespace websocket = boost::beast::websocket;
using tcp = boost::asio::ip::tcp;
using json = nlohmann::json;

// ---------------------------------------------------------------------------------------------- /proc

struct ProcSample {
  double cpu_s = 0;     // utime + stime
  double rss_mb = 0;    // VmRSS = anon_mb + file_mb + shmem_mb
  double hwm_mb = 0;    // VmHWM
  double anon_mb = 0;   // RssAnon: the heap and thread stacks
  double file_mb = 0;   // RssFile: mapped files (the binary, libraries, Mesa's drivers)
  double shmem_mb = 0;  // RssShmem: shared memory (SQLite's -shm index of the WAL)
};

// The whole of s as a number (std::stod, nothing left over), or nothing: the option parsers' one reader.
inline std::optional<double> whole_number(const std::string& s) {
  try {
    std::size_t used = 0;
    const double v = std::stod(s, &used);
    if (used != s.size()) return std::nullopt;
    return v;
  } catch (const std::exception&) { return std::nullopt; }
}

// The option parsers' readers of an option's value: a number, or a whole number in [lo, hi]. Anything else goes
// to the program's usage() with a message naming the option; usage prints it and exits, so they return a value.
using Usage = void (*)(const std::string& error);
inline double number_option(const std::string& option, const std::string& value, Usage usage) {
  const std::optional<double> v = whole_number(value);
  if (!v) usage(fmt::format("{}: '{}' is not a number", option, value));
  return v.value_or(0);
}
inline std::size_t whole_option(const std::string& option, const std::string& value, std::size_t lo, std::size_t hi, Usage usage) {
  const double v = number_option(option, value, usage);
  if (v != std::floor(v) || v < static_cast<double>(lo) || v > static_cast<double>(hi))
    usage(fmt::format("{}: must be {}-{}", option, lo, hi));
  return static_cast<std::size_t>(v);
}

inline ProcSample sample_process(pid_t pid) {
  ProcSample s;
  std::ifstream stat(fmt::format("/proc/{}/stat", pid));
  std::string line;
  std::getline(stat, line);
  if (const auto paren = line.rfind(')'); paren != std::string::npos) {
    // Fields after "(comm)": state(3) ... utime(14) stime(15).
    std::istringstream fields(line.substr(paren + 2));
    std::vector<std::string> f;
    std::string tok;
    while (fields >> tok && f.size() < 13) f.push_back(tok);
    if (f.size() == 13) s.cpu_s = (std::stod(f[11]) + std::stod(f[12])) / static_cast<double>(sysconf(_SC_CLK_TCK));
  }
  std::ifstream status(fmt::format("/proc/{}/status", pid));
  while (std::getline(status, line)) {
    if (line.starts_with("VmRSS:")) s.rss_mb = std::stod(line.substr(6)) / 1024.0;
    if (line.starts_with("VmHWM:")) s.hwm_mb = std::stod(line.substr(6)) / 1024.0;
    if (line.starts_with("RssAnon:")) s.anon_mb = std::stod(line.substr(8)) / 1024.0;
    if (line.starts_with("RssFile:")) s.file_mb = std::stod(line.substr(8)) / 1024.0;
    if (line.starts_with("RssShmem:")) s.shmem_mb = std::stod(line.substr(9)) / 1024.0;
  }
  return s;
}

// The process's open file descriptors (entries of /proc/PID/fd); -1 when it cannot be read.
inline int open_fds(pid_t pid) {
  std::error_code ec;
  int n = 0;
  for (std::filesystem::directory_iterator it(fmt::format("/proc/{}/fd", pid), ec), end; !ec && it != end; it.increment(ec)) ++n;
  return ec ? -1 : n;
}

inline double self_cpu_s() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  const auto secs = [](const timeval& tv) { return static_cast<double>(tv.tv_sec) + static_cast<double>(tv.tv_usec) / 1e6; };
  return secs(ru.ru_utime) + secs(ru.ru_stime);
}

// The soft limit of open files raised to the hard one (before spawning: the server inherits it).
inline void raise_nofile() {
  rlimit rl{};
  if (getrlimit(RLIMIT_NOFILE, &rl) != 0) return;
  rl.rlim_cur = rl.rlim_max;
  setrlimit(RLIMIT_NOFILE, &rl);
}

// ---------------------------------------------------------------------------------------------- the server

// `fayin serve --listen 127.0.0.1:0 --db <tmp>/bench.db` plus extra_args, in a temporary directory named for the
// program (removed at the end); its stderr goes to <tmp>/server.log. Waits for the "listening on" line.
class Server {
 public:
  Server(const std::string& fayin, const std::string& program, const std::vector<std::string>& extra_args) {
    std::string dir = (std::filesystem::temp_directory_path() / (program + ".XXXXXX")).string();
    if (!mkdtemp(dir.data())) throw std::runtime_error(fmt::format("mkdtemp: {}", std::strerror(errno)));
    dir_ = dir;
    db_ = (dir_ / "bench.db").string();
    int fds[2];
    if (pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error("pipe");
    std::vector<std::string> args = {fayin, "serve", "--listen", "127.0.0.1:0", "--db", db_};
    args.insert(args.end(), extra_args.begin(), extra_args.end());
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_adddup2(&actions, fds[1], 1);
    const std::string log = log_path().string();
    posix_spawn_file_actions_addopen(&actions, 2, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int rc = posix_spawn(&pid_, fayin.c_str(), &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    close(fds[1]);
    if (rc != 0) throw std::runtime_error(fmt::format("spawning {}: {}", fayin, std::strerror(rc)));
    out_ = fds[0];
    std::string got;
    char buf[512];
    for (;;) {
      const ssize_t n = read(out_, buf, sizeof buf);
      if (n <= 0) throw std::runtime_error("the server exited before listening; see " + log);
      got.append(buf, static_cast<std::size_t>(n));
      constexpr std::string_view kPrefix = "listening on http://127.0.0.1:";
      if (const auto at = got.find(kPrefix); at != std::string::npos && got.find('\n', at) != std::string::npos) {
        port_ = static_cast<unsigned short>(std::stoi(got.substr(at + kPrefix.size())));
        break;
      }
    }
    // The rest of its stdout is read until it closes, into <tmp>/server.stdout: a pipe nobody reads fills at 64 kB
    // and then blocks the server's next write, holding its logger's lock, and with it every thread that logs (a soak
    // froze so after 29 minutes of stdout lines).
    drain_ = std::thread([fd = out_, path = (dir_ / "server.stdout").string()] {
      std::ofstream copy(path);
      char chunk[4096];
      for (ssize_t n; (n = read(fd, chunk, sizeof chunk)) > 0;) copy.write(chunk, n);
    });
  }
  ~Server() {
    stop();
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  // SIGTERM and wait; the exit status (128 + signal when killed).
  int stop() {
    if (pid_ <= 0) return status_;
    kill(pid_, SIGTERM);
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = -1;
    end_drain();
    status_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    return status_;
  }
  // True when the server has exited by itself (reaps it).
  bool exited() {
    if (pid_ <= 0) return true;
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) != pid_) return false;
    pid_ = -1;
    end_drain();
    status_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    return true;
  }
  pid_t pid() const { return pid_; }
  unsigned short port() const { return port_; }
  const std::string& db() const { return db_; }
  std::filesystem::path log_path() const { return dir_ / "server.log"; }

 private:
  // The server has exited, so its stdout is closed: the drain reads to the end and stops.
  void end_drain() {
    if (drain_.joinable()) drain_.join();
    if (out_ >= 0) close(out_);
    out_ = -1;
  }

  std::filesystem::path dir_;
  std::string db_;
  pid_t pid_ = -1;
  int out_ = -1;
  std::thread drain_;
  unsigned short port_ = 0;
  int status_ = -1;
};

// A user of role with this password, added to the store by `fayin user add --password-stdin` (no first-sign-in
// password change then).
inline void add_user(const std::string& fayin, const std::string& db, const std::string& role, const std::string& name,
                     std::string_view password) {
  FILE* add = popen(fmt::format("'{}' user add --role {} {} --password-stdin --db '{}' >/dev/null", fayin, role, name, db).c_str(), "w");
  if (!add) throw std::runtime_error(fmt::format("fayin user add {}: {}", name, std::strerror(errno)));
  fmt::print(add, "{}\n", password);
  if (pclose(add) != 0) throw std::runtime_error(fmt::format("fayin user add {} failed", name));
}

// ---------------------------------------------------------------------------------------------- HTTP

struct Answer {
  unsigned status = 0;
  json body;           // discarded when not JSON
  std::string cookie;  // "name=value" of a Set-Cookie
};

// One request on a new connection, blocking; throws on a connection that fails. body: JSON (null: none) sent as
// application/json, or raw bytes with content_type. cookie: also sends this server's Origin, as a page does.
// from: the local address to connect from ("": any).
inline Answer http(unsigned short port, bhttp::verb verb, const std::string& target, const json& body, const std::string& cookie,
                   const std::string& from = "", const std::string& raw_body = "", const std::string& content_type = "") {
  net::io_context io;
  beast::tcp_stream stream(io);
  stream.expires_after(std::chrono::seconds(60));
  if (!from.empty()) {
    stream.socket().open(tcp::v4());
    stream.socket().bind(tcp::endpoint(net::ip::make_address(from), 0));
  }
  stream.connect(tcp::endpoint(net::ip::make_address("127.0.0.1"), port));
  bhttp::request<bhttp::string_body> req{verb, target, 11};
  req.set(bhttp::field::host, "127.0.0.1");
  if (!cookie.empty()) {
    req.set(bhttp::field::cookie, cookie);
    req.set(bhttp::field::origin, "http://127.0.0.1");
  }
  if (!raw_body.empty()) {
    req.set(bhttp::field::content_type, content_type);
    req.body() = raw_body;
  } else if (!body.is_null()) {
    req.set(bhttp::field::content_type, "application/json");
    req.body() = body.dump();
  }
  req.prepare_payload();
  bhttp::write(stream, req);
  beast::flat_buffer buffer;
  bhttp::response<bhttp::string_body> res;
  bhttp::read(stream, buffer, res);
  beast::error_code ignored;
  stream.socket().shutdown(tcp::socket::shutdown_both, ignored);
  Answer a;
  a.status = res.result_int();
  a.body = json::parse(res.body(), nullptr, false);
  const std::string set(res[bhttp::field::set_cookie]);
  a.cookie = set.substr(0, set.find(';'));
  return a;
}

inline Answer expect(Answer a, unsigned status, const std::string& what) {
  if (a.status != status) throw std::runtime_error(fmt::format("{}: {} {}", what, a.status, a.body.dump()));
  return a;
}

// ---------------------------------------------------------------------------------------------- WebSocket

// One WebSocket on its own strand: connect, handshake with a cookie, read every message into on_message, and a
// write queue. on_message and on_closed run on the strand; on_closed gets the read's error (websocket::error::closed
// after a close either side began) once the socket is done.
class Socket : public std::enable_shared_from_this<Socket> {
 public:
  using OnMessage = std::function<void(bool binary, const std::string& data)>;
  using OnClosed = std::function<void(beast::error_code)>;
  Socket(net::io_context& ioc, OnMessage on_message, OnClosed on_closed = {})
      : ws_(net::make_strand(ioc)), on_message_(std::move(on_message)), on_closed_(std::move(on_closed)) {}

  void start(tcp::endpoint ep, std::string target, std::string cookie, std::function<void(bool)> on_open) {
    target_ = std::move(target);
    cookie_ = std::move(cookie);
    on_open_ = std::move(on_open);
    beast::get_lowest_layer(ws_).expires_after(std::chrono::seconds(60));
    beast::get_lowest_layer(ws_).async_connect(ep, [self = shared_from_this()](beast::error_code ec) { self->on_connect(ec); });
  }
  void send(std::string text) {
    net::post(ws_.get_executor(), [self = shared_from_this(), text = std::move(text)]() mutable {
      self->queue_.push_back(std::move(text));
      if (!self->writing_) self->write();
    });
  }
  void close() {
    net::post(ws_.get_executor(), [self = shared_from_this()] {
      if (self->closing_ || !self->ws_.is_open()) return;
      self->closing_ = true;
      self->ws_.async_close(websocket::close_code::normal, [self](beast::error_code) {});
    });
  }
  bool open() const { return open_.load(); }
  // Whether this side began the close (on the strand: in on_closed).
  bool closing() const { return closing_; }
  // The close frame's reason from the server (in on_closed).
  websocket::close_reason reason() const { return ws_.reason(); }

 private:
  void on_connect(beast::error_code ec) {
    if (ec) return on_open_(false);
    beast::error_code ignored;
    beast::get_lowest_layer(ws_).socket().set_option(tcp::no_delay(true), ignored);
    beast::get_lowest_layer(ws_).expires_never();
    ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::client));
    ws_.set_option(websocket::stream_base::decorator([cookie = cookie_](websocket::request_type& req) {
      req.set(bhttp::field::cookie, cookie);
      req.set(bhttp::field::origin, "http://127.0.0.1");
    }));
    ws_.async_handshake("127.0.0.1", target_, [self = shared_from_this()](beast::error_code hec) {
      self->open_ = !hec;
      self->on_open_(!hec);
      if (!hec) self->read();
    });
  }
  void read() {
    ws_.async_read(buffer_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      if (ec) {
        self->open_ = false;
        if (self->on_closed_) self->on_closed_(ec);
        return;
      }
      const std::string data = beast::buffers_to_string(self->buffer_.data());
      self->buffer_.consume(self->buffer_.size());
      self->on_message_(self->ws_.got_binary(), data);
      self->read();
    });
  }
  void write() {
    writing_ = true;
    ws_.text(true);
    ws_.async_write(net::buffer(queue_.front()), [self = shared_from_this()](beast::error_code ec, std::size_t) {
      self->writing_ = false;
      if (ec) return;
      self->queue_.pop_front();
      if (!self->queue_.empty()) self->write();
    });
  }

  websocket::stream<beast::tcp_stream> ws_;
  OnMessage on_message_;
  OnClosed on_closed_;
  std::function<void(bool)> on_open_;
  std::string target_, cookie_;
  beast::flat_buffer buffer_;
  std::deque<std::string> queue_;
  bool writing_ = false;
  bool closing_ = false;
  std::atomic<bool> open_{false};
};

}  // namespace fayin::bench
