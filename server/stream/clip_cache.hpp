#pragma once
// The clips made so far, least recently used first out, within a bound on the bytes they hold. Thread-safe.
// A request for a clip that is being made waits for that one (single flight) instead of making it twice.
// Viewers hold shared_ptrs, so evicting a clip never cuts a playback short; it only frees the memory when the
// last viewer is done.
#include <cstddef>
#include <cstdint>
#include <expected>
#include <functional>
#include <future>
#include <list>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "stream/clip.hpp"
#include "stream/clip_maker.hpp"

namespace fayin::stream {

inline constexpr std::size_t kDefaultClipCacheBytes = std::size_t{256} << 20;

class ClipCache {
 public:
  explicit ClipCache(std::size_t max_bytes = kDefaultClipCacheBytes) : max_bytes_(max_bytes) {}

  using Made = std::expected<std::shared_ptr<const Clip>, ClipError>;
  struct Lookup {
    Made clip;
    bool hit = false;  // served from the cache (or from another request's making of it)
  };

  // The clip with this id, or null; a found clip becomes the most recently used.
  std::shared_ptr<const Clip> find(const std::string& id);
  // The clip of identity, made by make() when absent. A clip over the whole bound is returned but not kept.
  Lookup get_or_make(const ClipMaker::Identity& identity, const std::function<Made()>& make);
  // Counts a clip again, once its last frame is made (it was kept at an estimate of its size while its frames
  // were being made, Clip::bytes), evicting others when it grew; nothing when the clip is no longer kept.
  void remeasure(const std::shared_ptr<const Clip>& clip);

  struct Stats {
    std::size_t clips = 0;
    std::size_t bytes = 0;
    std::uint64_t evictions = 0;
  };
  Stats stats() const;
  std::size_t max_bytes() const { return max_bytes_; }

 private:
  struct Entry {
    std::shared_ptr<const Clip> clip;
    std::size_t bytes = 0;
    std::list<std::string>::iterator lru;  // position in lru_ (front = most recent)
  };
  void insert_locked(const std::shared_ptr<const Clip>& clip);
  void evict_locked(std::size_t room);  // until room more bytes fit, least recently used first

  const std::size_t max_bytes_;
  mutable std::mutex mutex_;
  std::map<std::string, Entry, std::less<>> entries_;
  std::list<std::string> lru_;
  std::map<std::string, std::shared_future<Made>, std::less<>> pending_;
  std::size_t bytes_ = 0;
  std::uint64_t evictions_ = 0;
};

}  // namespace fayin::stream
