#include "ema/recording.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <optional>

#include "ema/critical_sensors.hpp"
#include "ema/head_correction.hpp"
#include "ema/mview.hpp"

namespace fayin::ema {
namespace {

// Frame times of a time column may jitter by float rounding; more than this fraction of a frame is an
// irregular (unsupported) sampling.
constexpr double kMaxTimeJitter_frames = 0.05;
// A speech label may end up to one frame period plus this past the last frame (its end marks the end of the
// last frame's interval, written with rounding); later, the data were cut short.
constexpr double kLabelPastData_s = 0.002;

std::string file_name(const std::string& path) { return std::filesystem::path(path).filename().string(); }

std::expected<std::string, EmaError> read_text(const std::string& path) {
  auto bytes = read_file_bytes(path);
  if (!bytes) return std::unexpected(bytes.error());
  return std::string(reinterpret_cast<const char*>(bytes->data()), bytes->size());
}

std::string label_path(const std::string& data_path, const std::string& suffix) {
  std::filesystem::path p(data_path);
  return (p.parent_path() / p.stem()).string() + suffix;
}

// A recording cut short (at a frame or line boundary, so the reader cannot tell) leaves speech labels past
// its end: one that starts after the last frame, or ends more than a frame period past it. Trailing silence
// may run on (MOCHA's fsew0_001.lab ends 0.27 s after the data).
std::expected<void, EmaError> check_labels_within_data(const Manifest& manifest, const Recording& rec, std::string_view label_name) {
  const double last_s = rec.time_s(rec.frame_count() - 1);
  const double end_limit_s = last_s + 1.0 / rec.sample_rate_hz + kLabelPastData_s;
  for (std::size_t i = 0; i < rec.phones.size(); ++i) {
    const Segment& seg = rec.phones[i];
    if (manifest.is_silence(seg.label)) continue;
    if (seg.start_s <= last_s && seg.end_s <= end_limit_s) continue;
    const std::string where = seg.line > 0 ? fmt::format("line {}", seg.line) : fmt::format("PHONES({})", i + 1);
    return std::unexpected(
        EmaError{fmt::format("ema: {}: {}: speech segment \"{}\" [{}, {}] s runs past the data, which end at "
                             "{} s ({} frames; the recording is cut short)",
                             label_name, where, seg.label, seg.start_s, seg.end_s, last_s, rec.frame_count())});
  }
  return {};
}

// Whether the file's first line (within 4 KiB) is numbers and whitespace only.
bool numeric_first_line(const std::vector<std::byte>& bytes) {
  const std::string_view text(reinterpret_cast<const char*>(bytes.data()), std::min<std::size_t>(bytes.size(), 4096));
  const std::size_t end = text.find('\n');
  if (end == std::string_view::npos || end == 0) return false;
  bool digit = false;
  for (char c : text.substr(0, end)) {
    if (c >= '0' && c <= '9')
      digit = true;
    else if (std::string_view(" \t\r.+-eE").find(c) == std::string_view::npos)
      return false;
  }
  return digit;
}

// What a file's first bytes say it is, where they say it: a MAT file's text header (MAT 5 and 7.3 both begin
// "MATLAB"), an AG501 header line, an EST header; else MOCHA's headerless ASCII columns, whose first line is
// numbers and whitespace only (a float32 .pos frame is almost never printable text). A headerless AG500 .pos
// has no mark.
struct Recognised {
  FileFormat format;
  std::string_view what, manifest;  // the kind of file, and a manifest of the project's for it
};

std::optional<Recognised> recognise(const std::vector<std::byte>& bytes) {
  const std::string_view head(reinterpret_cast<const char*>(bytes.data()), std::min<std::size_t>(bytes.size(), 32));
  if (head.starts_with("MATLAB")) return Recognised{FileFormat::mview_mat, "a MATLAB MAT file", "data/manifests/haskins-f01.json"};
  if (head.starts_with("AG50xDATA_V")) return Recognised{FileFormat::ag501_pos, "an AG501 .pos file", "data/manifests/ag501-greek.json"};
  if (head.starts_with("EST_File Track")) return Recognised{FileFormat::est, "an EST track", ""};
  if (numeric_first_line(bytes))
    return Recognised{FileFormat::mocha_ascii, "text in columns of numbers (MOCHA's ASCII EMA)", "data/manifests/mocha-fsew0.json"};
  return std::nullopt;
}

// A file that says what it is, read with a manifest for another format: which format to ask for instead.
std::expected<void, EmaError> check_recognised(const Manifest& manifest, const std::vector<std::byte>& bytes, const std::string& name) {
  const std::optional<Recognised> r = recognise(bytes);
  if (!r || r->format == manifest.format) return {};
  if (r->format == FileFormat::est && manifest.format == FileFormat::mocha_ascii) return {};  // ASCII columns may carry the header
  const std::string example = r->manifest.empty() ? "" : fmt::format(", e.g. --manifest {}", r->manifest);
  return std::unexpected(
      EmaError{fmt::format("ema: {}: byte 0: this is {} (format \"{}\"), not {}: pass a manifest with \"format\": "
                           "\"{}\"{}",
                           name, r->what, to_string(r->format), to_string(manifest.format), to_string(r->format), example)});
}

}  // namespace

std::expected<RawRecording, EmaError> read_raw(const Manifest& manifest, const std::string& path) {
  const std::string name = file_name(path);
  auto bytes = read_file_bytes(path);
  if (!bytes) return std::unexpected(bytes.error());
  if (auto ok = check_recognised(manifest, *bytes, name); !ok) return std::unexpected(ok.error());
  if (manifest.format == FileFormat::mview_mat) return read_mview(path, *bytes);
  switch (manifest.format) {
    case FileFormat::ag500_pos: {
      auto pos = read_ag500_pos(*bytes, name);
      if (!pos) return std::unexpected(pos.error());
      return raw_from_pos(*pos, path);
    }
    case FileFormat::ag501_pos: {
      auto pos = read_ag501_pos(*bytes, name);
      if (!pos) return std::unexpected(pos.error());
      return raw_from_pos(*pos, path);
    }
    case FileFormat::est: {
      auto track = read_est_track(*bytes, name);
      if (!track) return std::unexpected(track.error());
      return raw_from_est(*track, path);
    }
    case FileFormat::mocha_ascii: {
      const std::string_view text(reinterpret_cast<const char*>(bytes->data()), bytes->size());
      auto track = read_est_columns(text, name, manifest.columns);
      if (!track) return std::unexpected(track.error());
      return raw_from_est(*track, path);
    }
    case FileFormat::mview_mat: break;
  }
  return std::unexpected(EmaError{"ema: " + name + ": unsupported format"});
}

std::expected<MappedFrames, EmaError> map_channels(const Manifest& manifest, const RawRecording& raw, std::string_view name) {
  auto fail = [&](std::string_view what) { return std::unexpected(EmaError{fmt::format("ema: {}: {}", name, what)}); };
  const std::size_t frames = raw.frame_count();
  if (frames == 0) return fail("no frames");
  // The first used value that is NaN or infinite, as an error naming where it sits in the file.
  auto check_finite = [&](const RawChannel& c) -> std::expected<void, EmaError> {
    for (std::size_t a = 0; a < 3; ++a) {
      const AxisSource& s = manifest.axes[a];
      if (s.sign == 0.0) continue;
      for (Eigen::Index f = 0; f < c.xyz.rows(); ++f) {
        if (std::isfinite(c.xyz(f, s.axis))) continue;
        const auto frame = static_cast<std::size_t>(f);
        const std::string where =
            raw.locate ? raw.locate(frame, c.column[static_cast<std::size_t>(s.axis)]) : fmt::format("frame {}", frame);
        return std::unexpected(
            EmaError{fmt::format("ema: {}: {}: frame {} channel {}: expected a finite number", name, where, frame, c.name)});
      }
    }
    return {};
  };
  auto convert = [&](const RawChannel& c, Eigen::Index f) {
    Eigen::RowVector3d v;
    for (std::size_t a = 0; a < 3; ++a) {
      const AxisSource& s = manifest.axes[a];
      v(static_cast<Eigen::Index>(a)) = s.sign == 0.0 ? 0.0 : s.sign * c.xyz(f, s.axis) * manifest.scale_to_mm;
    }
    return v;
  };
  MappedFrames out;
  out.articulatory.assign(frames, synth::Pose::Zero());
  const auto sensors = synth::articulatory_sensors();
  for (std::size_t s = 0; s < synth::kSensorCount; ++s) {
    const std::string& channel = manifest.articulatory_channel[s];
    if (channel.empty()) continue;
    const RawChannel* c = raw.find(channel);
    if (!c) return fail(fmt::format("the manifest maps channel \"{}\" to {}, but the file has no such channel", channel, sensors[s].role));
    if (auto ok = check_finite(*c); !ok) return std::unexpected(ok.error());
    out.present[s] = true;
    for (std::size_t f = 0; f < frames; ++f)
      out.articulatory[f].row(static_cast<Eigen::Index>(s)) = convert(*c, static_cast<Eigen::Index>(f));
  }
  const bool have_refs = std::ranges::all_of(manifest.reference_channel, [](const std::string& c) { return !c.empty(); });
  if (have_refs) {
    out.references.assign(frames, ReferencePose::Zero());
    for (std::size_t r = 0; r < synth::kReferenceCount; ++r) {
      const RawChannel* c = raw.find(manifest.reference_channel[r]);
      if (!c)
        return fail(fmt::format("the manifest maps channel \"{}\" to {}, but the file has no such channel", manifest.reference_channel[r],
                                synth::reference_sensors()[r].role));
      if (auto ok = check_finite(*c); !ok) return std::unexpected(ok.error());
      for (std::size_t f = 0; f < frames; ++f)
        out.references[f].row(static_cast<Eigen::Index>(r)) = convert(*c, static_cast<Eigen::Index>(f));
    }
  }
  // Frame times.
  double rate = raw.sample_rate_hz;
  if (manifest.sample_rate_hz > 0 && rate > 0 && std::abs(manifest.sample_rate_hz - rate) > 1e-6)
    return fail(fmt::format("the file says {} Hz, the manifest {} Hz", rate, manifest.sample_rate_hz));
  if (rate <= 0) rate = manifest.sample_rate_hz;
  if (manifest.frame_time == FrameTime::column) {
    if (raw.time_s.size() != frames) return fail("frame_time is \"column\" but the file has no time column");
    for (std::size_t f = 0; f < frames; ++f)
      if (!std::isfinite(raw.time_s[f]))
        return fail(fmt::format("{}: frame {} time: expected a finite number", raw.locate ? raw.locate(f, 0) : "", f));
    if (rate <= 0 && frames > 1) rate = (static_cast<double>(frames) - 1) / (raw.time_s.back() - raw.time_s.front());
    if (!(rate > 0)) return fail("no sample rate (give sample_rate_hz in the manifest)");
    for (std::size_t f = 0; f < frames; ++f) {
      const double expected = raw.time_s.front() + static_cast<double>(f) / rate;
      if (std::abs(raw.time_s[f] - expected) * rate > kMaxTimeJitter_frames)
        return fail(fmt::format("line {}: frame time {} s, expected {} s at {} Hz (irregular sampling is not supported)", f + 1,
                                raw.time_s[f], expected, rate));
    }
    out.time_s.assign(raw.time_s.begin(), raw.time_s.end());
    // The first time is exact; later ones are written rounded, so rebuild them from the rate.
    for (std::size_t f = 0; f < frames; ++f) out.time_s[f] = raw.time_s.front() + static_cast<double>(f) / rate;
  } else {
    if (!(rate > 0)) return fail("no sample rate (give sample_rate_hz in the manifest)");
    const double offset = manifest.frame_time == FrameTime::center ? 0.5 : 0.0;
    out.time_s.resize(frames);
    for (std::size_t f = 0; f < frames; ++f) out.time_s[f] = (static_cast<double>(f) + offset) / rate;
  }
  return out;
}

std::expected<std::array<double, 2>, EmaError> find_static_interval(const Manifest& manifest, const std::vector<Segment>& phones,
                                                                    double first_frame_s, std::string_view name) {
  if (manifest.static_interval_s) return *manifest.static_interval_s;
  std::array<double, 2> best{0, 0};
  double previous_end = first_frame_s;
  auto consider = [&](double a, double b) {
    if (b - a > best[1] - best[0]) best = {a, b};
  };
  for (const Segment& s : phones) {
    if (!manifest.is_silence(s.label)) {
      consider(previous_end, s.start_s);  // an unlabelled gap before the first phone
      break;
    }
    consider(std::max(previous_end, s.start_s), s.end_s);
    previous_end = std::max(previous_end, s.end_s);
  }
  if (best[1] - best[0] <= 0)
    return std::unexpected(
        EmaError{fmt::format("ema: {}: no silence before the first phone to take the static frame from "
                             "(expected a silence label, or static_interval_s in the manifest)",
                             name)});
  return best;
}

synth::Pose median_pose(const std::vector<synth::Pose>& frames, std::size_t begin, std::size_t end) {
  synth::Pose out = synth::Pose::Zero();
  std::vector<double> column;
  for (int s = 0; s < synth::kSensorCount; ++s) {
    for (int a = 0; a < synth::kAxisCount; ++a) {
      column.clear();
      for (std::size_t f = begin; f < end; ++f) column.push_back(frames[f](s, a));
      if (column.empty()) continue;
      auto mid = column.begin() + static_cast<std::ptrdiff_t>(column.size() / 2);
      std::nth_element(column.begin(), mid, column.end());
      double m = *mid;
      if (column.size() % 2 == 0) m = 0.5 * (m + *std::max_element(column.begin(), mid));
      out(s, a) = m;
    }
  }
  return out;
}

std::size_t key_frame(const std::vector<synth::Pose>& frames, const SensorMask& present, const synth::Pose& static_mm, std::size_t begin,
                      std::size_t end) {
  std::size_t best = begin;
  double best_distance = -1;
  for (std::size_t f = begin; f < end; ++f) {
    double d2 = 0;
    for (int s = 0; s < synth::kSensorCount; ++s)
      if (present[static_cast<std::size_t>(s)]) d2 += (frames[f].row(s) - static_mm.row(s)).squaredNorm();
    if (d2 > best_distance) {
      best_distance = d2;
      best = f;
    }
  }
  return best;
}

std::size_t frame_at(const Recording& r, double t_s) {
  const double x = std::ceil((t_s - r.t0_s) * r.sample_rate_hz - 1e-9);
  if (x <= 0) return 0;
  return std::min(static_cast<std::size_t>(x), r.frame_count());
}

std::expected<Recording, EmaError> load_recording(const Manifest& manifest, const std::string& path) {
  const std::string name = file_name(path);
  auto raw = read_raw(manifest, path);
  if (!raw) return std::unexpected(raw.error());
  auto mapped = map_channels(manifest, *raw, name);
  if (!mapped) return std::unexpected(mapped.error());

  Recording rec;
  rec.name = std::filesystem::path(path).stem().string();
  rec.source = name;
  rec.present = mapped->present;
  rec.t0_s = mapped->time_s.front();
  rec.sample_rate_hz = mapped->time_s.size() > 1 ? 1.0 / (mapped->time_s[1] - mapped->time_s[0])
                                                 : (raw->sample_rate_hz > 0 ? raw->sample_rate_hz : manifest.sample_rate_hz);
  if (manifest.embedded_labels) {
    rec.phones = raw->phones;
    rec.words = raw->words;
    if (rec.phones.empty()) return std::unexpected(EmaError{"ema: " + name + ": expected PHONES labels inside the file"});
  } else {
    const std::string lp = label_path(path, manifest.label_suffix);
    auto text = read_text(lp);
    if (!text) return std::unexpected(EmaError{text.error().message + " (the label file of " + name + ")"});
    auto labels = read_labels(*text, file_name(lp), manifest.label_format, manifest.label_tier, manifest.pair_names);
    if (!labels) return std::unexpected(labels.error());
    rec.phones = std::move(*labels);
  }
  rec.position_mm = std::move(mapped->articulatory);
  if (auto ok =
          check_labels_within_data(manifest, rec, manifest.embedded_labels ? name : file_name(label_path(path, manifest.label_suffix)));
      !ok)
    return std::unexpected(ok.error());

  auto interval = find_static_interval(manifest, rec.phones, rec.t0_s, name);
  if (!interval) return std::unexpected(interval.error());
  rec.static_interval_s = *interval;
  const std::size_t s0 = frame_at(rec, (*interval)[0]);
  const std::size_t s1 = std::max(frame_at(rec, (*interval)[1]), std::min(s0 + 1, rec.frame_count()));
  if (s0 >= rec.frame_count())
    return std::unexpected(
        EmaError{fmt::format("ema: {}: static interval [{}, {}] s lies after the last frame", name, (*interval)[0], (*interval)[1])});
  if (!manifest.head_corrected) {
    ReferencePose static_refs = ReferencePose::Zero();
    for (std::size_t f = s0; f < s1; ++f) static_refs += mapped->references[f];
    static_refs /= static_cast<double>(s1 - s0);
    auto ok = head_correct(rec.position_mm, mapped->references, static_refs, name);
    if (!ok) return std::unexpected(ok.error());
  }
  rec.static_mm = median_pose(rec.position_mm, s0, s1);
  for (Segment& seg : rec.phones) {
    if (manifest.is_silence(seg.label)) continue;
    std::size_t b = frame_at(rec, seg.start_s);
    std::size_t e = frame_at(rec, seg.end_s);
    if (b >= rec.frame_count()) continue;  // unreachable after check_labels_within_data; kept as a guard
    if (e <= b) e = b + 1;                 // shorter than a frame: the frame at its start
    seg.key_s = rec.time_s(key_frame(rec.position_mm, rec.present, rec.static_mm, b, e));
  }
  return rec;
}

synth::Pose key_displacement(const Recording& r, double key_s) {
  synth::Pose d = r.position_mm[frame_at(r, key_s)] - r.static_mm;  // R_p = key - static
  for (std::size_t s = 0; s < synth::kSensorCount; ++s)
    if (!r.present[s]) d.row(static_cast<Eigen::Index>(s)).setZero();
  return d;
}

void average_tokens(const std::vector<synth::Pose>& tokens, synth::PhonemeTarget& t) {
  t.tokens = static_cast<int>(tokens.size());
  t.displacement_mm.setZero();
  t.spread_mm.setZero();
  for (const synth::Pose& d : tokens) t.displacement_mm += d;
  t.displacement_mm /= static_cast<double>(tokens.size());
  for (const synth::Pose& d : tokens) t.spread_mm += (d - t.displacement_mm).cwiseAbs2();
  t.spread_mm = (t.spread_mm / static_cast<double>(tokens.size())).cwiseSqrt();
}

double median_key_fraction(std::vector<double> fractions) {
  if (fractions.empty()) return 0.5;
  const auto middle = fractions.begin() + static_cast<std::ptrdiff_t>(fractions.size() / 2);
  std::ranges::nth_element(fractions, middle);
  if (fractions.size() % 2 == 1) return *middle;
  return 0.5 * (*middle + *std::ranges::max_element(fractions.begin(), middle));
}

synth::Speaker build_speaker(const std::string& id, const std::string& name, const std::vector<Recording>& recordings,
                             const Manifest& manifest, const std::string& sources) {
  synth::Speaker speaker;
  speaker.id = id;
  speaker.name = name;
  speaker.provenance = synth::Provenance::recording;
  speaker.sources = sources;
  std::array<int, synth::kSensorCount> rest_count{};
  std::map<std::string, std::vector<synth::Pose>, std::less<>> tokens;
  std::map<std::string, std::vector<double>, std::less<>> fractions;  // (key - start) / (end - start) per token
  for (const Recording& r : recordings) {
    for (std::size_t s = 0; s < synth::kSensorCount; ++s) {
      if (!r.present[s]) continue;
      speaker.rest_mm.row(static_cast<Eigen::Index>(s)) += r.static_mm.row(static_cast<Eigen::Index>(s));
      ++rest_count[s];
    }
    for (const Segment& seg : r.phones) {
      if (manifest.is_silence(seg.label) || std::isnan(seg.key_s)) continue;
      tokens[seg.label].push_back(key_displacement(r, seg.key_s));
      if (seg.end_s > seg.start_s)
        fractions[seg.label].push_back(std::clamp((seg.key_s - seg.start_s) / (seg.end_s - seg.start_s), 0.0, 1.0));
    }
  }
  for (std::size_t s = 0; s < synth::kSensorCount; ++s)
    if (rest_count[s] > 0) speaker.rest_mm.row(static_cast<Eigen::Index>(s)) /= rest_count[s];
  const CriticalTable* critical = critical_table(manifest.phone_set);
  for (const auto& [phone, list] : tokens) {
    synth::PhonemeTarget t;
    t.provenance = synth::Provenance::recording;
    average_tokens(list, t);
    if (critical != nullptr)
      if (auto dominance = critical_dominance(*critical, phone)) t.dominance = *dominance;  // else 1 on every sensor
    if (auto f = fractions.find(phone); f != fractions.end()) t.key_fraction = median_key_fraction(f->second);
    speaker.targets.emplace(phone, t);
  }
  return speaker;
}

}  // namespace fayin::ema
