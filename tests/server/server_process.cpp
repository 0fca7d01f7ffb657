#include "server_process.hpp"
#include "support/paths.hpp"

#include <gtest/gtest.h>

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <regex>
#include <stdexcept>

#include "support/run_command.hpp"

namespace fayin::testing {
namespace beast = boost::beast;
namespace net = boost::asio;
using tcp = net::ip::tcp;

namespace {

// A store whose default head is already bound, its weights cached (`fayin deform` binds them as `fayin serve` does):
// made once per fayin binary, beside it, by the first server a test run starts (under an flock, so test programs
// running in parallel wait for it instead of binding too), and copied for every new server. Binding takes seconds
// under the sanitizers, and every test program (under ctest, every test) starts a server. An empty path when it
// cannot be made: the server then binds the head itself.
std::filesystem::path bound_store() {
  namespace fs = std::filesystem;
  const fs::path binary = fayin_binary();
  const fs::path store = binary.string() + ".test-store.db";
  const int lock = open((binary.string() + ".test-store.lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (lock < 0) return {};
  flock(lock, LOCK_EX);
  std::error_code ec;
  const bool current = fs::exists(store, ec) && fs::last_write_time(store, ec) >= fs::last_write_time(binary, ec);
  if (!current) {
    std::random_device rd;
    const fs::path dir = fs::temp_directory_path() / ("fayin_store_" + std::to_string(rd()));
    fs::create_directories(dir, ec);
    const fs::path db = dir / "fayin.db";
    const CommandOutput made =
        run_command(binary.string(), {"deform", "a1", "--fps", "10", "--out", (dir / "frames").string(), "--db", db.string()});
    // A WAL left beside the file would hold part of it: use the store only when the close folded it in.
    if (made.exit_code == 0 && !fs::exists(db.string() + "-wal", ec)) {
      fs::copy_file(db, store.string() + ".partial", fs::copy_options::overwrite_existing, ec);
      if (!ec) fs::rename(store.string() + ".partial", store, ec);
    }
    fs::remove_all(dir, ec);
  }
  const bool usable = fs::exists(store, ec) && fs::last_write_time(store, ec) >= fs::last_write_time(binary, ec);
  flock(lock, LOCK_UN);
  close(lock);
  return usable ? store : fs::path{};
}

}  // namespace

ServerProcess& shared_server() {
  static ServerProcess s;
  return s;
}

ServerProcess::ServerProcess(std::vector<std::string> extra_args, std::filesystem::path store) {
  std::random_device rd;
  dir_ = std::filesystem::temp_directory_path() / ("fayin_server_" + std::to_string(rd()));
  std::filesystem::create_directories(dir_);
  const bool own_store = store.empty();
  db_ = own_store ? dir_ / "fayin.db" : std::move(store);
  if (own_store) {
    std::error_code ec;
    if (const std::filesystem::path bound = bound_store(); !bound.empty()) std::filesystem::copy_file(bound, db_, ec);
  }
  int pipe_fds[2];
  if (pipe(pipe_fds) != 0) throw std::runtime_error("pipe");
  std::vector<std::string> args = {::fayin::testing::fayin_binary(),
                                   "serve",
                                   "--listen",
                                   "127.0.0.1:0",
                                   "--db",
                                   db_.string(),
                                   "--web",
                                   std::string(::fayin::testing::source_dir()) + "/web"};
  args.insert(args.end(), extra_args.begin(), extra_args.end());
  pid_ = fork();
  if (pid_ == 0) {
    prctl(PR_SET_PDEATHSIG, SIGTERM);  // a test that crashes takes its server with it
    dup2(pipe_fds[1], STDOUT_FILENO);
    const int log = open((dir_ / "server.log").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(log, STDERR_FILENO);
    close(pipe_fds[0]);
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  close(pipe_fds[1]);
  out_fd_ = pipe_fds[0];
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < deadline && port_ == 0) {
    pollfd p{out_fd_, POLLIN, 0};
    if (poll(&p, 1, 200) <= 0) continue;
    char buf[512];
    const ssize_t n = read(out_fd_, buf, sizeof buf);
    if (n <= 0) break;
    output_.append(buf, static_cast<std::size_t>(n));
    const auto at = output_.find("listening on http://127.0.0.1:");
    if (at != std::string::npos && output_.find('\n', at) != std::string::npos)
      port_ = static_cast<unsigned short>(std::stoi(output_.substr(at + 30)));
  }
}

std::string ServerProcess::log() const {
  std::ifstream in(dir_ / "server.log", std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

int ServerProcess::stop() { return end_with(SIGTERM); }

int ServerProcess::crash() { return end_with(SIGKILL); }

int ServerProcess::end_with(int signal) {
  if (pid_ <= 0) return -1;
  kill(pid_, signal);
  int status = 0;
  waitpid(pid_, &status, 0);
  pid_ = -1;
  char buf[512];
  ssize_t n;
  while ((n = read(out_fd_, buf, sizeof buf)) > 0) output_.append(buf, static_cast<std::size_t>(n));
  close(out_fd_);
  out_fd_ = -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

ServerProcess::~ServerProcess() {
  if (pid_ > 0) stop();
  std::error_code ec;
  std::filesystem::remove_all(dir_, ec);
}

std::string HttpResult::header(const std::string& name) const {
  for (const auto& [k, v] : headers)
    if (beast::iequals(k, name)) return v;
  return "";
}

HttpResult http_request(unsigned short port, const std::string& method, const std::string& target, const std::string& body,
                        const std::string& content_type, const Headers& headers) {
  net::io_context io;
  beast::tcp_stream stream(io);
  stream.expires_after(std::chrono::seconds(60));
  stream.connect(tcp::endpoint(net::ip::make_address("127.0.0.1"), port));
  beast::http::request<beast::http::string_body> req{beast::http::string_to_verb(method), target, 11};
  req.set(beast::http::field::host, "127.0.0.1");
  for (const auto& [name, value] : headers) req.set(name, value);
  if (!body.empty()) {
    req.set(beast::http::field::content_type, content_type);
    req.body() = body;
  }
  req.prepare_payload();
  beast::http::write(stream, req);
  beast::flat_buffer buffer;
  beast::http::response_parser<beast::http::string_body> parser;
  parser.body_limit(64 << 20);
  beast::http::read(stream, buffer, parser);
  auto res = parser.release();
  HttpResult out;
  out.status = static_cast<int>(res.result_int());
  out.content_type = std::string(res[beast::http::field::content_type]);
  out.body = std::move(res.body());
  for (const auto& f : res) out.headers.emplace_back(std::string(f.name_string()), std::string(f.value()));
  beast::error_code ec;
  stream.socket().shutdown(tcp::socket::shutdown_both, ec);
  return out;
}

Headers session_headers(const std::string& cookie) { return {{"Cookie", cookie}, {"Origin", "http://127.0.0.1"}}; }

std::string sign_in_staff(const ServerProcess& server, const std::string& role, const std::string& name) {
  const CommandOutput added =
      run_command(::fayin::testing::fayin_binary(), {"user", "add", "--role", role, name, "--db", server.db().string()});
  std::smatch m;
  if (added.exit_code != 0 || !std::regex_search(added.out, m, std::regex("one-time password: (\\S+)"))) {
    ADD_FAILURE() << "fayin user add " << name << ": " << added.out << added.err;
    return "";
  }
  const HttpResult in =
      http_request(server.port(), "POST", "/api/v1/session", nlohmann::json{{"name", name}, {"password", m[1].str()}}.dump());
  const std::string set = in.header("Set-Cookie");
  if (in.status != 201 || set.empty()) {
    ADD_FAILURE() << "sign-in of " << name << ": " << in.status << " " << in.body;
    return "";
  }
  const std::string cookie = set.substr(0, set.find(';'));
  const HttpResult changed = http_request(server.port(), "PUT", "/api/v1/session/password",
                                          nlohmann::json{{"password", m[1].str()}, {"new_password", kTestPassword}}.dump(),
                                          "application/json", session_headers(cookie));
  if (changed.status != 200) {
    ADD_FAILURE() << "password change of " << name << ": " << changed.status << " " << changed.body;
    return "";
  }
  return cookie;
}

StaffSessions sign_in_staff_of(const ServerProcess& server, const std::string& prefix) {
  StaffSessions made;
  made.admin = sign_in_staff(server, "admin", prefix + ".admin");
  made.teacher = sign_in_staff(server, "teacher", prefix + ".teacher");
  made.other_teacher = sign_in_staff(server, "teacher", prefix + ".other");
  made.rater = sign_in_staff(server, "rater", prefix + ".rater");
  return made;
}

void expect_serve_refuses(const std::vector<std::string>& args) {
  std::vector<std::string> full = {"serve", "--db", "/nonexistent-dir/never.db"};
  full.insert(full.end(), args.begin(), args.end());
  const CommandOutput r = run_command(::fayin::testing::fayin_binary(), full);
  EXPECT_EQ(r.exit_code, 2) << args[0] << " " << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find(args[0]), std::string::npos) << r.err;
}

std::string raw_exchange(unsigned short port, const std::string& bytes, int timeout_ms) {
  net::io_context io;
  tcp::socket s(io);
  s.connect(tcp::endpoint(net::ip::make_address("127.0.0.1"), port));
  net::write(s, net::buffer(bytes));
  std::string got;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  s.non_blocking(true);
  while (std::chrono::steady_clock::now() < deadline) {
    pollfd p{s.native_handle(), POLLIN, 0};
    if (poll(&p, 1, 50) <= 0) continue;
    char buf[4096];
    beast::error_code ec;
    const std::size_t n = s.read_some(net::buffer(buf), ec);
    if (ec == net::error::would_block) continue;
    if (ec) break;
    got.append(buf, n);
  }
  return got;
}

}  // namespace fayin::testing
