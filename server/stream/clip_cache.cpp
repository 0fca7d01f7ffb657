#include "stream/clip_cache.hpp"

namespace fayin::stream {

std::shared_ptr<const Clip> ClipCache::find(const std::string& id) {
  std::lock_guard lock(mutex_);
  auto it = entries_.find(id);
  if (it == entries_.end()) return nullptr;
  lru_.splice(lru_.begin(), lru_, it->second.lru);
  return it->second.clip;
}

ClipCache::Lookup ClipCache::get_or_make(const ClipMaker::Identity& identity, const std::function<Made()>& make) {
  std::promise<Made> promise;
  {
    std::unique_lock lock(mutex_);
    if (auto it = entries_.find(identity.id); it != entries_.end() && it->second.clip->key == identity.key) {
      lru_.splice(lru_.begin(), lru_, it->second.lru);
      return {it->second.clip, true};
    }
    if (auto it = pending_.find(identity.id); it != pending_.end()) {
      std::shared_future<Made> waiting = it->second;
      lock.unlock();
      return {waiting.get(), true};
    }
    pending_.emplace(identity.id, promise.get_future().share());
  }
  // Whatever make() does, the pending entry is resolved: a throw must not leave waiters (and the id) stuck.
  Made made = std::unexpected(ClipError{ClipError::Kind::failure, "clip " + identity.id + ": making it failed"});
  try {
    made = make();
  } catch (const std::exception& e) {
    made = std::unexpected(ClipError{ClipError::Kind::failure, "clip " + identity.id + ": " + e.what()});
  }
  std::lock_guard lock(mutex_);
  if (made) insert_locked(*made);
  pending_.erase(identity.id);
  promise.set_value(made);
  return {std::move(made), false};
}

void ClipCache::insert_locked(const std::shared_ptr<const Clip>& clip) {
  const std::size_t size = clip->bytes();
  if (size > max_bytes_) return;
  if (auto it = entries_.find(clip->id); it != entries_.end()) {  // same id, other key: replace it
    bytes_ -= it->second.bytes;
    lru_.erase(it->second.lru);
    entries_.erase(it);
  }
  evict_locked(size);
  lru_.push_front(clip->id);
  entries_.emplace(clip->id, Entry{clip, size, lru_.begin()});
  bytes_ += size;
}

void ClipCache::evict_locked(std::size_t room) {
  while (bytes_ + room > max_bytes_ && !lru_.empty()) {
    auto victim = entries_.find(lru_.back());
    bytes_ -= victim->second.bytes;
    entries_.erase(victim);
    lru_.pop_back();
    ++evictions_;
  }
}

void ClipCache::remeasure(const std::shared_ptr<const Clip>& clip) {
  const std::size_t size = clip->bytes();
  std::lock_guard lock(mutex_);
  auto it = entries_.find(clip->id);
  if (it == entries_.end() || it->second.clip != clip) return;
  // Out of the count while the others make room, so that it is not its own victim.
  bytes_ -= it->second.bytes;
  it->second.bytes = 0;
  lru_.splice(lru_.end(), lru_, it->second.lru);
  lru_.pop_back();
  if (size > max_bytes_) {  // as insert: a clip over the whole bound is not kept
    entries_.erase(it);
    return;
  }
  evict_locked(size);
  lru_.push_front(clip->id);
  it->second.lru = lru_.begin();
  it->second.bytes = size;
  bytes_ += size;
}

ClipCache::Stats ClipCache::stats() const {
  std::lock_guard lock(mutex_);
  return {entries_.size(), bytes_, evictions_};
}

}  // namespace fayin::stream
