#include "speech/espeak.hpp"

#include <espeak-ng/speak_lib.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <utility>

namespace fayin::speech {
namespace {

// Audio buffer espeak fills before each callback, in ms (0 would mean espeak's default of 60 ms).
constexpr int kBufferMs = 100;

// What one espeak_Synth call produced; reached from the callback through espeak's user_data.
struct Collector {
  std::vector<std::int16_t> samples;
  std::vector<PhonemeEvent> events;
  std::size_t max_samples = 0;
  bool overflowed = false;
};

// The process-wide espeak state. `mutex` guards every call into espeak and every field below it.
struct Engine {
  std::once_flag initialized;
  std::mutex mutex;
  int sample_rate_hz = 0;  // from espeak_Initialize; <= 0 when it failed
  std::optional<std::string> data_path;
  std::string current_voice;  // the voice espeak has loaded, to skip reloading it on every call
};

Engine& engine() {
  static Engine e;
  return e;
}

std::string phoneme_name(const espeak_EVENT& e) {
  // id.string is NUL-terminated unless the name fills all 8 bytes.
  return std::string(e.id.string, strnlen(e.id.string, sizeof e.id.string));
}

int on_synth(short* samples, int count, espeak_EVENT* events) {
  auto* c = static_cast<Collector*>(events->user_data);
  if (c == nullptr) return 0;
  for (const espeak_EVENT* e = events; e->type != espeakEVENT_LIST_TERMINATED; ++e) {
    const double start_s = e->audio_position / 1000.0;
    if (e->type == espeakEVENT_PHONEME) c->events.push_back({phoneme_name(*e), start_s});
    if (e->type == espeakEVENT_END) c->events.push_back({std::string(kClauseEndEvent), start_s});
  }
  if (samples == nullptr || count <= 0) return 0;
  if (c->samples.size() + static_cast<std::size_t>(count) > c->max_samples) {
    c->overflowed = true;
    return 1;  // tells espeak to abort this synthesis
  }
  c->samples.insert(c->samples.end(), samples, samples + count);
  return 0;
}

void initialize(Engine& e, const std::optional<std::string>& data_path) {
  const char* path = data_path ? data_path->c_str() : nullptr;
  // DONT_EXIT: a missing data directory must come back as an error, not end the server.
  e.sample_rate_hz =
      espeak_Initialize(AUDIO_OUTPUT_SYNCHRONOUS, kBufferMs, path, espeakINITIALIZE_PHONEME_EVENTS | espeakINITIALIZE_DONT_EXIT);
  e.data_path = data_path;
  if (e.sample_rate_hz > 0) espeak_SetSynthCallback(on_synth);
}

std::string in_quotes(std::string_view text) { return "\"" + std::string(text) + "\""; }

bool is_blank(std::string_view text) { return text.find_first_not_of(" \t\r\n") == std::string_view::npos; }

}  // namespace

std::expected<Speech, std::string> speak(std::string_view text, const SpeakOptions& options) {
  if (text.size() > kMaxSpeakTextBytes)
    return std::unexpected("espeak: text of " + std::to_string(text.size()) + " bytes exceeds the limit of " +
                           std::to_string(kMaxSpeakTextBytes));
  if (is_blank(text)) return std::unexpected(std::string("espeak: empty text"));
  if (text.find('\0') != std::string_view::npos)
    return std::unexpected("espeak: " + in_quotes(text.substr(0, text.find('\0'))) + ": text contains a NUL byte");
  if (options.rate_wpm < kMinRateWpm || options.rate_wpm > kMaxRateWpm)
    return std::unexpected("espeak: rate " + std::to_string(options.rate_wpm) + " wpm is outside " + std::to_string(kMinRateWpm) + "-" +
                           std::to_string(kMaxRateWpm));
  if (options.data_path) {
    std::error_code ec;
    if (!std::filesystem::is_directory(*options.data_path, ec))
      return std::unexpected("espeak: data path " + in_quotes(*options.data_path) + " is not a directory");
  }

  Engine& e = engine();
  const std::lock_guard lock(e.mutex);
  std::call_once(e.initialized, initialize, e, options.data_path);
  if (e.sample_rate_hz <= 0) {
    const std::string where = e.data_path ? " with data path " + in_quotes(*e.data_path) : "";
    return std::unexpected("espeak: initialization failed" + where + " (is espeak-ng-data installed?)");
  }
  if (options.data_path && options.data_path != e.data_path)
    return std::unexpected("espeak: data path " + in_quotes(*options.data_path) + " given after espeak was initialized with " +
                           (e.data_path ? in_quotes(*e.data_path) : std::string("its default path")));

  if (e.current_voice != options.voice) {
    if (espeak_SetVoiceByName(options.voice.c_str()) != EE_OK) {
      e.current_voice.clear();
      return std::unexpected("espeak: voice " + in_quotes(options.voice) + " not found in the espeak-ng data");
    }
    e.current_voice = options.voice;
  }
  // The rate is global too: set it on every call so one caller's rate never leaks into the next.
  if (espeak_SetParameter(espeakRATE, options.rate_wpm, 0) != EE_OK)
    return std::unexpected("espeak: cannot set the rate to " + std::to_string(options.rate_wpm) + " wpm");

  Collector collector;
  collector.max_samples = static_cast<std::size_t>(kMaxSpeechSeconds * e.sample_rate_hz);
  const std::string terminated(text);  // espeak reads up to the NUL
  const espeak_ERROR status =
      espeak_Synth(terminated.c_str(), terminated.size() + 1, 0, POS_CHARACTER, 0, espeakCHARS_UTF8, nullptr, &collector);
  if (status != EE_OK)
    return std::unexpected("espeak: " + in_quotes(text) + ": synthesis failed (espeak error " + std::to_string(static_cast<int>(status)) +
                           ")");
  if (collector.overflowed)
    return std::unexpected("espeak: " + in_quotes(text) + ": speech exceeds " + std::to_string(static_cast<int>(kMaxSpeechSeconds)) + " s");
  if (collector.samples.empty()) return std::unexpected("espeak: " + in_quotes(text) + ": no audio produced");

  Speech speech;
  speech.audio.sample_rate_hz = e.sample_rate_hz;
  speech.audio.samples = std::move(collector.samples);
  speech.events = std::move(collector.events);
  return speech;
}

}  // namespace fayin::speech
