#pragma once
// Users, sign-in and sessions over the store's tables of schema/004_accounts.sql (docs/accounts.md).
//
// Accounts is not thread-safe and takes no lock: the caller serializes every call on one Database with its
// own mutex (the server's db_mutex), which also makes the rate-limit checks and their recording atomic.
// Note that login() runs argon2 (~0.1 s, 64 MiB) while the caller holds that mutex.
//
// Times are Unix seconds passed in as now_s, so that tests control the clock. Accounts writes no audit
// entries (it does not know the acting user of a request); the caller appends them (auth/audit.hpp).
#include <cstddef>
#include <cstdint>
#include <expected>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "auth/auth_error.hpp"
#include "auth/failure_limiter.hpp"
#include "auth/role.hpp"

namespace fayin::store {
class Database;
}

namespace fayin::auth {

// Names: 1-kMaxNameLength characters of a-z 0-9 . _ - (pseudonyms for children; no legal names required).
inline constexpr std::size_t kMaxNameLength = 64;
// Longer client addresses are cut to this many bytes before they are stored.
inline constexpr std::size_t kMaxAddressLength = 64;
// The name create_first_admin() gives the first admin.
inline constexpr std::string_view kFirstAdminName = "admin";

// Sign-in rate limits: within any kFailureWindow_s, at most kMaxFailuresPerAccount failed sign-ins per
// name and kMaxFailuresPerAddress per client address; beyond, attempts are refused (rate_limited) without
// checking the password, so a refusal costs no argon2 and a guess made during it never counts.
inline constexpr int kMaxFailuresPerAccount = 5;
inline constexpr int kMaxFailuresPerAddress = 20;
inline constexpr std::int64_t kFailureWindow_s = 15 * 60;
// Failed child codes (and room joins) from all addresses together within kFailureWindow_s; beyond, every code is
// refused (rate_limited) until the oldest leaves the window. A botnet with many addresses then makes at most
// 19,200 guesses a day at the 31^8 codes: with 100 live codes, one hit in about 440,000 days. The price: such
// a flood also keeps children from redeeming new codes meanwhile (signed-in devices are not affected).
inline constexpr int kMaxChildCodeFailuresGlobal = 200;

// Session lifetimes. Staff sessions expire after kStaffIdle_s without a request and kStaffAbsolute_s after
// sign-in at the latest; a child's device stays signed in longer, because a child cannot type a password.
inline constexpr std::int64_t kStaffIdle_s = 30 * 60;
inline constexpr std::int64_t kStaffAbsolute_s = 12 * 60 * 60;
inline constexpr std::int64_t kChildIdle_s = 7 * 24 * 60 * 60;
inline constexpr std::int64_t kChildAbsolute_s = 90 * 24 * 60 * 60;
// last_seen_s (and with it the idle expiry) is written at most this often, not on every request.
inline constexpr std::int64_t kTouchInterval_s = 60;

// A child code can be redeemed (on any number of devices) for this long after it was issued.
inline constexpr std::int64_t kChildCodeLifetime_s = 14 * 24 * 60 * 60;
// A session opened by a room's invite (docs/rooms.md) lives at most this long, idle or not: a page in a room
// talks over its WebSocket, not in requests that would refresh it. Closing the room, or revoking the invite,
// ends it sooner.
inline constexpr std::int64_t kInvitedSession_s = 12 * 60 * 60;

struct User {
  std::int64_t id = 0;
  std::string name;
  Role role = Role::child;
  bool disabled = false;
  std::int64_t created_s = 0;
  bool must_change_password = false;  // signed in with a one-time password: the client asks for a new one
};

struct Session {
  std::int64_t id = 0;
  User user;
  std::int64_t created_s = 0;
  std::int64_t last_seen_s = 0;
  std::int64_t idle_expires_s = 0;  // never later than absolute_expires_s
  std::int64_t absolute_expires_s = 0;
  bool room_only = false;  // opened by a room's invite: only the room page's routes (docs/rooms.md)
};

struct NewSession {
  std::string token;  // plain (kTokenLength characters): given to the client once, never stored
  Session session;
};

struct ChildCode {
  std::int64_t id = 0;
  std::int64_t child_user_id = 0;
  std::int64_t issued_by_user_id = 0;  // 0: the system, or a user since deleted
  std::int64_t created_s = 0;
  std::int64_t expires_s = 0;
};

// A session as a child's export shows it: when, until when and from where, never its token or hash.
struct SessionRecord {
  std::int64_t id = 0;
  std::int64_t created_s = 0;
  std::int64_t last_seen_s = 0;
  std::int64_t idle_expires_s = 0;
  std::int64_t absolute_expires_s = 0;
  std::string address;
  bool room_only = false;
};

struct NewChildCode {
  std::string code;  // display form "K7QM-X2PD": shown to the teacher once, never stored
  ChildCode info;
};

// Whether name is a valid user name; the message names it and the rule.
std::expected<void, AuthError> check_user_name(std::string_view name);

class Accounts {
 public:
  // failures: where sign-in failures are counted (auth/failure_limiter.hpp), one for the whole server. Without
  // one, login(), redeem_child_code() and the invite checks refuse with a failure, never without limits.
  explicit Accounts(store::Database& db, FailureLimiter* failures = nullptr) : db_(db), failures_(failures) {}

  // Users --------------------------------------------------------------------------------------------------
  // A staff user (admin, teacher, rater) with a password that passes check_password(). bad_input for a bad
  // name, a short password or role child (use add_child_user); conflict when the name is taken.
  std::expected<User, AuthError> add_user(std::string_view name, Role role, std::string_view password, std::int64_t now_s);
  // A staff user with a random_password() that must be changed at the first sign-in; returns it once.
  std::expected<std::pair<User, std::string>, AuthError> add_user_with_one_time_password(std::string_view name, Role role,
                                                                                         std::int64_t now_s);
  // A child: no password, signs in with issue_child_code()'s codes.
  std::expected<User, AuthError> add_child_user(std::string_view name, std::int64_t now_s);
  // When no user of role admin exists (enabled or not), creates kFirstAdminName with a one-time password and
  // returns it with that password; otherwise nullopt and nothing changes. Safe to call at every start.
  std::expected<std::optional<std::pair<User, std::string>>, AuthError> create_first_admin(std::int64_t now_s);

  std::expected<User, AuthError> find_user(std::string_view name);  // not_found when absent
  std::expected<User, AuthError> user(std::int64_t user_id);        // not_found when absent
  std::expected<std::vector<User>, AuthError> list_users();         // by id

  // Replaces a staff user's password (check_password applies), clears must_change_password and revokes the
  // user's sessions except keep_session_id (the one that changed it; 0 revokes all).
  std::expected<void, AuthError> set_password(std::int64_t user_id, std::string_view new_password, std::int64_t keep_session_id = 0);
  // Disabling revokes the user's sessions (a disabled child's codes stop working until it is enabled again);
  // conflict for the last enabled admin.
  std::expected<void, AuthError> set_disabled(std::int64_t user_id, bool disabled);

  // Sign-in ------------------------------------------------------------------------------------------------
  // Checks name (ASCII case ignored) and password and opens a staff session. bad_credentials for a wrong
  // name or password (the same message and argon2 cost either way), for a child's name and for a disabled
  // user (told so only after the right password); rate_limited when the name or the address is over its
  // limit, even for the right password. A failure is recorded with address; a success clears the name's.
  std::expected<NewSession, AuthError> login(std::string_view name, std::string_view password, std::string_view address,
                                             std::int64_t now_s);

  // The live session of token, or nullopt when there is none (unknown, revoked, expired, disabled user).
  // An expired session found is deleted. last_seen_s is refreshed when kTouchInterval_s has passed.
  std::expected<std::optional<Session>, AuthError> session(std::string_view token, std::int64_t now_s);
  // Sign-out: deletes the session of token; whether there was one.
  std::expected<bool, AuthError> revoke(std::string_view token);
  // Deletes every session of the user; how many.
  std::expected<int, AuthError> revoke_all(std::int64_t user_id);
  // Deletes expired sessions and child codes and failures older than the window; how many rows in all.
  std::expected<int, AuthError> purge_expired(std::int64_t now_s);

  // The failure limiter's counts across a restart (login_failures holds them only in between): at a clean
  // shutdown save_failures() replaces the table's rows with the limiter's snapshot; at start load_failures()
  // restores those still in the window into it and empties the table. How many rows.
  std::expected<int, AuthError> save_failures(const FailureLimiter& failures, std::int64_t now_s);
  std::expected<int, AuthError> load_failures(FailureLimiter& failures, std::int64_t now_s);

  // Child codes --------------------------------------------------------------------------------------------
  // A code for child_user_id (role child, enabled), valid kChildCodeLifetime_s; issued_by_user_id 0 is the
  // system. Who may issue for which child is the caller's rule (a teacher: their own children).
  std::expected<NewChildCode, AuthError> issue_child_code(std::int64_t child_user_id, std::int64_t issued_by_user_id, std::int64_t now_s);
  // A child session for a valid code (case, spaces and dashes ignored). bad_credentials for a wrong, expired
  // or revoked code, counted against address like a wrong password; rate_limited over the address's limit.
  std::expected<NewSession, AuthError> redeem_child_code(std::string_view code, std::string_view address, std::int64_t now_s);
  // Deletes the child's codes and its sessions (every device signs out); how many codes.
  std::expected<int, AuthError> revoke_child_codes(std::int64_t child_user_id);
  // The child's stored codes, newest first (never the codes themselves).
  std::expected<std::vector<ChildCode>, AuthError> list_child_codes(std::int64_t child_user_id);
  // The user's sessions (live or not yet purged), oldest first.
  std::expected<std::vector<SessionRecord>, AuthError> list_sessions(std::int64_t user_id);

  // Room invites (docs/rooms.md) ---------------------------------------------------------------------------
  // A session of child_user_id (role child, enabled) for a valid invite, kInvitedSession_s long. Which invite
  // is valid is the rooms' knowledge (in memory), not the store's: the caller checks it first.
  std::expected<NewSession, AuthError> open_invited_session(std::int64_t child_user_id, std::string_view address, std::int64_t now_s);
  // rate_limited when address is over its limit of failed sign-ins (passwords, codes and invites together), or all
  // addresses together over kMaxChildCodeFailuresGlobal.
  std::expected<void, AuthError> check_invite_rate(std::string_view address, std::int64_t now_s);
  // Records a join with an unknown, revoked or closed invite against address, as a wrong child code is (kind
  // child_code: an invite is a child's way in, like a code).
  std::expected<void, AuthError> record_invite_failure(std::string_view address, std::int64_t now_s);
  // Deletes the sessions with these token hashes (those an invite opened: a hash, unlike an id, is never
  // reused by a later session); how many there were.
  std::expected<int, AuthError> revoke_sessions(const std::vector<std::string>& token_hashes);
  // Deletes every session and child code: what a new token key (auth/token_key.hpp) makes unverifiable, since
  // their hashes were made without it (or with another) and the tokens themselves are not stored. How many.
  std::expected<int, AuthError> forget_hashed_secrets();
  // The live session whose token has this hash (session() without the token: a live channel's periodic check).
  // touch: refresh its idle expiry as a request would (at most once a minute).
  std::expected<std::optional<Session>, AuthError> session_by_hash(std::string_view token_hash, std::int64_t now_s, bool touch);

 private:
  // The user child_user_id when it is a child: not_found when absent, bad_input naming it when not a child.
  std::expected<User, AuthError> child_user(std::int64_t child_user_id);
  // child_user(), and bad_input naming it when disabled.
  std::expected<User, AuthError> enabled_child_user(std::int64_t child_user_id);
  std::expected<User, AuthError> insert_user(std::string_view name, Role role, const std::string* password_hash, bool must_change_password,
                                             std::int64_t now_s);
  // lifetime_s: both expiries that far from now_s instead of the role's.
  std::expected<NewSession, AuthError> open_session(const User& user, std::string_view address, std::int64_t now_s,
                                                    std::optional<std::int64_t> lifetime_s = std::nullopt, bool room_only = false);
  // rate_limited (the message starting with what) when account or address (an IPv6 one by its /64) is over its
  // limit, or, for child codes and invites, all addresses together over kMaxChildCodeFailuresGlobal; a refusal
  // is reported (FailureLimiter::refused).
  std::expected<void, AuthError> check_rate(std::string_view what, FailureKind kind, const std::optional<std::string>& account,
                                            std::string_view address, std::int64_t now_s);
  std::expected<void, AuthError> record_failure(FailureKind kind, const std::optional<std::string>& account, std::string_view address,
                                                std::int64_t now_s);

  store::Database& db_;
  FailureLimiter* failures_;
};

}  // namespace fayin::auth
