#include "stream/clip.hpp"

#include <cmath>

namespace fayin::stream {

std::uint32_t Clip::time_us(std::size_t frame) const {
  return static_cast<std::uint32_t>(std::llround(static_cast<double>(frame) * 1e6 / request.fps));
}

std::size_t Clip::bytes() const {
  std::size_t n = sizeof(Clip) + key.size() + text.size() + wav.size() + trajectories_json.size();
  for (const auto& f : frames) n += f->size() + sizeof(std::string) + 2 * sizeof(void*);
  for (const auto& s : syllables) n += sizeof s + s.source.size() + s.pinyin.size() + 16 * s.phonemes.size();
  n += timeline.phonemes.size() * sizeof(synth::TimedPhoneme) + palate_contacts.size() * sizeof(std::uint64_t);
  return n;
}

}  // namespace fayin::stream
