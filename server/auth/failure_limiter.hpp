#pragma once
// Failed sign-ins counted in memory, in front of the store (docs/accounts.md, "Sign-in and rate limits").
//
// A wrong password, child code or room invite used to write a row of login_failures and an audit entry, each with
// its fsyncs under the store's lock, so anyone could make the server write as fast as it answered. Now the limits
// are checked and counted here, and the store sees one aggregated audit entry per address, kind and window
// (take_reports()) and, at a clean shutdown, the failures still inside the window (snapshot(), restored at the
// next start): N failures from one address cost O(windows) writes, not O(N).
//
// The limits are those login_failures enforced, over any sliding kFailureWindow_s: kMaxFailuresPerAccount per
// name, kMaxFailuresPerAddress per address (an IPv6 one by its /64, detail::rate_address) and
// kMaxChildCodeFailuresGlobal child codes and room invites over all addresses. Only the most recent `limit`
// failures of a key can decide a refusal (the limit-th most recent leaving the window lets one more in), so that
// many are kept per key. At most kMaxTrackedKeys names and addresses are tracked; beyond, the one whose latest
// failure is oldest is forgotten (failures are slow: every password costs an argon2, and codes and invites stop
// at the global budget, so the cap is not reached by any flood these limits let through).
//
// Thread-safe: one mutex of its own, so a password failure (the sign-in connection) and a code failure (the
// main connection) are counted in one place.
#include <cstdint>
#include <deque>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace fayin::auth {

inline constexpr std::size_t kMaxTrackedKeys = 100'000;

enum class FailureKind { password, child_code, room_invite };
// "password", "child_code", "room_invite": the audit entry's object kind.
std::string_view failure_kind_name(FailureKind kind);

// Every unsuccessful attempt of one kind from one address within one window: those that failed (and counted
// against the limits) and those refused for the limits (which do not count). The window starts at the first.
struct FailureReport {
  std::string address;  // detail::rate_address form
  FailureKind kind = FailureKind::password;
  std::int64_t first_s = 0;  // the first attempt of the window
  std::int64_t last_s = 0;
  std::int64_t count = 0;  // failed + refused
};

// One counted failure as login_failures holds it between a shutdown and the next start: exactly one of account
// (a name's failures), address (an address's) set, or neither (the global budget's).
struct StoredFailure {
  std::optional<std::string> account;
  std::string address;
  std::int64_t at_s = 0;
};

class FailureLimiter {
 public:
  // Seconds until fewer than the limit of failures of the name, of the address, or of all child codes and
  // invites remain in the window; 0 when an attempt may be made now.
  std::int64_t account_wait(std::string_view account, std::int64_t now_s) const;
  std::int64_t address_wait(std::string_view address, std::int64_t now_s) const;
  std::int64_t global_wait(std::int64_t now_s) const;

  // A failure: counts against address (and account when given; child codes and invites also against the
  // global budget) and in the address's report.
  void record(FailureKind kind, const std::optional<std::string>& account, std::string_view address, std::int64_t now_s);
  // An attempt refused for the limits: in the address's report only.
  void refused(FailureKind kind, std::string_view address, std::int64_t now_s);
  // A successful password sign-in clears the name's failures (not the address's).
  void clear_account(std::string_view account);

  // The reports whose window has ended by now_s (all of them when all is true: at shutdown), oldest first;
  // they are forgotten here.
  std::vector<FailureReport> take_reports(std::int64_t now_s, bool all = false);

  // The failures still in the window at now_s, and restoring them (at start) after a snapshot.
  std::vector<StoredFailure> snapshot(std::int64_t now_s) const;
  void restore(const std::vector<StoredFailure>& failures, std::int64_t now_s);

  // How many names and addresses are tracked, and open reports (tests).
  std::size_t tracked() const;

 private:
  // The most recent failures of one key, oldest first, at most its limit.
  using Recent = std::deque<std::int64_t>;
  static void add(Recent& recent, std::int64_t at_s, std::size_t limit);
  static std::int64_t wait(const Recent* recent, std::size_t limit, std::int64_t now_s);
  void trim(std::unordered_map<std::string, Recent>& keys, std::int64_t now_s);
  FailureReport& report(FailureKind kind, std::string_view address, std::int64_t now_s);

  mutable std::mutex mutex_;
  std::unordered_map<std::string, Recent> accounts_;
  std::unordered_map<std::string, Recent> addresses_;
  Recent global_;
  std::map<std::pair<std::string, FailureKind>, FailureReport> reports_;
};

}  // namespace fayin::auth
