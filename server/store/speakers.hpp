#pragma once
// Speakers and their phoneme targets in the store.
#include <expected>
#include <string>
#include <vector>

#include "store/database.hpp"
#include "synth/speaker.hpp"

namespace fayin::store {

struct SpeakerSummary {
  std::string id;
  std::string name;
  synth::Provenance provenance = synth::Provenance::estimate;
  int phoneme_count = 0;
};

// Writes the sensor and phoneme reference rows (idempotent).
std::expected<void, StoreError> seed_reference_data(Database& db);

// Inserts or replaces a speaker with its rest pose and all its targets, in one transaction.
std::expected<void, StoreError> save_speaker(Database& db, const synth::Speaker& speaker);

// The speaker with this id; the error says "speaker 'x' not found" when there is none.
std::expected<synth::Speaker, StoreError> load_speaker(Database& db, std::string_view id);

std::expected<std::vector<SpeakerSummary>, StoreError> list_speakers(Database& db);

}  // namespace fayin::store
