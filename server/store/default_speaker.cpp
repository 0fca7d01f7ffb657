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

std::expected<void, StoreError> seed_default_speaker(Database& db) {
  auto existing = db.prepare("SELECT 1 FROM speakers WHERE id = ?1");
  if (!existing) return std::unexpected(existing.error());
  auto found = existing->bind(1, kDefaultSpeakerId).step();
  if (!found) return std::unexpected(found.error());
  if (*found) return {};
  auto speaker = default_speaker();
  if (!speaker) return std::unexpected(speaker.error());
  return save_speaker(db, *speaker);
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
