#include "auth/failure_limiter.hpp"

#include <algorithm>

#include "auth/accounts.hpp"

namespace fayin::auth {
namespace {

// Reports of addresses beyond kMaxTrackedKeys are summed under this one.
constexpr std::string_view kOtherAddresses = "*";

constexpr std::size_t kAccountLimit = kMaxFailuresPerAccount;
constexpr std::size_t kAddressLimit = kMaxFailuresPerAddress;
constexpr std::size_t kGlobalLimit = kMaxChildCodeFailuresGlobal;

bool counts_globally(FailureKind kind) { return kind != FailureKind::password; }

}  // namespace

std::string_view failure_kind_name(FailureKind kind) {
  switch (kind) {
    case FailureKind::password: return "password";
    case FailureKind::child_code: return "child_code";
    case FailureKind::room_invite: return "room_invite";
  }
  return "password";
}

void FailureLimiter::add(Recent& recent, std::int64_t at_s, std::size_t limit) {
  // Kept sorted even if the clock steps back; only the most recent `limit` can decide a refusal.
  recent.insert(std::upper_bound(recent.begin(), recent.end(), at_s), at_s);
  while (recent.size() > limit) recent.pop_front();
}

std::int64_t FailureLimiter::wait(const Recent* recent, std::size_t limit, std::int64_t now_s) {
  // As login_failures' query did: the limit-th most recent failure inside the window; once it leaves, one more.
  if (!recent || recent->size() < limit) return 0;
  const std::int64_t at_s = recent->front();
  if (at_s <= now_s - kFailureWindow_s) return 0;
  return std::max<std::int64_t>(1, at_s + kFailureWindow_s - now_s);
}

std::int64_t FailureLimiter::account_wait(std::string_view account, std::int64_t now_s) const {
  std::lock_guard lock(mutex_);
  const auto it = accounts_.find(std::string(account));
  return wait(it == accounts_.end() ? nullptr : &it->second, kAccountLimit, now_s);
}

std::int64_t FailureLimiter::address_wait(std::string_view address, std::int64_t now_s) const {
  std::lock_guard lock(mutex_);
  const auto it = addresses_.find(std::string(address));
  return wait(it == addresses_.end() ? nullptr : &it->second, kAddressLimit, now_s);
}

std::int64_t FailureLimiter::global_wait(std::int64_t now_s) const {
  std::lock_guard lock(mutex_);
  return wait(&global_, kGlobalLimit, now_s);
}

void FailureLimiter::trim(std::unordered_map<std::string, Recent>& keys, std::int64_t now_s) {
  if (keys.size() < kMaxTrackedKeys) return;
  std::erase_if(keys, [now_s](const auto& entry) { return entry.second.empty() || entry.second.back() <= now_s - kFailureWindow_s; });
  if (keys.size() < kMaxTrackedKeys) return;
  const auto oldest =
      std::min_element(keys.begin(), keys.end(), [](const auto& a, const auto& b) { return a.second.back() < b.second.back(); });
  keys.erase(oldest);
}

FailureReport& FailureLimiter::report(FailureKind kind, std::string_view address, std::int64_t now_s) {
  auto key = std::pair{std::string(address), kind};
  auto it = reports_.find(key);
  if (it == reports_.end()) {
    if (reports_.size() >= kMaxTrackedKeys) key.first = kOtherAddresses;
    it = reports_.try_emplace(key, FailureReport{key.first, kind, now_s, now_s, 0}).first;
  }
  FailureReport& r = it->second;
  r.last_s = std::max(r.last_s, now_s);
  ++r.count;
  return r;
}

void FailureLimiter::record(FailureKind kind, const std::optional<std::string>& account, std::string_view address, std::int64_t now_s) {
  std::lock_guard lock(mutex_);
  if (account) {
    trim(accounts_, now_s);
    add(accounts_[*account], now_s, kAccountLimit);
  }
  trim(addresses_, now_s);
  add(addresses_[std::string(address)], now_s, kAddressLimit);
  if (counts_globally(kind)) add(global_, now_s, kGlobalLimit);
  report(kind, address, now_s);
}

void FailureLimiter::refused(FailureKind kind, std::string_view address, std::int64_t now_s) {
  std::lock_guard lock(mutex_);
  report(kind, address, now_s);
}

void FailureLimiter::clear_account(std::string_view account) {
  std::lock_guard lock(mutex_);
  accounts_.erase(std::string(account));
}

std::vector<FailureReport> FailureLimiter::take_reports(std::int64_t now_s, bool all) {
  std::lock_guard lock(mutex_);
  std::vector<FailureReport> due;
  for (auto it = reports_.begin(); it != reports_.end();) {
    if (all || it->second.first_s <= now_s - kFailureWindow_s) {
      due.push_back(std::move(it->second));
      it = reports_.erase(it);
    } else {
      ++it;
    }
  }
  std::sort(due.begin(), due.end(), [](const FailureReport& a, const FailureReport& b) { return a.first_s < b.first_s; });
  // Keys whose failures have all left the window are forgotten too, so the maps hold only the window.
  const auto stale = [now_s](const auto& entry) { return entry.second.empty() || entry.second.back() <= now_s - kFailureWindow_s; };
  std::erase_if(accounts_, stale);
  std::erase_if(addresses_, stale);
  return due;
}

std::vector<StoredFailure> FailureLimiter::snapshot(std::int64_t now_s) const {
  std::lock_guard lock(mutex_);
  std::vector<StoredFailure> out;
  const auto keep = [&](const Recent& recent, const std::optional<std::string>& account, const std::string& address) {
    for (const std::int64_t at_s : recent)
      if (at_s > now_s - kFailureWindow_s) out.push_back(StoredFailure{account, address, at_s});
  };
  for (const auto& [account, recent] : accounts_) keep(recent, account, "");
  for (const auto& [address, recent] : addresses_) keep(recent, std::nullopt, address);
  keep(global_, std::nullopt, "");
  return out;
}

void FailureLimiter::restore(const std::vector<StoredFailure>& failures, std::int64_t now_s) {
  std::lock_guard lock(mutex_);
  for (const StoredFailure& f : failures) {
    if (f.at_s <= now_s - kFailureWindow_s) continue;
    if (f.account)
      add(accounts_[*f.account], f.at_s, kAccountLimit);
    else if (!f.address.empty())
      add(addresses_[f.address], f.at_s, kAddressLimit);
    else
      add(global_, f.at_s, kGlobalLimit);
  }
}

std::size_t FailureLimiter::tracked() const {
  std::lock_guard lock(mutex_);
  return accounts_.size() + addresses_.size() + reports_.size();
}

}  // namespace fayin::auth
