#include "store/default_speaker.hpp"

#include "embedded.hpp"
#include "store/migrations.hpp"
#include "store/speakers.hpp"
#include "synth/speaker_table.hpp"

namespace fayin::store {
namespace {

std::string_view embedded(std::string_view name) {
  for (const EmbeddedFile& f : default_speaker_files()) {
    if (f.name == name) return f.bytes;
  }
  return {};
}

}  // namespace

std::expected<synth::Speaker, StoreError> default_speaker() {
  auto speaker = synth::parse_speaker_table(embedded("targets.tsv"), "targets.tsv");
  if (!speaker) return std::unexpected(StoreError{"default speaker: " + speaker.error()});
  speaker->id = std::string(kDefaultSpeakerId);
  speaker->name = "Default speaker (estimated targets)";
  speaker->provenance = synth::Provenance::estimate;
  speaker->sources = std::string(embedded("SOURCES.md"));
  return *std::move(speaker);
}

namespace {

bool same_model(const synth::Speaker& a, const synth::Speaker& b) {
  if (a.rest_mm != b.rest_mm || a.sources != b.sources || a.targets.size() != b.targets.size()) return false;
  for (const auto& [id, t] : a.targets) {
    auto it = b.targets.find(id);
    if (it == b.targets.end() || it->second.displacement_mm != t.displacement_mm || it->second.dominance != t.dominance) return false;
  }
  return true;
}

}  // namespace

std::expected<void, StoreError> seed_default_speaker(Database& db) {
  auto embedded_speaker = default_speaker();
  if (!embedded_speaker) return std::unexpected(embedded_speaker.error());
  auto stored = load_speaker(db, kDefaultSpeakerId);
  if (!stored && !stored.error().not_found) return std::unexpected(stored.error());
  // The default speaker is the binary's estimate: a store written by an older fayin gets this one's table.
  if (stored && stored->provenance == synth::Provenance::estimate && same_model(*stored, *embedded_speaker)) return {};
  if (stored && stored->provenance != synth::Provenance::estimate) return {};
  return save_speaker(db, *embedded_speaker);
}

std::expected<Database, StoreError> open_store(const std::filesystem::path& path) {
  auto db = Database::open(path);
  if (!db) return std::unexpected(db.error());
  if (auto applied = migrate(*db, schema_migrations()); !applied) return std::unexpected(applied.error());
  if (auto ok = seed_reference_data(*db); !ok) return std::unexpected(ok.error());
  if (auto ok = seed_default_speaker(*db); !ok) return std::unexpected(ok.error());
  return db;
}

}  // namespace fayin::store
