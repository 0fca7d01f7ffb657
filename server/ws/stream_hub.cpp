#include "ws/stream_hub.hpp"

#include <spdlog/spdlog.h>

#include <map>
#include <vector>

namespace fayin::ws {

bool StreamHub::join(Viewer* viewer, std::weak_ptr<Viewer> handle, AdmittedSession session) {
  std::lock_guard lock(mutex_);
  if (closing_) return false;
  viewers_[viewer] = Entry{std::move(handle), std::move(session)};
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
    for (auto& [ptr, entry] : viewers_)
      if (auto v = entry.handle.lock()) open.push_back(std::move(v));
  }
  for (auto& v : open) v->shut_down();
}

std::size_t StreamHub::check_sessions(const std::function<bool(const AdmittedSession&)>& alive) {
  std::vector<std::pair<std::shared_ptr<Viewer>, AdmittedSession>> open;
  {
    std::lock_guard lock(mutex_);
    for (auto& [ptr, entry] : viewers_)
      if (auto v = entry.handle.lock(); v && !entry.session.session_hash.empty()) open.emplace_back(std::move(v), entry.session);
  }
  std::map<std::string, bool> verdicts;  // a session with several viewers is asked once
  for (const auto& [viewer, session] : open) {
    if (verdicts.contains(session.session_hash)) continue;
    try {
      verdicts[session.session_hash] = alive(session);
    } catch (const std::exception& e) {  // a store that cannot answer ends nobody's stream
      spdlog::error("event=viewer_session_check_failed error=\"{}\"", e.what());
      verdicts[session.session_hash] = true;
    }
  }
  std::size_t ended = 0;
  for (const auto& [viewer, session] : open) {
    if (verdicts[session.session_hash]) continue;
    viewer->end_session();
    ++ended;
  }
  return ended;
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
