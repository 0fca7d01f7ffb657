#include "ws/stream_hub.hpp"

#include <vector>

namespace fayin::ws {

bool StreamHub::join(Viewer* viewer, std::weak_ptr<Viewer> handle) {
  std::lock_guard lock(mutex_);
  if (closing_) return false;
  viewers_[viewer] = std::move(handle);
  return true;
}

void StreamHub::leave(Viewer* viewer) {
  std::lock_guard lock(mutex_);
  viewers_.erase(viewer);
}

void StreamHub::close_all() {
  // Snapshot under the lock, act outside it: a viewer's shut_down may call leave().
  std::vector<std::shared_ptr<Viewer>> open;
  {
    std::lock_guard lock(mutex_);
    closing_ = true;
    for (auto& [ptr, weak] : viewers_)
      if (auto v = weak.lock()) open.push_back(std::move(v));
  }
  for (auto& v : open) v->shut_down();
}

bool StreamHub::closing() const {
  std::lock_guard lock(mutex_);
  return closing_;
}

std::size_t StreamHub::size() const {
  std::lock_guard lock(mutex_);
  return viewers_.size();
}

}  // namespace fayin::ws
