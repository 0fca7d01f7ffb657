#include "store/speakers.hpp"

#include <bitset>
#include <map>

#include "text/phoneme.hpp"

namespace fayin::store {
namespace {

bool valid_ordinal(std::int64_t ordinal) { return ordinal >= 0 && ordinal < synth::kSensorCount; }

// A store whose rows contradict the schema's invariants (edited by hand, or damaged).
StoreError damaged(const Database& db, std::string_view speaker, std::string_view what) {
  return StoreError{"store: " + db.name() + ": speaker " + std::string(speaker) + ": " + std::string(what) + " (damaged store?)"};
}

synth::Provenance provenance_from(std::string_view s) {
  return s == "recording" ? synth::Provenance::recording : synth::Provenance::estimate;
}

std::expected<void, StoreError> insert_sensors(Database& db, std::span<const synth::SensorInfo> sensors, std::string_view kind) {
  auto stmt = db.prepare("INSERT OR IGNORE INTO sensors (role, label, kind, ordinal) VALUES (?1, ?2, ?3, ?4)");
  if (!stmt) return std::unexpected(stmt.error());
  for (std::size_t i = 0; i < sensors.size(); ++i) {
    stmt->reset();
    if (auto ok = stmt->bind(1, sensors[i].role).bind(2, sensors[i].label).bind(3, kind).bind(4, static_cast<int>(i)).run(); !ok) return ok;
  }
  return {};
}

std::expected<void, StoreError> insert_targets(Database& db, const synth::Speaker& speaker) {
  auto rest = db.prepare("INSERT INTO rest_positions (speaker_id, sensor, x_mm, y_mm, z_mm) VALUES (?1, ?2, ?3, ?4, ?5)");
  if (!rest) return std::unexpected(rest.error());
  const auto sensors = synth::articulatory_sensors();
  for (int s = 0; s < synth::kSensorCount; ++s) {
    rest->reset();
    rest->bind(1, speaker.id).bind(2, sensors[s].role);
    for (int a = 0; a < synth::kAxisCount; ++a) rest->bind(3 + a, speaker.rest_mm(s, a));
    if (auto ok = rest->run(); !ok) return ok;
  }
  auto target = db.prepare(
      "INSERT INTO phoneme_targets (speaker_id, phoneme, sensor, dx_mm, dy_mm, dz_mm, dominance,"
      " sx_mm, sy_mm, sz_mm, tokens, provenance, key_fraction) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13)");
  if (!target) return std::unexpected(target.error());
  for (const auto& [phoneme, t] : speaker.targets) {
    for (int s = 0; s < synth::kSensorCount; ++s) {
      target->reset();
      target->bind(1, speaker.id).bind(2, phoneme).bind(3, sensors[s].role);
      for (int a = 0; a < synth::kAxisCount; ++a) {
        target->bind(4 + a, t.displacement_mm(s, a));
        target->bind(8 + a, t.spread_mm(s, a));
      }
      target->bind(7, t.dominance(s)).bind(11, t.tokens).bind(12, synth::to_string(t.provenance)).bind(13, t.key_fraction);
      if (auto ok = target->run(); !ok)
        return std::unexpected(StoreError{ok.error().message + " (speaker " + speaker.id + ", phoneme " + phoneme + ")"});
    }
  }
  return {};
}

}  // namespace

std::expected<void, StoreError> seed_reference_data(Database& db) {
  return db.transaction([&]() -> std::expected<void, StoreError> {
    if (auto ok = insert_sensors(db, synth::articulatory_sensors(), "articulatory"); !ok) return ok;
    if (auto ok = insert_sensors(db, synth::reference_sensors(), "reference"); !ok) return ok;
    auto stmt = db.prepare("INSERT OR IGNORE INTO phonemes (id, ipa, manner, aspirated, ordinal) VALUES (?1, ?2, ?3, ?4, ?5)");
    if (!stmt) return std::unexpected(stmt.error());
    const auto inventory = text::phoneme_inventory();
    for (std::size_t i = 0; i < inventory.size(); ++i) {
      const text::Phoneme& p = inventory[i];
      stmt->reset();
      if (auto ok = stmt->bind(1, p.id)
                        .bind(2, p.ipa)
                        .bind(3, text::to_string(p.manner))
                        .bind(4, p.aspirated ? 1 : 0)
                        .bind(5, static_cast<int>(i))
                        .run();
          !ok)
        return ok;
    }
    return {};
  });
}

std::expected<void, StoreError> replace_speaker_rows(Database& db, const synth::Speaker& speaker, std::string_view phone_set) {
  auto del = db.prepare("DELETE FROM speakers WHERE id = ?1");  // cascades to targets, rest, recordings
  if (!del) return std::unexpected(del.error());
  if (auto ok = del->bind(1, speaker.id).run(); !ok) return ok;
  auto ins = db.prepare("INSERT INTO speakers (id, name, provenance, sources, phone_set) VALUES (?1, ?2, ?3, ?4, ?5)");
  if (!ins) return std::unexpected(ins.error());
  if (auto ok = ins->bind(1, speaker.id)
                    .bind(2, speaker.name)
                    .bind(3, synth::to_string(speaker.provenance))
                    .bind(4, speaker.sources)
                    .bind(5, phone_set)
                    .run();
      !ok)
    return ok;
  return insert_targets(db, speaker);
}

std::expected<void, StoreError> save_speaker(Database& db, const synth::Speaker& speaker) {
  return db.transaction([&] { return replace_speaker_rows(db, speaker, kMandarinPhoneSet); });
}

std::expected<Statement, StoreError> find_speaker(Database& db, std::string_view columns, std::string_view id) {
  auto row = db.prepare("SELECT " + std::string(columns) + " FROM speakers WHERE id = ?1");
  if (!row) return std::unexpected(row.error());
  row->bind(1, id);
  auto found = row->step();
  if (!found) return std::unexpected(found.error());
  if (!*found) return std::unexpected(StoreError{"speaker '" + std::string(id) + "' not found", true});
  return row;
}

std::expected<synth::Speaker, StoreError> load_speaker(Database& db, std::string_view id) {
  auto head = find_speaker(db, "id, name, provenance, sources", id);
  if (!head) return std::unexpected(head.error());
  synth::Speaker speaker;
  speaker.id = head->text(0);
  speaker.name = head->text(1);
  speaker.provenance = provenance_from(head->text(2));
  speaker.sources = head->text(3);

  auto rest = db.prepare(
      "SELECT s.ordinal, r.x_mm, r.y_mm, r.z_mm FROM rest_positions r JOIN sensors s ON s.role = r.sensor"
      " WHERE r.speaker_id = ?1 AND s.kind = 'articulatory'");
  if (!rest) return std::unexpected(rest.error());
  rest->bind(1, id);
  std::bitset<synth::kSensorCount> rest_seen;
  while (true) {
    auto row = rest->step();
    if (!row) return std::unexpected(row.error());
    if (!*row) break;
    const std::int64_t s = rest->integer(0);
    if (!valid_ordinal(s)) return std::unexpected(damaged(db, speaker.id, "sensor ordinal " + std::to_string(s)));
    for (int a = 0; a < synth::kAxisCount; ++a) speaker.rest_mm(static_cast<int>(s), a) = rest->real(1 + a);
    rest_seen.set(static_cast<std::size_t>(s));
  }
  if (!rest_seen.all()) return std::unexpected(damaged(db, speaker.id, "rest positions incomplete"));

  auto targets = db.prepare(
      "SELECT t.phoneme, s.ordinal, t.dx_mm, t.dy_mm, t.dz_mm, t.dominance, t.sx_mm, t.sy_mm, t.sz_mm, t.tokens,"
      " t.provenance, t.key_fraction FROM phoneme_targets t JOIN sensors s ON s.role = t.sensor WHERE t.speaker_id = ?1"
      " AND s.kind = 'articulatory'");
  if (!targets) return std::unexpected(targets.error());
  targets->bind(1, id);
  std::map<std::string, std::bitset<synth::kSensorCount>, std::less<>> target_seen;
  while (true) {
    auto row = targets->step();
    if (!row) return std::unexpected(row.error());
    if (!*row) break;
    const std::string phoneme = targets->text(0);
    const std::int64_t ordinal = targets->integer(1);
    if (!valid_ordinal(ordinal))
      return std::unexpected(damaged(db, speaker.id, "phoneme " + phoneme + ": sensor ordinal " + std::to_string(ordinal)));
    target_seen[phoneme].set(static_cast<std::size_t>(ordinal));
    synth::PhonemeTarget& t = speaker.targets[phoneme];
    const auto s = static_cast<int>(ordinal);
    for (int a = 0; a < synth::kAxisCount; ++a) {
      t.displacement_mm(s, a) = targets->real(2 + a);
      t.spread_mm(s, a) = targets->real(6 + a);
    }
    t.dominance(s) = targets->real(5);
    t.tokens = static_cast<int>(targets->integer(9));
    t.provenance = provenance_from(targets->text(10));
    t.key_fraction = targets->real(11);
  }
  for (const auto& [phoneme, seen] : target_seen) {
    if (!seen.all()) return std::unexpected(damaged(db, speaker.id, "phoneme " + phoneme + ": sensors missing"));
  }
  return speaker;
}

std::expected<std::vector<SpeakerSummary>, StoreError> list_speakers(Database& db) {
  auto stmt = db.prepare(
      "SELECT sp.id, sp.name, sp.provenance, (SELECT count(DISTINCT phoneme) FROM phoneme_targets t"
      " WHERE t.speaker_id = sp.id) FROM speakers sp ORDER BY sp.id");
  if (!stmt) return std::unexpected(stmt.error());
  std::vector<SpeakerSummary> out;
  while (true) {
    auto row = stmt->step();
    if (!row) return std::unexpected(row.error());
    if (!*row) return out;
    out.push_back({stmt->text(0), stmt->text(1), provenance_from(stmt->text(2)), static_cast<int>(stmt->integer(3))});
  }
}

}  // namespace fayin::store
