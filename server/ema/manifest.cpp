#include "ema/manifest.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <utility>

namespace fayin::ema {
namespace {

using nlohmann::json;

// nlohmann-json accepts unlimited nesting (DESIGN.md §6): bound it before parsing.
bool nesting_within(std::string_view text, int max_depth) {
  int depth = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\')
        ++i;
      else if (c == '"')
        in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '{' || c == '[') {
      if (++depth > max_depth) return false;
    } else if (c == '}' || c == ']') {
      --depth;
    }
  }
  return true;
}

// A manifest field naming one of a few choices: each choice's name and what it stands for.
template <typename T>
using Choices = std::initializer_list<std::pair<std::string_view, T>>;

// The value of field's choice name, else the message listing the choices ("units: expected mm, cm or 0.01mm,
// got \"in\"").
template <typename T>
std::expected<T, std::string> choose(std::string_view field, const std::string& name, Choices<T> choices) {
  for (const auto& [choice, value] : choices)
    if (choice == name) return value;
  std::string names;
  std::size_t left = choices.size();
  for (const auto& choice : choices) {
    names += choice.first;
    --left;
    names += left > 1 ? ", " : left == 1 ? " or " : "";
  }
  return std::unexpected(fmt::format("{}: expected {}, got \"{}\"", field, names, name));
}

std::expected<AxisSource, std::string> parse_axis(std::string_view s) {
  if (s == "0") return AxisSource{0, 0.0};
  const bool negative = s.starts_with('-');
  if (negative) s.remove_prefix(1);
  if (s.size() != 1 || s[0] < 'x' || s[0] > 'z')
    return std::unexpected("expected x, -x, y, -y, z, -z or 0, got \"" + std::string(s) + "\"");
  return AxisSource{s[0] - 'x', negative ? -1.0 : 1.0};
}

}  // namespace

bool Manifest::is_silence(std::string_view label) const { return std::ranges::find(silence, label) != silence.end(); }

std::string_view to_string(FileFormat f) {
  switch (f) {
    case FileFormat::ag500_pos: return "ag500-pos";
    case FileFormat::ag501_pos: return "ag501-pos";
    case FileFormat::est: return "est";
    case FileFormat::mocha_ascii: return "mocha-ascii";
    case FileFormat::mview_mat: return "mview-mat";
  }
  return "?";
}

Manifest default_manifest() {
  Manifest m;
  m.format = FileFormat::ag500_pos;
  m.sample_rate_hz = 200.0;
  m.frame_time = FrameTime::start;
  m.head_corrected = false;
  m.description = "the paper's 10-sensor AG500 layout (built in)";
  m.reference_channel = {"1", "2", "3"};  // H1 nose bridge, H2 right ear, H3 left ear
  // Articulatory sensors in synth::Sensor order: T1 T2 T3 L2 L3 L1 L4, on sockets 8 9 10 5 6 4 7.
  m.articulatory_channel = {"8", "9", "10", "5", "6", "4", "7"};
  return m;
}

std::expected<Manifest, EmaError> parse_manifest(std::string_view text, std::string_view name) {
  auto fail = [&](std::string_view what) { return std::unexpected(EmaError{fmt::format("ema: {}: {}", name, what)}); };
  if (text.size() > kMaxManifestBytes) return fail(fmt::format("larger than {} bytes", kMaxManifestBytes));
  if (!nesting_within(text, kMaxManifestDepth)) return fail(fmt::format("nested deeper than {} levels", kMaxManifestDepth));
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::parse_error& e) {
    return fail(fmt::format("byte {}: expected JSON ({})", e.byte, e.what()));
  } catch (const json::out_of_range& e) {  // a number past double's range ("1e400"), found by fuzz/ema_manifest_fuzz.cpp
    return fail(fmt::format("expected JSON ({})", e.what()));
  }
  if (!doc.is_object()) return fail("expected a JSON object");
  Manifest m;
  m.articulatory_channel = {};
  m.reference_channel = {};
  try {
    auto format = choose<FileFormat>("format", doc.value("format", "ag500-pos"),
                                     {{"ag500-pos", FileFormat::ag500_pos},
                                      {"ag501-pos", FileFormat::ag501_pos},
                                      {"est", FileFormat::est},
                                      {"mocha-ascii", FileFormat::mocha_ascii},
                                      {"mview-mat", FileFormat::mview_mat}});
    if (!format) return fail(format.error());
    m.format = *format;
    m.description = doc.value("description", "");
    m.phone_set = doc.value("phone_set", "mandarin");
    if (m.phone_set.empty() || m.phone_set.size() > 64) return fail("phone_set: expected 1 to 64 characters");
    m.sample_rate_hz = doc.value("sample_rate_hz", m.format == FileFormat::ag500_pos ? 200.0 : 0.0);
    if (m.sample_rate_hz < 0) return fail("sample_rate_hz: expected a positive rate");
    auto scale_to_mm = choose<double>("units", doc.value("units", "mm"), {{"mm", 1.0}, {"cm", 10.0}, {"0.01mm", 0.01}});
    if (!scale_to_mm) return fail(scale_to_mm.error());
    m.scale_to_mm = *scale_to_mm;
    auto frame_time = choose<FrameTime>("frame_time", doc.value("frame_time", "start"),
                                        {{"start", FrameTime::start}, {"center", FrameTime::center}, {"column", FrameTime::column}});
    if (!frame_time) return fail(frame_time.error());
    m.frame_time = *frame_time;
    m.head_corrected = doc.value("head_corrected", false);
    if (doc.contains("axes")) {
      const auto axes = doc.at("axes").get<std::vector<std::string>>();
      if (axes.size() != 3) return fail("axes: expected three entries (fayin's x, y, z)");
      for (int a = 0; a < 3; ++a) {
        auto src = parse_axis(axes[static_cast<std::size_t>(a)]);
        if (!src) return fail("axes: " + src.error());
        m.axes[static_cast<std::size_t>(a)] = *src;
      }
    }
    if (doc.contains("columns")) m.columns = doc.at("columns").get<std::vector<std::string>>();
    if (m.format == FileFormat::mocha_ascii && m.columns.empty()) return fail("columns: required for format mocha-ascii");
    if (!doc.contains("channels") || !doc.at("channels").is_object()) return fail("channels: expected an object channel -> sensor");
    for (const auto& [channel, sensor_json] : doc.at("channels").items()) {
      const std::string sensor = sensor_json.get<std::string>();
      if (auto s = synth::find_sensor(sensor)) {
        m.articulatory_channel[static_cast<std::size_t>(*s)] = channel;
        continue;
      }
      bool found = false;
      const auto refs = synth::reference_sensors();
      for (std::size_t r = 0; r < refs.size(); ++r) {
        if (refs[r].role == sensor || refs[r].label == sensor) {
          m.reference_channel[r] = channel;
          found = true;
        }
      }
      if (!found) return fail("channels: \"" + channel + "\": \"" + sensor + "\" is not a sensor role or paper label");
    }
    if (doc.contains("labels")) {
      const json& labels = doc.at("labels");
      const std::string lf = labels.value("format", "mocha-lab");
      if (lf == "embedded") {
        m.embedded_labels = true;
      } else {
        auto f = parse_label_format(lf);
        if (!f) return fail("labels.format: " + f.error());
        m.label_format = *f;
      }
      m.label_suffix = labels.value("suffix", ".lab");
      m.label_tier = labels.value("tier", "");
      if (labels.contains("pair_names")) m.pair_names = labels.at("pair_names").get<std::vector<std::string>>();
    } else {
      m.embedded_labels = m.format == FileFormat::mview_mat;
    }
    if (m.embedded_labels && m.format != FileFormat::mview_mat) return fail("labels: \"embedded\" needs format mview-mat");
    if (doc.contains("silence")) m.silence = doc.at("silence").get<std::vector<std::string>>();
    if (doc.contains("static_interval_s")) {
      const auto v = doc.at("static_interval_s").get<std::vector<double>>();
      if (v.size() != 2 || !(v[0] >= 0 && v[1] > v[0])) return fail("static_interval_s: expected [start, end] seconds, start < end");
      m.static_interval_s = std::array<double, 2>{v[0], v[1]};
    }
  } catch (const json::exception& e) { return fail(std::string("expected ") + e.what()); }
  const bool any = std::ranges::any_of(m.articulatory_channel, [](const std::string& c) { return !c.empty(); });
  if (!any) return fail("channels: no articulatory sensor mapped");
  const bool refs = std::ranges::all_of(m.reference_channel, [](const std::string& c) { return !c.empty(); });
  if (!m.head_corrected && !refs) return fail("channels: head_corrected is false, so all three references (H1, H2, H3) must be mapped");
  return m;
}

}  // namespace fayin::ema
