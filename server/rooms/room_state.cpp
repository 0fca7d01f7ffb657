#include "rooms/room_state.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <optional>

namespace fayin::rooms {
namespace {

using nlohmann::json;
using Error = std::unexpected<std::string>;

bool is_name(const std::string& s) {
  return !s.empty() && s.size() <= kMaxNameBytes && std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
  });
}

// A whole number >= 0 in a JSON number (a double such as 12.0 is accepted, 12.5 is not).
std::optional<std::int64_t> whole(const json& v, std::int64_t max) {
  if (v.is_number_integer()) {
    if (v.is_number_unsigned() && v.get<std::uint64_t>() > static_cast<std::uint64_t>(max)) return std::nullopt;
    const std::int64_t n = v.get<std::int64_t>();
    if (n < 0 || n > max) return std::nullopt;
    return n;
  }
  if (!v.is_number_float()) return std::nullopt;
  const double d = v.get<double>();
  if (!(d >= 0 && d <= static_cast<double>(max)) || d != std::floor(d)) return std::nullopt;
  return static_cast<std::int64_t>(d);
}

std::expected<ClipRef, std::string> clip_ref(const json& c, std::size_t i) {
  const std::string at = fmt::format("load: clips[{}]", i);
  if (!c.is_object()) return Error(at + ": an object {id, text, frames, fps} is required");
  for (const auto& [key, value] : c.items())
    if (key != "id" && key != "text" && key != "frames" && key != "fps")
      return Error(fmt::format("{}: unknown field '{}'", at, key.substr(0, 32)));
  ClipRef r;
  if (!c.contains("id") || !c["id"].is_string() || !is_name(c["id"].get<std::string>()) ||
      c["id"].get<std::string>().size() > kMaxClipIdLength)
    return Error(at + ".id: a clip id (1-64 letters, digits, '_', '-', '.') is required");
  r.id = c["id"].get<std::string>();
  if (!c.contains("text") || !c["text"].is_string() || c["text"].get<std::string>().size() > kMaxClipTextBytes)
    return Error(fmt::format("{}.text: a string of at most {} bytes is required", at, kMaxClipTextBytes));
  r.text = c["text"].get<std::string>();
  const auto frames = c.contains("frames") ? whole(c["frames"], kMaxClipFrames) : std::nullopt;
  if (!frames || *frames < 1) return Error(fmt::format("{}.frames: an integer 1-{} is required", at, kMaxClipFrames));
  r.frames = *frames;
  if (!c.contains("fps") || !c["fps"].is_number() || !(c["fps"].get<double>() > 0 && c["fps"].get<double>() <= kMaxClipFps))
    return Error(fmt::format("{}.fps: a number in (0, {}] is required", at, kMaxClipFps));
  r.fps = c["fps"].get<double>();
  return r;
}

std::optional<double> speed_of(const json& v) {
  if (!v.is_number()) return std::nullopt;
  const double s = v.get<double>();
  if (!(s >= kMinSpeed && s <= kMaxSpeed)) return std::nullopt;
  return s;
}

// The current frame becomes the stored one at now: what the formula gives stays what everyone shows.
void rebase(RoomState& s, std::int64_t now_ms) {
  s.frame = frame_at(s, now_ms);
  s.anchor_ms = now_ms;
}

std::int64_t clamp_frame(const RoomState& s, std::int64_t frame) {
  return s.clips.empty() ? 0 : std::min(frame, s.clips.front().frames - 1);
}

}  // namespace

std::int64_t frame_at(const RoomState& s, std::int64_t t_ms) {
  if (!s.playing || s.clips.empty()) return s.frame;
  const ClipRef& clip = s.clips.front();
  const double elapsed_ms = static_cast<double>(std::max<std::int64_t>(0, t_ms - s.anchor_ms));
  const auto advanced = static_cast<std::int64_t>(std::floor(elapsed_ms * clip.fps * s.speed / 1000.0));
  const std::int64_t f = s.frame + advanced;
  return s.loop ? f % clip.frames : std::min(f, clip.frames - 1);
}

json state_json(const RoomState& s) {
  json clips = json::array();
  for (const ClipRef& c : s.clips) clips.push_back({{"id", c.id}, {"text", c.text}, {"frames", c.frames}, {"fps", c.fps}});
  json parts = json::object();
  for (const auto& [name, shown] : s.parts) parts[name] = shown;
  return {{"seq", s.seq},
          {"clips", std::move(clips)},
          {"model", s.model},
          {"speaker", s.speaker},
          {"playing", s.playing},
          {"frame", s.frame},
          {"anchor_ms", s.anchor_ms},
          {"speed", s.speed},
          {"loop", s.loop},
          {"view", s.view},
          {"parts", std::move(parts)},
          {"sound", s.sound},
          {"exaggeration", s.exaggeration}};
}

std::expected<void, std::string> apply_control(RoomState& state, const json& m, std::int64_t now_ms) {
  if (!m.contains("action") || !m["action"].is_string()) return Error("control: 'action' (a string) is required");
  const std::string action = m["action"];
  const auto has = [&m](const char* key) { return m.contains(key); };
  RoomState next = state;  // changed, then kept only when the whole message was valid
  if (action == "load") {
    if (!has("clips") || !m["clips"].is_array() || m["clips"].empty() || m["clips"].size() > kMaxClips)
      return Error("load: 'clips' must be an array of 1 or 2 clips {id, text, frames, fps}");
    next.clips.clear();
    for (std::size_t i = 0; i < m["clips"].size(); ++i) {
      auto clip = clip_ref(m["clips"][i], i);
      if (!clip) return Error(clip.error());
      next.clips.push_back(std::move(*clip));
    }
    for (const char* key : {"model", "speaker"}) {
      if (!has(key)) continue;
      if (!m[key].is_string() || !is_name(m[key].get<std::string>()))
        return Error(fmt::format("load: '{}' must be a name (1-64 letters, digits, '_', '-', '.')", key));
      (std::string_view(key) == "model" ? next.model : next.speaker) = m[key].get<std::string>();
    }
    next.playing = false;
    next.frame = 0;
    next.anchor_ms = now_ms;
  } else if (action == "play") {
    if (next.clips.empty()) return Error("play: no clip is loaded; send 'load' first");
    std::int64_t from = frame_at(next, now_ms);
    // After the end (paused there, or still playing but held on the last frame): again from the start.
    if (!next.loop && from >= next.clips.front().frames - 1) from = 0;
    if (has("frame")) {
      const auto f = whole(m["frame"], kMaxClipFrames);
      if (!f) return Error("play: 'frame' must be an integer >= 0");
      from = clamp_frame(next, *f);
    }
    if (has("speed")) {
      const auto s = speed_of(m["speed"]);
      if (!s) return Error("play: 'speed' must be a number in [0.05, 4]");
      next.speed = *s;
    }
    if (has("loop")) {
      if (!m["loop"].is_boolean()) return Error("play: 'loop' must be true or false");
      next.loop = m["loop"].get<bool>();
    }
    next.playing = true;
    next.frame = from;
    next.anchor_ms = now_ms;
  } else if (action == "pause") {
    rebase(next, now_ms);
    next.playing = false;
  } else if (action == "seek") {
    const auto f = has("frame") ? whole(m["frame"], kMaxClipFrames) : std::nullopt;
    if (!f) return Error("seek: 'frame' (an integer >= 0) is required");
    if (next.clips.empty()) return Error("seek: no clip is loaded; send 'load' first");
    next.frame = clamp_frame(next, *f);
    next.anchor_ms = now_ms;
  } else if (action == "speed") {
    const auto s = has("speed") ? speed_of(m["speed"]) : std::nullopt;
    if (!s) return Error("speed: 'speed' must be a number in [0.05, 4]");
    rebase(next, now_ms);
    next.speed = *s;
  } else if (action == "loop") {
    if (!has("on") || !m["on"].is_boolean()) return Error("loop: 'on' must be true or false");
    rebase(next, now_ms);
    next.loop = m["on"].get<bool>();
  } else if (action == "view") {
    const std::string v = has("view") && m["view"].is_string() ? m["view"].get<std::string>() : "";
    if (v != "mid" && v != "front" && v != "side" && v != "both")
      return Error("view: 'view' must be 'mid', 'front', 'side' or 'both'");
    next.view = v;
  } else if (action == "parts") {
    if (!has("parts") || !m["parts"].is_object()) return Error("parts: 'parts' must be an object {name: true|false}");
    for (const auto& [name, shown] : m["parts"].items()) {
      if (!is_name(name)) return Error(fmt::format("parts: '{}' is not a part name", name.substr(0, 32)));
      if (!shown.is_boolean()) return Error(fmt::format("parts.{}: true or false is required", name));
      next.parts[name] = shown.get<bool>();
    }
    if (next.parts.size() > kMaxParts) return Error(fmt::format("parts: at most {} parts", kMaxParts));
  } else if (action == "sound") {
    const std::string v = has("sound") && m["sound"].is_string() ? m["sound"].get<std::string>() : "";
    if (v != "left" && v != "right" && v != "both") return Error("sound: 'sound' must be 'left', 'right' or 'both'");
    next.sound = v;
  } else if (action == "exaggerate") {
    const double k = has("factor") && m["factor"].is_number() ? m["factor"].get<double>() : 0;
    if (!(k >= kMinExaggeration && k <= kMaxExaggeration))
      return Error(fmt::format("exaggerate: 'factor' must be a number in [{}, {}]", kMinExaggeration, kMaxExaggeration));
    next.exaggeration = k;
  } else {
    return Error(fmt::format("control: unknown action '{}'", action.substr(0, 32)));
  }
  ++next.seq;
  state = std::move(next);
  return {};
}

}  // namespace fayin::rooms
