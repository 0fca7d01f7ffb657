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

// The phone set of speakers whose targets are keyed by text::phoneme_inventory() ids.
inline constexpr std::string_view kMandarinPhoneSet = "mandarin";

// Inserts or replaces a speaker with its rest pose and all its targets, in one transaction.
std::expected<void, StoreError> save_speaker(Database& db, const synth::Speaker& speaker);

// The same rows without a transaction of its own, for a caller that holds one (an import that writes
// the speaker and its recordings together). Replacing a speaker deletes its recordings too (cascade).
std::expected<void, StoreError> replace_speaker_rows(Database& db, const synth::Speaker& speaker, std::string_view phone_set);

// The speakers row of this id with the columns named ("phone_set"; "id, name"), stepped onto; not_found, saying
// "speaker 'x' not found", when there is none.
std::expected<Statement, StoreError> find_speaker(Database& db, std::string_view columns, std::string_view id);

// The speaker with this id; the error says "speaker 'x' not found" when there is none.
std::expected<synth::Speaker, StoreError> load_speaker(Database& db, std::string_view id);

std::expected<std::vector<SpeakerSummary>, StoreError> list_speakers(Database& db);

}  // namespace fayin::store
