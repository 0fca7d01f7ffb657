#pragma once
// Imported EMA recordings (schema/002_recordings.sql): a speaker's head-corrected trajectories, labels and
// static frames, stored with the speaker's rest pose and targets.
#include <expected>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "ema/recording.hpp"
#include "store/database.hpp"
#include "synth/speaker.hpp"

namespace fayin::store {

// Replaces the speaker (rest pose, targets, phone set) and every recording it had with these, in one
// transaction: a failure leaves the store as it was, and importing the same files again gives the same
// rows (idempotent).
std::expected<void, StoreError> save_imported_speaker(Database& db, const synth::Speaker& speaker, std::string_view phone_set,
                                                      const std::vector<ema::Recording>& recordings, std::string_view manifest_description);

// The speaker's recordings, in name order (empty when it has none).
std::expected<std::vector<ema::Recording>, StoreError> load_recordings(Database& db, std::string_view speaker_id);

// The speaker's phone set ("mandarin" unless imported with another).
std::expected<std::string, StoreError> speaker_phone_set(Database& db, std::string_view speaker_id);

// One recording of the speaker by name, read alone (frames, sensors, labels); StoreError::not_found when the
// speaker has no recording of that name.
std::expected<ema::Recording, StoreError> load_recording(Database& db, std::string_view speaker_id, std::string_view name);

// What each of the speaker's imported recordings says, as a map from a tone-numbered text (syllables joined by
// single spaces, as text::to_tone_numbered gives them) to the recording's name. A recording says the text its
// word labels read as, taken in ordinal order and read as one text (labels that meet on Hanzi are one run:
// 银 + 行 reads yin2 hang2), with the pause marks sil, sp, #, pau and empty labels left out; a label other than
// those that the front end cannot read means the labels say no text. A recording also says what its name reads
// as with '_' read as a space ("zhi1_shi4"). Where several recordings say a text, the first in name order wins
// (whether by labels or by name). Empty when the speaker has no recordings (or does not exist). A perception
// test fixes its rating texts' references with it (docs/perception.md), reading the recordings once per test.
std::expected<std::map<std::string, std::string>, StoreError> recordings_by_text(Database& db, std::string_view speaker_id);

// recordings_by_text's recording of one canonical_text; nullopt when none says it.
std::expected<std::optional<std::string>, StoreError> recording_of_text(Database& db, std::string_view speaker_id,
                                                                        std::string_view canonical_text);

}  // namespace fayin::store
