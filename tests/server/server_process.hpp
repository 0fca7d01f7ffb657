#pragma once
// A real `fayin serve` started by a test on 127.0.0.1 (port chosen by the kernel) and stopped by it, with
// small clients for HTTP and the frame stream. The server's store lives in a fresh temporary directory.
#include <sys/types.h>

#include <filesystem>
#include <string>
#include <vector>

namespace fayin::testing {

class ServerProcess;
// One server per test program, started at the first call, stopped at exit.
ServerProcess& shared_server();

class ServerProcess {
 public:
  // Starts fayin_binary() serve --listen 127.0.0.1:0 --db <tmp>/fayin.db plus extra_args and waits for its
  // "listening on" line. <tmp>/fayin.db starts as a copy of a store whose head is already bound (made once per
  // binary, beside it), so the start does not bind the head again.
  // store: serve that store instead (another server's, say; SQLite in WAL mode takes both); it is not removed.
  explicit ServerProcess(std::vector<std::string> extra_args = {}, std::filesystem::path store = {});
  ~ServerProcess();  // SIGTERM, wait, remove the directory

  unsigned short port() const { return port_; }
  const std::filesystem::path& dir() const { return dir_; }
  const std::filesystem::path& db() const { return db_; }
  bool started() const { return port_ != 0; }
  // SIGTERM and wait: the exit status (128 + signal when killed) and what it printed.
  int stop();
  // SIGKILL and wait, as a power cut or the OOM killer ends it (no shutdown, no checkpoint): the exit status
  // (128 + 9) and what it printed.
  int crash();
  // What it printed on stdout (read until "listening", the rest at stop() or crash()).
  const std::string& output() const { return output_; }
  // What it has written to stderr so far (<dir>/server.log): its structured log, one key=value line an event.
  std::string log() const;

 private:
  int end_with(int signal);

  std::filesystem::path dir_, db_;
  pid_t pid_ = -1;
  int out_fd_ = -1;
  unsigned short port_ = 0;
  std::string output_;
};

struct HttpResult {
  int status = 0;
  std::string content_type;
  std::string body;
  std::string header(const std::string&) const;
  std::vector<std::pair<std::string, std::string>> headers;
};

using Headers = std::vector<std::pair<std::string, std::string>>;

// One request on a new connection; body sent with Content-Type application/json when not empty; extra
// headers (Cookie, Origin) as given.
HttpResult http_request(unsigned short port, const std::string& method, const std::string& target, const std::string& body = "",
                        const std::string& content_type = "application/json", const Headers& headers = {});

// A staff user of role added to the server's store with `fayin user add`, signed in, its one-time password
// replaced (kTestPassword) as the first sign-in must: the "name=value" of its session cookie. Empty (and a
// test failure recorded) when a step fails.
inline constexpr const char* kTestPassword = "correct horse battery staple";
std::string sign_in_staff(const ServerProcess& server, const std::string& role, const std::string& name);

// The staff an API test signs in (as sign_in_staff does): an admin, two teachers and a rater, named
// <prefix>.admin, <prefix>.teacher, <prefix>.other and <prefix>.rater; each the "name=value" of its session cookie.
struct StaffSessions {
  std::string admin, teacher, other_teacher, rater;
};
StaffSessions sign_in_staff_of(const ServerProcess& server, const std::string& prefix);

// `fayin serve --db /nonexistent-dir/never.db` with args, which must be refused before the store is opened: exit
// status 2 and one line on stderr naming the option, args[0].
void expect_serve_refuses(const std::vector<std::string>& args);

// The headers a browser on this server's page sends with the session: Cookie and Origin.
Headers session_headers(const std::string& cookie);

// Raw bytes to the port, then whatever comes back until the server closes or timeout_ms passes.
std::string raw_exchange(unsigned short port, const std::string& bytes, int timeout_ms);

}  // namespace fayin::testing
