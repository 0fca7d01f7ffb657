#include "store/recordings.hpp"

#include "store/speakers.hpp"
#include "text/front_end.hpp"
#include "text/hanzi.hpp"
#include "text/utf8.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cctype>
#include <cmath>

namespace fayin::store {
namespace {

using Result = std::expected<void, StoreError>;

Result insert_labels(Statement& stmt, std::int64_t id, std::string_view tier, const std::vector<ema::Segment>& segments) {
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const ema::Segment& s = segments[i];
    stmt.reset();
    stmt.bind(1, id).bind(2, tier).bind(3, static_cast<std::int64_t>(i)).bind(4, s.label).bind(5, s.start_s).bind(6, s.end_s);
    if (!std::isnan(s.key_s)) stmt.bind(7, s.key_s);  // else NULL (cleared bindings)
    if (auto ok = stmt.run(); !ok) return ok;
  }
  return {};
}

Result insert_recording(Database& db, const std::string& speaker_id, const ema::Recording& r, std::string_view manifest) {
  auto ins = db.prepare(
      "INSERT INTO recordings (speaker_id, name, source, manifest, sample_rate_hz, t0_s, frame_count, static_start_s,"
      " static_end_s) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9) RETURNING id");
  if (!ins) return std::unexpected(ins.error());
  ins->bind(1, speaker_id)
      .bind(2, r.name)
      .bind(3, r.source)
      .bind(4, manifest)
      .bind(5, r.sample_rate_hz)
      .bind(6, r.t0_s)
      .bind(7, static_cast<std::int64_t>(r.frame_count()))
      .bind(8, r.static_interval_s[0])
      .bind(9, r.static_interval_s[1]);
  auto row = ins->step();
  if (!row) return std::unexpected(row.error());
  const std::int64_t id = ins->integer(0);
  if (auto ok = ins->run(); !ok) return ok;
  auto sensor =
      db.prepare("INSERT INTO recording_sensors (recording_id, sensor, static_x_mm, static_y_mm, static_z_mm) VALUES (?1, ?2, ?3, ?4, ?5)");
  auto frame = db.prepare("INSERT INTO recording_frames (recording_id, frame, sensor, x_mm, y_mm, z_mm) VALUES (?1, ?2, ?3, ?4, ?5, ?6)");
  auto label = db.prepare(
      "INSERT INTO recording_labels (recording_id, tier, ordinal, label, start_s, end_s, key_s) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7)");
  if (!sensor) return std::unexpected(sensor.error());
  if (!frame) return std::unexpected(frame.error());
  if (!label) return std::unexpected(label.error());
  const auto sensors = synth::articulatory_sensors();
  for (int s = 0; s < synth::kSensorCount; ++s) {
    if (!r.present[static_cast<std::size_t>(s)]) continue;
    const std::string_view role = sensors[static_cast<std::size_t>(s)].role;
    sensor->reset();
    sensor->bind(1, id).bind(2, role);
    for (int a = 0; a < synth::kAxisCount; ++a) sensor->bind(3 + a, r.static_mm(s, a));
    if (auto ok = sensor->run(); !ok) return ok;
    for (std::size_t f = 0; f < r.frame_count(); ++f) {
      frame->reset();
      frame->bind(1, id).bind(2, static_cast<std::int64_t>(f)).bind(3, role);
      for (int a = 0; a < synth::kAxisCount; ++a) frame->bind(4 + a, r.position_mm[f](s, a));
      if (auto ok = frame->run(); !ok) return ok;
    }
  }
  if (auto ok = insert_labels(*label, id, "phones", r.phones); !ok) return ok;
  return insert_labels(*label, id, "words", r.words);
}

template <typename Fn>
Result each_row(Statement& stmt, Fn&& fn) {
  while (true) {
    auto row = stmt.step();
    if (!row) return std::unexpected(row.error());
    if (!*row) return {};
    fn();
  }
}

}  // namespace

std::expected<void, StoreError> save_imported_speaker(Database& db, const synth::Speaker& speaker, std::string_view phone_set,
                                                      const std::vector<ema::Recording>& recordings,
                                                      std::string_view manifest_description) {
  return db.transaction([&]() -> Result {
    if (auto ok = replace_speaker_rows(db, speaker, phone_set); !ok) return ok;
    for (const ema::Recording& r : recordings) {
      if (auto ok = insert_recording(db, speaker.id, r, manifest_description); !ok)
        return std::unexpected(StoreError{ok.error().message + " (recording " + r.name + ")"});
    }
    return {};
  });
}

// The speaker's recordings in name order, or only the one called *name when name is not null (a clip of one
// recording need not read every recording's frames).
static std::expected<std::vector<ema::Recording>, StoreError> load_matching(Database& db, std::string_view speaker_id,
                                                                            const std::string_view* name) {
  auto head = db.prepare(
      "SELECT id, name, source, sample_rate_hz, t0_s, frame_count, static_start_s, static_end_s FROM recordings"
      " WHERE speaker_id = ?1 AND (?2 IS NULL OR name = ?2) ORDER BY name");
  if (!head) return std::unexpected(head.error());
  head->bind(1, speaker_id);
  if (name) head->bind(2, *name);
  std::vector<std::int64_t> ids;
  std::vector<ema::Recording> out;
  if (auto ok = each_row(*head,
                         [&] {
                           ema::Recording r;
                           ids.push_back(head->integer(0));
                           r.name = head->text(1);
                           r.source = head->text(2);
                           r.sample_rate_hz = head->real(3);
                           r.t0_s = head->real(4);
                           r.position_mm.assign(static_cast<std::size_t>(head->integer(5)), synth::Pose::Zero());
                           r.static_interval_s = {head->real(6), head->real(7)};
                           out.push_back(std::move(r));
                         });
      !ok)
    return std::unexpected(ok.error());
  auto sensors = db.prepare(
      "SELECT s.ordinal, r.static_x_mm, r.static_y_mm, r.static_z_mm FROM recording_sensors r JOIN sensors s ON s.role = r.sensor"
      " WHERE r.recording_id = ?1 AND s.kind = 'articulatory'");
  auto frames = db.prepare(
      "SELECT s.ordinal, f.frame, f.x_mm, f.y_mm, f.z_mm FROM recording_frames f JOIN sensors s ON s.role = f.sensor"
      " WHERE f.recording_id = ?1");
  auto labels = db.prepare(
      "SELECT tier, label, start_s, end_s, key_s, key_s IS NULL FROM recording_labels WHERE recording_id = ?1 ORDER BY tier, ordinal");
  if (!sensors) return std::unexpected(sensors.error());
  if (!frames) return std::unexpected(frames.error());
  if (!labels) return std::unexpected(labels.error());
  for (std::size_t i = 0; i < out.size(); ++i) {
    ema::Recording& r = out[i];
    sensors->reset();
    sensors->bind(1, ids[i]);
    if (auto ok = each_row(*sensors,
                           [&] {
                             const auto s = static_cast<int>(sensors->integer(0));
                             r.present[static_cast<std::size_t>(s)] = true;
                             for (int a = 0; a < synth::kAxisCount; ++a) r.static_mm(s, a) = sensors->real(1 + a);
                           });
        !ok)
      return std::unexpected(ok.error());
    frames->reset();
    frames->bind(1, ids[i]);
    bool bad_frame = false;
    std::size_t rows = 0;
    if (auto ok = each_row(*frames,
                           [&] {
                             ++rows;
                             const auto s = static_cast<int>(frames->integer(0));
                             const auto f = static_cast<std::size_t>(frames->integer(1));
                             if (f >= r.position_mm.size()) {
                               bad_frame = true;
                               return;
                             }
                             for (int a = 0; a < synth::kAxisCount; ++a) r.position_mm[f](s, a) = frames->real(2 + a);
                           });
        !ok)
      return std::unexpected(ok.error());
    if (bad_frame) return std::unexpected(StoreError{"store: recording " + r.name + ": frame index beyond frame_count"});
    // (frame, sensor) is the key, so a complete recording has exactly frame_count rows per recorded sensor.
    const auto present = static_cast<std::size_t>(std::ranges::count(r.present, true));
    if (rows != r.position_mm.size() * present)
      return std::unexpected(StoreError{fmt::format("store: recording {}: {} frame rows, expected {} ({} frames x {} sensors)", r.name,
                                                    rows, r.position_mm.size() * present, r.position_mm.size(), present)});
    labels->reset();
    labels->bind(1, ids[i]);
    if (auto ok = each_row(*labels,
                           [&] {
                             ema::Segment s{labels->text(1), labels->real(2), labels->real(3)};
                             if (labels->integer(5) == 0) s.key_s = labels->real(4);
                             (labels->text(0) == "phones" ? r.phones : r.words).push_back(std::move(s));
                           });
        !ok)
      return std::unexpected(ok.error());
  }
  return out;
}

std::expected<std::vector<ema::Recording>, StoreError> load_recordings(Database& db, std::string_view speaker_id) {
  return load_matching(db, speaker_id, nullptr);
}

std::expected<std::string, StoreError> speaker_phone_set(Database& db, std::string_view speaker_id) {
  auto row = find_speaker(db, "phone_set", speaker_id);
  if (!row) return std::unexpected(row.error());
  return row->text(0);
}

std::expected<ema::Recording, StoreError> load_recording(Database& db, std::string_view speaker_id, std::string_view name) {
  auto found = load_matching(db, speaker_id, &name);
  if (!found) return std::unexpected(found.error());
  if (found->empty())
    return std::unexpected(StoreError{
        "recording '" + std::string(name.substr(0, 256)) + "' of speaker '" + std::string(speaker_id.substr(0, 64)) + "' not found", true});
  return std::move(found->front());
}

namespace {

// Word labels that mark a pause rather than say anything; every other label is part of what the recording says.
bool is_pause_mark(std::string_view label) {
  while (!label.empty() && (label.front() == ' ' || label.front() == '\t')) label.remove_prefix(1);
  while (!label.empty() && (label.back() == ' ' || label.back() == '\t')) label.remove_suffix(1);
  std::string lower(label);
  std::ranges::transform(lower, lower.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return lower.empty() || lower == "sil" || lower == "sp" || lower == "#" || lower == "pau";
}

// Whether the code point at the end (or the start) of a label is a Hanzi: two labels that meet on Hanzi are
// one run of characters (银 + 行 is the word 银行, yin2 hang2, not 行 xing2 alone).
bool ends_in_hanzi(std::string_view label) {
  const auto cps = text::decode_utf8(label);
  return cps && !cps->empty() && text::is_hanzi(cps->back().value);
}
bool starts_with_hanzi(std::string_view label) {
  const auto cps = text::decode_utf8(label);
  return cps && !cps->empty() && text::is_hanzi(cps->front().value);
}

// The tone-numbered reading of a recording's word labels (in ordinal order) read as one text: pause marks left
// out, labels joined (without a space between Hanzi, with one otherwise) and the whole read by the front end.
// Empty when a label other than a pause mark cannot be read (the labels then say something the front end does
// not know, so they are not the text), or when only pause marks are left.
std::string reading_of_labels(const std::vector<std::string>& labels) {
  std::string joined;
  for (const std::string& label : labels) {
    if (is_pause_mark(label)) continue;
    auto alone = text::parse_text(label);
    if (!alone || alone->empty()) return "";
    if (!joined.empty() && !(ends_in_hanzi(joined) && starts_with_hanzi(label))) joined += ' ';
    joined += label;
  }
  if (joined.empty()) return "";
  auto read = text::parse_text(joined);
  if (!read) return "";
  return text::to_tone_numbered(*read);
}

std::string reading_of_name(std::string name) {
  std::ranges::replace(name, '_', ' ');
  auto read = text::parse_text(name);
  if (!read) return "";
  return text::to_tone_numbered(*read);
}

}  // namespace

std::expected<std::map<std::string, std::string>, StoreError> recordings_by_text(Database& db, std::string_view speaker_id) {
  // One row per word label (or one with a NULL label for a recording without any), in name then ordinal order;
  // the labels are joined here, not by group_concat, whose order SQLite does not promise.
  auto stmt = db.prepare(
      "SELECT r.name, l.label FROM recordings r LEFT JOIN recording_labels l ON l.recording_id = r.id AND l.tier = 'words'"
      " WHERE r.speaker_id = ?1 ORDER BY r.name, l.ordinal");
  if (!stmt) return std::unexpected(stmt.error());
  stmt->bind(1, speaker_id);
  std::map<std::string, std::string> out;
  std::string name;
  std::vector<std::string> labels;
  bool any = false;
  // Recordings come in name order and emplace keeps what is there: the first recording in name order whose
  // labels or name read as a text is that text's.
  const auto finish = [&] {
    if (!any) return;
    if (std::string reading = reading_of_labels(labels); !reading.empty()) out.emplace(std::move(reading), name);
    if (std::string reading = reading_of_name(name); !reading.empty()) out.emplace(std::move(reading), name);
  };
  while (true) {
    auto row = stmt->step();
    if (!row) return std::unexpected(row.error());
    if (!*row) break;
    std::string row_name = stmt->text(0);
    if (!any || row_name != name) {
      finish();
      name = std::move(row_name);
      labels.clear();
      any = true;
    }
    if (!stmt->is_null(1)) labels.push_back(stmt->text(1));
  }
  finish();
  return out;
}

std::expected<std::optional<std::string>, StoreError> recording_of_text(Database& db, std::string_view speaker_id,
                                                                        std::string_view canonical_text) {
  if (canonical_text.empty()) return std::nullopt;
  auto by_text = recordings_by_text(db, speaker_id);
  if (!by_text) return std::unexpected(by_text.error());
  const auto it = by_text->find(std::string(canonical_text));
  if (it == by_text->end()) return std::nullopt;
  return it->second;
}

}  // namespace fayin::store
