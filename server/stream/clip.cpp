#include "stream/clip.hpp"

#include <algorithm>
#include <cmath>

namespace fayin::stream {

std::uint32_t Clip::time_us(std::size_t frame) const {
  return static_cast<std::uint32_t>(std::llround(static_cast<double>(frame) * 1e6 / request.fps));
}

void FrameProgress::publish(std::size_t frames_made) {
  state.store(frames_made, std::memory_order_release);
  state.notify_all();
}

void FrameProgress::fail() {
  state.fetch_or(kFailed, std::memory_order_acq_rel);
  state.notify_all();
}

std::size_t Clip::frames_made() const { return progress ? progress->made() : frames.size(); }

bool Clip::wait_complete() const {
  if (!progress) return true;
  for (std::size_t s = progress->state.load(std::memory_order_acquire); (s & ~FrameProgress::kFailed) < frame_count;
       s = progress->state.load(std::memory_order_acquire)) {
    if ((s & FrameProgress::kFailed) != 0) return false;
    progress->state.wait(s, std::memory_order_acquire);
  }
  return true;
}

std::size_t Clip::bytes() const {
  std::size_t n = sizeof(Clip) + key.size() + text.size() + wav.size() + trajectories_json.size();
  const std::size_t made = std::min(frames_made(), frames.size());
  std::size_t frame_bytes = 0;
  for (std::size_t i = 0; i < made; ++i) frame_bytes += frames[i]->size() + sizeof(std::string) + 2 * sizeof(void*);
  if (made > 0 && made < frames.size()) frame_bytes += frame_bytes / made * (frames.size() - made);
  n += frame_bytes;
  for (const auto& s : syllables) n += sizeof s + s.source.size() + s.pinyin.size() + 16 * s.phonemes.size();
  n += timeline.phonemes.size() * sizeof(synth::TimedPhoneme) + palate_contacts.size() * sizeof(std::uint64_t);
  return n;
}

}  // namespace fayin::stream
