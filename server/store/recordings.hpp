#pragma once
// Imported EMA recordings (schema/002_recordings.sql): a speaker's head-corrected trajectories, labels and
// static frames, stored with the speaker's rest pose and targets.
#include <expected>
#include <string>
#include <vector>

#include "ema/recording.hpp"
#include "store/database.hpp"
#include "synth/speaker.hpp"

namespace fayin::store {

// Replaces the speaker (rest pose, targets, phone set) and every recording it had with these, in one
// transaction: a failure leaves the store as it was, and importing the same files again gives the same
// rows (idempotent).
std::expected<void, StoreError> save_imported_speaker(Database& db, const synth::Speaker& speaker, std::string_view phone_set,
                                                      const std::vector<ema::Recording>& recordings,
                                                      std::string_view manifest_description);

// The speaker's recordings, in name order (empty when it has none).
std::expected<std::vector<ema::Recording>, StoreError> load_recordings(Database& db, std::string_view speaker_id);

// The speaker's phone set ("mandarin" unless imported with another).
std::expected<std::string, StoreError> speaker_phone_set(Database& db, std::string_view speaker_id);

}  // namespace fayin::store
