#include "server_fixture.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <boost/beast/core.hpp>
#include <boost/beast/ssl.hpp>
#include <boost/beast/websocket.hpp>
#include <boost/beast/websocket/ssl.hpp>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "http/json_body.hpp"
#include "http/upgrade.hpp"

namespace fayin::http::testing {
namespace fs = std::filesystem;
namespace beast = boost::beast;
namespace websocket = beast::websocket;

namespace {

fs::path unique_dir(std::string_view what) {
  static std::atomic<int> counter{0};
  return fs::temp_directory_path() / fmt::format("fayin_http_{}_{}_{}", what, ::getpid(), counter++);
}

void write_file(const fs::path& path, std::string_view text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << text;
}

// The test's stand-in for ws/: accepts the hand-over and echoes every message back.
template <class Stream>
class EchoSession : public std::enable_shared_from_this<EchoSession<Stream>> {
 public:
  explicit EchoSession(Stream&& stream) : ws_(std::move(stream)) {}
  void run(HttpRequest request) {
    ws_.read_message_max(64 * 1024);
    ws_.async_accept(request, [self = this->shared_from_this()](beast::error_code ec) {
      if (!ec) self->do_read();
    });
  }

 private:
  void do_read() {
    ws_.async_read(buffer_, [self = this->shared_from_this()](beast::error_code ec, std::size_t) {
      if (ec) return;
      self->ws_.text(self->ws_.got_text());
      self->ws_.async_write(self->buffer_.data(), [self](beast::error_code write_ec, std::size_t) {
        if (write_ec) return;
        self->buffer_.consume(self->buffer_.size());
        self->do_read();
      });
    });
  }

  websocket::stream<Stream> ws_;
  beast::flat_buffer buffer_;
};

WebSocketHandlers echo_handlers() {
  WebSocketHandlers handlers;
  handlers.plain = [](beast::tcp_stream&& stream, HttpRequest&& request) {
    std::make_shared<EchoSession<beast::tcp_stream>>(std::move(stream))->run(std::move(request));
  };
  handlers.tls = [](beast::ssl_stream<beast::tcp_stream>&& stream, HttpRequest&& request) {
    std::make_shared<EchoSession<beast::ssl_stream<beast::tcp_stream>>>(std::move(stream))->run(std::move(request));
  };
  return handlers;
}

ApiResponse json_ok(const nlohmann::json& body) {
  return ApiResponse{.status = 200, .content_type = "application/json", .body = body.dump(), .headers = {}};
}

}  // namespace

Limits short_limits() {
  Limits limits;
  limits.handshake_timeout = std::chrono::milliseconds(500);
  limits.request_timeout = std::chrono::seconds(1);
  limits.idle_timeout = std::chrono::milliseconds(500);
  limits.shutdown_grace = std::chrono::seconds(3);
  return limits;
}

std::optional<TlsFiles> test_certificate() {
  static const std::optional<TlsFiles> files = []() -> std::optional<TlsFiles> {
    const fs::path dir = unique_dir("tls");
    fs::create_directories(dir);
    const TlsFiles made{.certificate_chain = dir / "cert.pem", .private_key = dir / "key.pem"};
    const std::string command = fmt::format(
        "openssl req -x509 -newkey rsa:2048 -nodes -days 1 -subj /CN=127.0.0.1 -keyout '{}' -out '{}' "
        ">/dev/null 2>&1",
        made.private_key.string(), made.certificate_chain.string());
    if (std::system(command.c_str()) != 0) return std::nullopt;
    return made;
  }();
  return files;
}

TestServer::TestServer(Limits limits, std::optional<TlsFiles> tls) : root_(unique_dir("web")) {
  make_web_dir();
  add_routes();
  ServerOptions options;
  options.host = "127.0.0.1";
  options.port = 0;
  options.threads = 2;
  options.web_dir = web_dir_;
  options.limits = limits;
  options.tls = std::move(tls);
  server_ = std::make_unique<Server>(options, router_, metrics_, echo_handlers());
  server_->on_shutdown([this] { hook_called_ = true; });
  const auto started = server_->start();
  if (!started) throw std::runtime_error("test server: " + started.error());
  run_ = std::async(std::launch::async, [this] { server_->run(); });
}

TestServer::~TestServer() {
  stop_and_wait();
  {
    const std::lock_guard lock(helpers_mutex_);
    for (auto& helper : helpers_) helper.join();
  }
  server_.reset();
  std::error_code ignored;
  fs::remove_all(root_, ignored);
}

bool TestServer::stop_and_wait(std::chrono::milliseconds timeout) {
  server_->stop();
  return run_.wait_for(timeout) == std::future_status::ready;
}

bool TestServer::stopped() const { return run_.wait_for(std::chrono::seconds(0)) == std::future_status::ready; }

void TestServer::make_web_dir() {
  web_dir_ = root_ / "web";
  write_file(root_ / "CMakeLists.txt", "SECRET");
  write_file(web_dir_ / "index.html", "<!doctype html><title>fayin</title>");
  write_file(web_dir_ / "js" / "page_head.js", std::string("const kImportMap = '") + kTestImportMap + "';\n");
  write_file(web_dir_ / "js" / "app.js", "import { lib } from 'lib';\nimport { part } from 'lib/addons/part.js';\n");
  write_file(web_dir_ / "css" / "style.css", "body {}");
  write_file(web_dir_ / "node_modules" / "lib" / "main.js", "export * from './dep.js';\n");
  write_file(web_dir_ / "node_modules" / "lib" / "dep.js", "export const dep = 1;\n");
  write_file(web_dir_ / "node_modules" / "lib" / "addons" / "part.js", "import { x } from '../util/x.js';\n");
  write_file(web_dir_ / "node_modules" / "lib" / "addons" / "unused.js", "export {};\n");
  write_file(web_dir_ / "node_modules" / "lib" / "util" / "x.js", "export const x = 1;\n");
  write_file(web_dir_ / "node_modules" / "lib" / "package.json", "{}");
  for (const char* name : {"README.md", "package.json", "package-lock.json", "data.json", "a.wasm", "img.png", "notes.txt"})
    write_file(web_dir_ / name, fmt::format("contents of {}", name));
  write_file(web_dir_ / ".env", "SECRET");
  write_file(web_dir_ / "sub" / "inner.txt", "inner");
  write_file(web_dir_ / "api" / "v1" / "file.txt", "not served: /api/ is the API's");
}

void TestServer::add_routes() {
  router_.add("GET", "/api/v1/hello", "greets", [](const ApiRequest&, Respond respond) { respond(json_ok({{"hello", "world"}})); });
  router_.add("GET", "/api/v1/items/{id}", "an item", [](const ApiRequest& request, Respond respond) {
    const auto q = request.query.find("q");
    respond(json_ok({{"id", request.params.at("id")}, {"q", q == request.query.end() ? "" : q->second}}));
  });
  router_.add("POST", "/api/v1/echo", "echoes JSON", [](const ApiRequest& request, Respond respond) {
    auto body = parse_json_body(request);
    if (!body) return respond(std::move(body.error()));
    respond(json_ok(*body));
  });
  router_.add("GET", "/api/v1/slow", "answers later", [this](const ApiRequest&, Respond respond) {
    ++slow_started_;
    const std::lock_guard lock(helpers_mutex_);
    helpers_.emplace_back([respond = std::move(respond)] {
      std::this_thread::sleep_for(kSlowResponse);
      respond(json_ok({{"slow", true}}));
    });
  });
  router_.add("GET", "/api/v1/throws", "fails",
              [](const ApiRequest&, Respond) -> void { throw std::runtime_error("test handler failure"); });
  router_.add("GET", "/api/v1/silent", "never answers", [](const ApiRequest&, Respond) {});
}

}  // namespace fayin::http::testing
