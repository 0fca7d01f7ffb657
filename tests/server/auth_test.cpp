// Sign-in, sessions, users and the audit log on a real `fayin serve` (api/auth_routes.cpp, docs/accounts.md):
// the cookie's attributes, server-side sign-out, rate limits, roles, one-time passwords and the audit trail.
#include <gtest/gtest.h>
#include "support/paths.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <map>
#include <regex>

#include "../support/run_command.hpp"
#include "auth/accounts.hpp"
#include "server_process.hpp"
#include "store/database.hpp"
#include "store/default_speaker.hpp"

namespace fayin::testing {
namespace {

using nlohmann::json;

ServerProcess& server() { return shared_server(); }

// `fayin user add` on the server's store: the one-time password it prints.
std::string add_user(const std::string& role, const std::string& name) {
  CommandOutput r = run_command(::fayin::testing::fayin_binary(), {"user", "add", "--role", role, name, "--db", server().db().string()});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  std::smatch m;
  EXPECT_TRUE(std::regex_search(r.out, m, std::regex("one-time password: (\\S+)"))) << r.out;
  return m.size() > 1 ? m[1].str() : "";
}

HttpResult call(const std::string& method, const std::string& target, const std::string& body = "", const std::string& cookie = "") {
  Headers headers;
  if (!cookie.empty()) {
    headers.emplace_back("Cookie", cookie);
    headers.emplace_back("Origin", "http://127.0.0.1");  // what a browser on this server's page sends
  }
  return http_request(server().port(), method, target, body, "application/json", headers);
}

// Signs in; the "name=value" of the session cookie.
std::string sign_in(const std::string& name, const std::string& password) {
  HttpResult r = call("POST", "/api/v1/session", json{{"name", name}, {"password", password}}.dump());
  EXPECT_EQ(r.status, 201) << r.body;
  const std::string set = r.header("Set-Cookie");
  return set.substr(0, set.find(';'));
}

// Signs in with a one-time password and replaces it, as the first sign-in must; the cookie.
std::string sign_in_ready(const std::string& name, const std::string& one_time) {
  const std::string cookie = sign_in(name, one_time);
  HttpResult r = call("PUT", "/api/v1/session/password",
                      json{{"password", one_time}, {"new_password", "correct horse battery staple"}}.dump(), cookie);
  EXPECT_EQ(r.status, 200) << r.body;
  return cookie;
}

class AuthTest : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_TRUE(server().started()) << server().output(); }
};

TEST_F(AuthTest, SignInSetsAStrictCookieAndSignOutRevokesItOnTheServer) {
  const std::string password = add_user("admin", "lead.admin");
  HttpResult r = call("POST", "/api/v1/session", json{{"name", "lead.admin"}, {"password", password}}.dump());
  ASSERT_EQ(r.status, 201) << r.body;
  const std::string set = r.header("Set-Cookie");
  EXPECT_TRUE(set.starts_with("__Host-fayin_session=")) << set;
  for (const char* attribute : {"; Path=/", "; HttpOnly", "; Secure", "; SameSite=Strict"})
    EXPECT_NE(set.find(attribute), std::string::npos) << attribute << " missing: " << set;
  EXPECT_EQ(r.header("Cache-Control"), "no-store");
  const json me = json::parse(r.body);
  EXPECT_EQ(me["user"]["role"], "admin");
  EXPECT_TRUE(me["user"]["must_change_password"].get<bool>());
  const std::string cookie = set.substr(0, set.find(';'));
  const std::string token = cookie.substr(cookie.find('=') + 1);
  EXPECT_EQ(token.size(), 43u);

  EXPECT_EQ(call("GET", "/api/v1/session", "", cookie).status, 200);
  EXPECT_EQ(call("GET", "/api/v1/session").status, 401);
  EXPECT_EQ(call("GET", "/api/v1/session", "", "__Host-fayin_session=" + std::string(43, 'A')).status, 401);
  HttpResult out = call("DELETE", "/api/v1/session", "", cookie);
  EXPECT_EQ(out.status, 204);
  EXPECT_NE(out.header("Set-Cookie").find("Max-Age=0"), std::string::npos);
  // The old cookie no longer opens anything, though a client kept it.
  EXPECT_EQ(call("GET", "/api/v1/session", "", cookie).status, 401);
}

TEST_F(AuthTest, WrongPasswordsAreRefusedAlikeThenRateLimited) {
  const std::string password = add_user("teacher", "ms.wang");
  const auto attempt = [&](const std::string& name, const std::string& pw) {
    return call("POST", "/api/v1/session", json{{"name", name}, {"password", pw}}.dump());
  };
  HttpResult wrong = attempt("ms.wang", "not the password at all");
  HttpResult nobody = attempt("no.such.user", "not the password at all");
  EXPECT_EQ(wrong.status, 401);
  EXPECT_EQ(nobody.status, 401);
  EXPECT_EQ(json::parse(wrong.body)["detail"], json::parse(nobody.body)["detail"]) << "the answer must not tell which was wrong";
  for (int i = 1; i < 5; ++i) EXPECT_EQ(attempt("ms.wang", "still not the password").status, 401);
  HttpResult limited = attempt("ms.wang", password);  // the right one, but after 5 failures
  EXPECT_EQ(limited.status, 429) << limited.body;
  EXPECT_GT(std::stoi(limited.header("Retry-After")), 0);
}

TEST_F(AuthTest, RolesAreCheckedOnTheServerAndUsersGetOneTimePasswords) {
  const std::string boss = add_user("admin", "boss");
  const std::string pending = sign_in("boss", boss);
  HttpResult early = call("GET", "/api/v1/users", "", pending);
  EXPECT_EQ(early.status, 403);
  EXPECT_NE(early.body.find("password_change_required"), std::string::npos) << early.body;
  const std::string admin = sign_in_ready("boss", boss);
  const std::string teacher = sign_in_ready("mr.li", add_user("teacher", "mr.li"));
  EXPECT_EQ(call("GET", "/api/v1/users", "", teacher).status, 403);
  EXPECT_EQ(call("GET", "/api/v1/audit", "", teacher).status, 403);
  EXPECT_EQ(call("POST", "/api/v1/users", R"({"name":"x.y","role":"teacher"})", teacher).status, 403);
  EXPECT_EQ(call("GET", "/api/v1/users").status, 401);
  HttpResult users = call("GET", "/api/v1/users", "", admin);
  ASSERT_EQ(users.status, 200) << users.body;

  HttpResult made = call("POST", "/api/v1/users", R"({"name":"rater.one","role":"rater"})", admin);
  ASSERT_EQ(made.status, 201) << made.body;
  const json rater = json::parse(made.body);
  const std::string one_time = rater["one_time_password"];
  EXPECT_GE(one_time.size(), 20u);
  EXPECT_EQ(call("POST", "/api/v1/users", R"({"name":"rater.one","role":"rater"})", admin).status, 409);
  HttpResult bad = call("POST", "/api/v1/users", R"({"name":"Bad Name","role":"rater"})", admin);
  EXPECT_EQ(bad.status, 422);
  EXPECT_NE(json::parse(bad.body)["detail"].get<std::string>().find("Bad Name"), std::string::npos) << bad.body;
  EXPECT_EQ(call("POST", "/api/v1/users", R"({"name":"c.d","role":"child"})", admin).status, 422);
  HttpResult unknown = call("POST", "/api/v1/users", R"({"name":"c.d","role":"rater","colour":"red"})", admin);
  EXPECT_EQ(unknown.status, 422);
  EXPECT_NE(unknown.body.find("colour"), std::string::npos);

  // The new rater signs in with the one-time password and must change it; the change revokes its others.
  const std::string first = sign_in("rater.one", one_time);
  const std::string second = sign_in("rater.one", one_time);
  EXPECT_EQ(
      call("PUT", "/api/v1/session/password", json{{"password", "wrong"}, {"new_password", "a long new password"}}.dump(), first).status,
      403);
  EXPECT_EQ(call("PUT", "/api/v1/session/password", json{{"password", one_time}, {"new_password", one_time}}.dump(), first).status, 422);
  EXPECT_EQ(call("PUT", "/api/v1/session/password", json{{"password", one_time}, {"new_password", "short"}}.dump(), first).status, 422);
  HttpResult changed =
      call("PUT", "/api/v1/session/password", json{{"password", one_time}, {"new_password", "a long new password"}}.dump(), first);
  ASSERT_EQ(changed.status, 200) << changed.body;
  EXPECT_FALSE(json::parse(changed.body)["user"]["must_change_password"].get<bool>());
  EXPECT_EQ(call("GET", "/api/v1/session", "", first).status, 200);
  EXPECT_EQ(call("GET", "/api/v1/session", "", second).status, 401);

  // Disabling signs the user out; the last admin cannot be disabled... while another admin exists, one can.
  const std::string id = std::to_string(rater["user"]["id"].get<long>());
  EXPECT_EQ(call("PATCH", "/api/v1/users/" + id, R"({"disabled":true})", admin).status, 200);
  EXPECT_EQ(call("GET", "/api/v1/session", "", first).status, 401);
  EXPECT_EQ(call("PATCH", "/api/v1/users/999999", R"({"disabled":true})", admin).status, 404);
  EXPECT_EQ(call("PATCH", "/api/v1/users/" + id, R"({"disabled":"yes"})", admin).status, 422);
}

TEST_F(AuthTest, TheAuditLogRecordsIdsNeverNames) {
  const std::string admin = sign_in_ready("auditor", add_user("admin", "auditor"));
  call("POST", "/api/v1/session", R"({"name":"auditor","password":"wrong password here"})");
  HttpResult log = call("GET", "/api/v1/audit?limit=50", "", admin);
  ASSERT_EQ(log.status, 200) << log.body;
  const json entries = json::parse(log.body)["entries"];
  ASSERT_FALSE(entries.empty());
  bool login = false, failed = false;
  for (const json& e : entries) {
    login |= e["action"] == "login";
    failed |= e["action"] == "login_failed";
  }
  EXPECT_TRUE(login && failed) << log.body;
  EXPECT_EQ(log.body.find("auditor"), std::string::npos) << "names stay out of the audit log";
  EXPECT_EQ(call("GET", "/api/v1/audit?limit=0", "", admin).status, 400);
  EXPECT_EQ(call("GET", "/api/v1/audit?limit=x", "", admin).status, 400);
  EXPECT_EQ(call("GET", "/api/v1/audit?limit=5abc", "", admin).status, 400);
}

// Behind the proxy every connection comes from 127.0.0.1. With --trusted-proxy 127.0.0.1 the client's address is
// the last entry of X-Forwarded-For: one client's wrong codes lock out that client, not the clinic, and the audit
// log names the client. Without the option (the shared server) the header is ignored.
TEST_F(AuthTest, BehindATrustedProxyTheForwardedAddressIsTheClients) {
  ServerProcess proxied({"--trusted-proxy", "127.0.0.1"});
  ASSERT_TRUE(proxied.started()) << proxied.output();
  const auto wrong_code = [&](unsigned short port, const std::string& forwarded_for) {
    return http_request(port, "POST", "/api/v1/session/child", R"({"code":"NOTACODE1"})", "application/json",
                        {{"X-Forwarded-For", forwarded_for}});
  };
  // The attacker sends its own X-Forwarded-For first; the proxy appends the address it saw.
  for (int i = 0; i < auth::kMaxFailuresPerAddress; ++i) EXPECT_EQ(wrong_code(proxied.port(), "10.1.1.1, 198.51.100.66").status, 401);
  EXPECT_EQ(wrong_code(proxied.port(), "198.51.100.66").status, 429) << "the attacker's address is limited";
  EXPECT_EQ(wrong_code(proxied.port(), "10.1.1.1, 198.51.100.7").status, 401) << "another client is not";

  CommandOutput added =
      run_command(::fayin::testing::fayin_binary(), {"user", "add", "--role", "admin", "proxied.admin", "--db", proxied.db().string()});
  ASSERT_EQ(added.exit_code, 0) << added.err;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(added.out, m, std::regex("one-time password: (\\S+)"))) << added.out;
  HttpResult in = http_request(proxied.port(), "POST", "/api/v1/session", json{{"name", "proxied.admin"}, {"password", m[1].str()}}.dump(),
                               "application/json", {{"X-Forwarded-For", "2001:DB8::5"}});
  ASSERT_EQ(in.status, 201) << in.body;
  const std::string cookie = in.header("Set-Cookie").substr(0, in.header("Set-Cookie").find(';'));
  Headers forwarded = session_headers(cookie);
  forwarded.emplace_back("X-Forwarded-For", "198.51.100.8");
  HttpResult changed =
      http_request(proxied.port(), "PUT", "/api/v1/session/password",
                   json{{"password", m[1].str()}, {"new_password", "correct horse battery staple"}}.dump(), "application/json", forwarded);
  ASSERT_EQ(changed.status, 200) << changed.body;
  HttpResult log = http_request(proxied.port(), "GET", "/api/v1/audit?limit=5", "", "application/json", session_headers(cookie));
  ASSERT_EQ(log.status, 200) << log.body;
  std::map<std::string, std::string> address_of;
  const json entries = json::parse(log.body)["entries"];
  for (const json& e : entries) address_of.emplace(e["action"].get<std::string>(), e["address"].get<std::string>());
  EXPECT_EQ(address_of["login"], "2001:db8::5") << log.body;
  EXPECT_EQ(address_of["change_password"], "198.51.100.8") << log.body;

  // A server that trusts no proxy ignores the header: every one of them counts against 127.0.0.1. (Not the shared
  // server, whose later tests sign in from 127.0.0.1.)
  ServerProcess direct;
  ASSERT_TRUE(direct.started()) << direct.output();
  for (int i = 0; i < auth::kMaxFailuresPerAddress; ++i)
    EXPECT_EQ(wrong_code(direct.port(), "198.51.100." + std::to_string(i)).status, 401);
  EXPECT_EQ(wrong_code(direct.port(), "198.51.100.200").status, 429);
}

// The number in the first column of the first row of sql, on the store of a server (running or stopped).
std::int64_t store_count(const std::filesystem::path& db, const std::string& sql) {
  auto store = store::open_store(db);
  EXPECT_TRUE(store.has_value()) << store.error().message;
  if (!store) return -1;
  auto stmt = store->prepare(sql);
  EXPECT_TRUE(stmt.has_value()) << sql << ": " << stmt.error().message;
  if (!stmt) return -1;
  auto row = stmt->step();
  EXPECT_TRUE(row.has_value() && *row) << sql;
  return row.has_value() && *row ? stmt->integer(0) : -1;
}

// Issue 23: a wrong code used to write a login_failures row and an audit entry, each with fsyncs, under the store's
// lock. Now 500 of them from one address write nothing while the window is open and one audit entry, with the
// count, when it is closed (here by the shutdown); the lockout holds across a clean restart.
TEST_F(AuthTest, AFloodOfWrongCodesIsAuditedOnceAndStaysLockedAcrossARestart) {
  constexpr int kAttempts = 500;
  ServerProcess first;
  ASSERT_TRUE(first.started()) << first.output();
  const std::int64_t entries_before = store_count(first.db(), "SELECT count(*) FROM audit_log");
  int wrong = 0, limited = 0;
  for (int i = 0; i < kAttempts; ++i) {
    const int status = http_request(first.port(), "POST", "/api/v1/session/child", R"({"code":"NOTACODE1"})").status;
    wrong += status == 401 ? 1 : 0;
    limited += status == 429 ? 1 : 0;
  }
  EXPECT_EQ(wrong, auth::kMaxFailuresPerAddress);
  EXPECT_EQ(limited, kAttempts - auth::kMaxFailuresPerAddress);
  EXPECT_EQ(store_count(first.db(), "SELECT count(*) FROM audit_log"), entries_before) << "nothing is written while the window is open";
  EXPECT_EQ(store_count(first.db(), "SELECT count(*) FROM login_failures"), 0);

  ASSERT_EQ(first.stop(), 0) << first.output();
  EXPECT_EQ(store_count(first.db(), "SELECT count(*) FROM audit_log"), entries_before + 1);
  EXPECT_EQ(store_count(first.db(),
                        "SELECT count FROM audit_log WHERE action = 'login_failed' AND object_kind = 'child_code' AND actor_user_id = 0"
                        " AND address = '127.0.0.1'"),
            kAttempts)
      << "one entry stands for every wrong and refused attempt";
  // Kept for the next start: the address's 20, and the same 20 as the global budget's.
  EXPECT_EQ(store_count(first.db(), "SELECT count(*) FROM login_failures WHERE address = '127.0.0.1'"), auth::kMaxFailuresPerAddress);
  EXPECT_EQ(store_count(first.db(), "SELECT count(*) FROM login_failures"), 2 * auth::kMaxFailuresPerAddress);

  ServerProcess second({}, first.db());
  ASSERT_TRUE(second.started()) << second.output();
  EXPECT_EQ(store_count(first.db(), "SELECT count(*) FROM login_failures"), 0) << "taken back into memory";
  EXPECT_EQ(http_request(second.port(), "POST", "/api/v1/session/child", R"({"code":"NOTACODE1"})").status, 429)
      << "the lockout outlives a clean restart";
}

// The global budget counts failed room joins with failed codes (kind room_invite in the same budget): failed joins
// from kMaxChildCodeFailuresGlobal addresses, none over its own limit, stop joins and codes from any other address.
TEST_F(AuthTest, FailedRoomJoinsFromManyAddressesSpendTheGlobalCodeBudget) {
  ServerProcess proxied({"--trusted-proxy", "127.0.0.1"});
  ASSERT_TRUE(proxied.started()) << proxied.output();
  const auto from = [](int i) { return "198.18." + std::to_string(i / 250) + "." + std::to_string(i % 250 + 1); };
  const auto join = [&](const std::string& address) {
    return http_request(proxied.port(), "POST", "/api/v1/rooms/join", R"({"token":"not-an-invite"})", "application/json",
                        {{"X-Forwarded-For", address}});
  };
  for (int i = 0; i < auth::kMaxChildCodeFailuresGlobal; ++i) ASSERT_EQ(join(from(i)).status, 404) << "join " << i;
  const HttpResult refused = join("192.0.2.99");
  EXPECT_EQ(refused.status, 429) << refused.body;
  EXPECT_NE(refused.body.find("on this server"), std::string::npos) << refused.body;
  const HttpResult code = http_request(proxied.port(), "POST", "/api/v1/session/child", R"({"code":"NOTACODE1"})", "application/json",
                                       {{"X-Forwarded-For", "192.0.2.100"}});
  EXPECT_EQ(code.status, 429) << "codes share the budget: " << code.body;
  // A password sign-in is not a child's way in: the budget does not stop it.
  const HttpResult password = http_request(proxied.port(), "POST", "/api/v1/session", R"({"name":"nobody","password":"not the password"})",
                                           "application/json", {{"X-Forwarded-For", "192.0.2.101"}});
  EXPECT_EQ(password.status, 401) << password.body;
}

TEST_F(AuthTest, ASessionCookieFromAnotherSiteIsRefused) {
  const std::string admin = sign_in_ready("csrf.target", add_user("admin", "csrf.target"));
  HttpResult r = http_request(server().port(), "POST", "/api/v1/users", R"({"name":"evil.one","role":"admin"})", "application/json",
                              {{"Cookie", admin}, {"Origin", "http://evil.example"}});
  EXPECT_EQ(r.status, 403) << r.body;
  HttpResult none = http_request(server().port(), "POST", "/api/v1/users", R"({"name":"evil.two","role":"admin"})", "application/json",
                                 {{"Cookie", admin}});
  EXPECT_EQ(none.status, 403) << none.body;
}

}  // namespace
}  // namespace fayin::testing
