#pragma once
// Therapy records over the store's tables of schema/005_records.sql (docs/records.md): children (pseudonymous,
// each one a user of role child, so that it signs in with a child code), their teachers and consent, error
// records with optional WAV audio of the attempt, drills, assignments of drills to children, and the plays a
// child's player logs. Export of one child as JSON, complete erasure, and the retention purge of audio.
//
// Like auth::Accounts: not thread-safe and takes no lock; the caller serializes every call on one Database
// with its own mutex. Records knows nothing of who may do what (the HTTP layer authorizes: a teacher reaches
// only their own children) and writes no audit entries (the caller appends them, auth/audit.hpp).
// Times are Unix seconds passed in as now_s; dates are calendar dates "YYYY-MM-DD" (the clinic's day).
#include <cstdint>
#include <expected>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace fayin::store {
class Database;
}

namespace fayin::records {

struct RecordsError {
  enum class Kind {
    bad_input,  // a field is malformed; the message names it: "birth_year: 1890 is not 2000-2100"
    not_found,  // no such child, record, drill or assignment (or not the given child's)
    conflict,   // e.g. a drill that is still assigned cannot be deleted
    failure,    // the store failed
  };
  Kind kind = Kind::failure;
  std::string message;  // one lower-case line naming the input
};

template <typename T>
using Result = std::expected<T, RecordsError>;

// Limits, also checked by the schema's CHECK constraints.
inline constexpr std::size_t kMaxPseudonymLength = 64;   // code points
inline constexpr std::size_t kMaxNotesLength = 4000;     // code points
inline constexpr std::size_t kMaxTextLength = 200;       // bytes of a target or produced text, as given and
                                                         // tone-numbered (a drill item's text too)
inline constexpr std::size_t kMaxNoteLength = 500;       // code points of an error record's note
inline constexpr std::size_t kMaxDrillNameLength = 100;  // code points
inline constexpr std::size_t kMaxDrillItems = 100;
inline constexpr int kMaxRepetitions = 20;
inline constexpr std::size_t kMaxAudioBytes = 1'000'000;  // ~30 s of 16 kHz 16-bit mono, as the paper recorded
inline constexpr int kMinBirthYear = 2000;
inline constexpr int kMaxBirthYear = 2100;

// The UTC calendar date of a Unix time, "YYYY-MM-DD" as records hold dates.
std::string utc_date(std::int64_t unix_s);

// Children -------------------------------------------------------------------------------------------------
enum class Hearing { none, hearing_aid, cochlear_implant, bimodal };  // bimodal: an aid and an implant
std::string_view to_string(Hearing h);
std::optional<Hearing> parse_hearing(std::string_view s);

struct Consent {
  std::string given_by;          // "parent" or "guardian"
  std::string date;              // "YYYY-MM-DD", when it was given
  std::int64_t recorded_by = 0;  // the user who recorded it (0: the system)
  std::int64_t recorded_s = 0;
};

struct Child {
  std::int64_t id = 0;     // = the child's user id (auth::User, role child)
  std::string login_name;  // the child user's name, "child-17" (generated)
  std::string pseudonym;   // how the clinic calls the child, 1-64 code points, any script ("小明")
  int birth_year = 0;
  Hearing hearing = Hearing::none;
  std::string notes;  // free text, up to kMaxNotesLength code points
  Consent consent;
  std::vector<std::int64_t> teacher_ids;  // users of role teacher, ascending
  bool disabled = false;                  // the child user is disabled (no sign-in)
  std::int64_t created_s = 0;
};

struct NewChild {
  std::string pseudonym;
  int birth_year = 0;
  Hearing hearing = Hearing::none;
  std::string notes;
  std::string consent_given_by;           // "parent" | "guardian"
  std::string consent_date;               // "YYYY-MM-DD", not after today
  std::vector<std::int64_t> teacher_ids;  // each an enabled user of role teacher; may be empty
};

// Fields absent are left as they are.
struct ChildPatch {
  std::optional<std::string> pseudonym;
  std::optional<int> birth_year;
  std::optional<Hearing> hearing;
  std::optional<std::string> notes;
  std::optional<std::vector<std::int64_t>> teacher_ids;  // replaces the whole list
};

// Error records ---------------------------------------------------------------------------------------------
// A child's attempt at a target text and what was heard instead. target and produced are parsed by the
// text front end (pinyin with marks or numbers, or Hanzi) and stored tone-numbered ("zhi1 shi4"); they must
// have the same number of syllables. produced == target records a correct attempt (kinds empty), so that
// error rates can be computed. kinds are derived, syllable by syllable, never given:
//   "retroflex"  the initials differ as retroflex vs flat (zh/z, ch/c, sh/s, and r vs l/z/y/zero)
//   "initial"    the initials differ otherwise
//   "final"      the finals differ
//   "tone"       the tones differ
// in this order, each at most once. A text typed with Hanzi keeps them too (target_hanzi, produced_hanzi: the
// text as typed, "知道"; "" for one typed in pinyin), so that it reads as it was written (text::readable_text).
struct ErrorRecord {
  std::int64_t id = 0;
  std::int64_t child_id = 0;
  std::string target;    // "zhi1"
  std::string produced;  // "zi1"
  std::vector<std::string> kinds;
  std::string date;  // "YYYY-MM-DD" of the attempt
  std::string note;  // up to 500 code points
  std::int64_t recorded_by = 0;
  std::int64_t created_s = 0;
  std::int64_t audio_bytes = 0;     // 0: no audio
  std::int64_t audio_s = 0;         // when the audio was stored (for retention), 0 without audio
  std::string target_hanzi = {};    // the target as typed when it had Hanzi ("知道"), else ""
  std::string produced_hanzi = {};  // likewise what was heard
};

// A page of a child's error records, newest first (by date, then id, both descending: the order a teacher reads
// them in). A list of thousands is read a page at a time, so that one child's history does not hold the store's
// lock (and every other route) for seconds, nor write an audit entry per record of it at once.
inline constexpr std::size_t kDefaultRecordPage = 50;
inline constexpr std::size_t kMaxRecordPage = 200;

// Where a page starts: after the record of this date and id (the last of the page before), in the page order.
struct RecordCursor {
  std::string date;  // "YYYY-MM-DD"
  std::int64_t id = 0;
};

struct RecordPage {
  std::vector<ErrorRecord> records;  // at most the limit asked for
  bool more = false;                 // whether older records follow the last of these
};

// The cursor that continues after record r, as text: "2024-03-04.17" (its date, a dot, its id).
std::string record_cursor(const ErrorRecord& r);
// The cursor record_cursor() wrote; bad_input naming `before` for anything else.
Result<RecordCursor> parse_record_cursor(std::string_view text);

struct NewRecord {
  std::string target;
  std::string produced;
  std::string date;  // "YYYY-MM-DD", not after today; empty: today (UTC)
  std::string note;
};

// Whether bytes are a WAV file the clinic can play back: RIFF/WAVE, a fmt chunk of PCM (format 1, or
// WAVE_FORMAT_EXTENSIBLE with PCM) with 1-2 channels, 8-48 kHz, 8/16/24/32 bits, and a data chunk whose
// size fits the file, at most kMaxAudioBytes in all: audio::parse_wav (audio/wav.hpp says how strict it is).
// A bad_input error whose message says what is wrong ("audio: not a RIFF/WAVE file", "audio: 96000 Hz;
// 8000-48000 is supported").
Result<void> check_wav(std::string_view bytes);

// Spoken attempts (record and compare) -------------------------------------------------------------------
// After watching a drill item, the child's device records the child saying it and stores the WAV as an attempt
// at that item of that assignment. A teacher plays it back and may make an error record of it.
inline constexpr int kMinAttemptDuration_ms = 200;     // shorter is a tap on the button, not a syllable said
inline constexpr int kMaxAttemptDuration_ms = 10'000;  // a drill item is a syllable, a word or a pair of them

struct SpokenAttempt {
  std::int64_t id = 0;
  std::int64_t child_id = 0;
  std::int64_t assignment_id = 0;  // 0: the assignment has been withdrawn since
  int item = 0;                    // 0-based item of the assignment's drill
  std::string text;                // what the child was to say, tone-numbered ("zhi1"): the item's text or its pair's
  std::int64_t bytes = 0;          // of the WAV
  int duration_ms = 0;
  std::int64_t created_s = 0;
  std::int64_t record_id = 0;  // the error record made of it, 0 for none
  std::string hanzi = {};      // the text as the teacher typed it when it had Hanzi (the item's hanzi or pair_hanzi), else ""
};

// check_wav(), then the length of the audio, which must be kMinAttemptDuration_ms-kMaxAttemptDuration_ms: the
// length in ms, or a bad_input naming it ("audio: 12.40 s long; an attempt is 0.20-10.00 s").
Result<int> check_attempt_wav(std::string_view bytes);

// Drills ----------------------------------------------------------------------------------------------------
// An ordered list of items: a text to watch, or a pair of texts to compare side by side; each repeated.
struct DrillItem {
  std::string text;       // tone-numbered after parsing, like records
  std::string pair_with;  // empty: a single text; else the second text of a pair
  int repetitions = 1;    // 1-kMaxRepetitions
  // Stored: the text and pair_with as typed when they had Hanzi ("知道"), else "". Derived from text and pair_with
  // when a drill is stored, unless a NewDrill gives them: then each must be typed in Hanzi and read as its text
  // ("知道" for "zhi1 dao4"; a proposed drill carries its records' so), and is stored in its place.
  std::string hanzi = {};
  std::string pair_hanzi = {};
};

struct Drill {
  std::int64_t id = 0;
  std::string name;    // 1-100 code points
  std::string source;  // "hand", "library" or "proposed": how it was made
  std::int64_t created_by = 0;
  std::int64_t created_s = 0;
  std::int64_t updated_s = 0;
  std::vector<DrillItem> items;  // 1-kMaxDrillItems
};

struct NewDrill {
  std::string name;
  std::string source = "hand";
  std::vector<DrillItem> items;
};

// Assignments and plays -----------------------------------------------------------------------------------
struct Assignment {
  std::int64_t id = 0;
  std::int64_t child_id = 0;
  std::int64_t drill_id = 0;
  std::string drill_name;
  std::string due_date;  // "YYYY-MM-DD"
  std::int64_t assigned_by = 0;
  std::int64_t assigned_s = 0;
  std::int64_t completed_s = 0;  // 0: not completed
  int plays = 0;                 // play events logged
  int items_played = 0;          // distinct items with at least one play
  int item_count = 0;
};

enum class PlayEvent { play, complete };  // complete: the child finished the whole drill

struct Play {
  std::int64_t id = 0;
  std::int64_t assignment_id = 0;
  int item = -1;  // 0-based item index for play, -1 for complete
  PlayEvent event = PlayEvent::play;
  std::int64_t at_s = 0;
};

// Everything stored about one child, for export and for analysis.
struct ChildData {
  Child child;
  std::vector<ErrorRecord> records;     // by date, then id
  std::vector<Assignment> assignments;  // by id
  std::vector<Drill> drills;            // the drills its assignments name
  std::vector<Play> plays;              // by id
  std::vector<SpokenAttempt> attempts;  // by id (their audio: Records::attempt_audio)
};

class Records {
 public:
  explicit Records(store::Database& db) : db_(db) {}

  // Children: creates the child's user (role child, name "child-<id>") in the same transaction. Its id lies
  // above every user id the audit log names, so an erased child's id is never given again.
  Result<Child> add_child(const NewChild& child, std::int64_t actor_user_id, std::int64_t now_s);
  Result<Child> child(std::int64_t child_id);
  // All children (teacher_id 0) or those of one teacher, by id.
  Result<std::vector<Child>> list_children(std::int64_t teacher_id = 0);
  Result<bool> is_teacher_of(std::int64_t teacher_id, std::int64_t child_id);
  Result<Child> update_child(std::int64_t child_id, const ChildPatch& patch);
  // Deletes the child's user and with it (ON DELETE CASCADE) its sessions, codes, teachers, records, audio, spoken attempts,
  // assignments and plays, with PRAGMA secure_delete on so the freed pages are zeroed; then checkpoints the
  // WAL (TRUNCATE) so no copy of the pages stays in it. The audit log keeps only ids.
  Result<void> erase_child(std::int64_t child_id);
  Result<ChildData> child_data(std::int64_t child_id);

  // Error records of one child: not_found when record_id is not child_id's.
  Result<ErrorRecord> add_record(std::int64_t child_id, const NewRecord& record, std::int64_t actor_user_id, std::int64_t now_s);
  Result<std::vector<ErrorRecord>> list_records(std::int64_t child_id);  // by date, then id
  Result<ErrorRecord> record(std::int64_t child_id, std::int64_t record_id);
  // One page of them (RecordPage): limit 1-kMaxRecordPage records after `before`, or the newest without it.
  Result<RecordPage> record_page(std::int64_t child_id, std::size_t limit, const std::optional<RecordCursor>& before);
  Result<void> delete_record(std::int64_t child_id, std::int64_t record_id);
  // check_wav() first; replaces any earlier audio of the record.
  Result<ErrorRecord> set_audio(std::int64_t child_id, std::int64_t record_id, std::string_view wav, std::int64_t now_s);
  Result<std::string> audio(std::int64_t child_id, std::int64_t record_id);  // not_found without audio
  // Deletes attempt audio stored before cutoff_s, records' audio and spoken attempts (secure_delete on); how many.
  Result<int> purge_audio_before(std::int64_t cutoff_s);
  // PRAGMA wal_checkpoint(TRUNCATE): empties the WAL, so that no copy of a deleted page stays in it. Erasing,
  // deleting a record and purging do it themselves, best effort; failure when a reader kept it from completing
  // for the busy timeout (the server retries hourly).
  Result<void> truncate_wal();

  // Spoken attempts (attempts.cpp). An attempt at item (0-based) of the child's assignment, of the item's text
  // (which 0) or of the text it is paired with (which 1, a pair item only), after check_attempt_wav(); an
  // assignment that is not the child's is not_found, a bad item or which bad_input.
  Result<SpokenAttempt> add_attempt(std::int64_t child_id, std::int64_t assignment_id, int item, int which, std::string_view wav,
                                    std::int64_t now_s);
  Result<std::vector<SpokenAttempt>> list_attempts(std::int64_t child_id);  // newest first
  Result<SpokenAttempt> attempt(std::int64_t child_id, std::int64_t attempt_id);
  Result<std::string> attempt_audio(std::int64_t child_id, std::int64_t attempt_id);
  Result<void> delete_attempt(std::int64_t child_id, std::int64_t attempt_id);
  // The error record of an attempt, in one step: target the attempt's text, produced as heard, dated the (UTC) day
  // of the attempt, its audio a copy of the attempt's; the attempt then names it. conflict when a record was made
  // of it already (and still exists). The caller runs it in a transaction (both rows or neither). The record's
  // target_hanzi is the attempt's hanzi.
  Result<ErrorRecord> record_attempt(std::int64_t child_id, std::int64_t attempt_id, std::string_view produced, std::string_view note,
                                     std::int64_t actor_user_id, std::int64_t now_s);

  // Drills: created_by's own (list_drills(0): all).
  Result<Drill> add_drill(const NewDrill& drill, std::int64_t actor_user_id, std::int64_t now_s);
  Result<Drill> drill(std::int64_t drill_id);
  Result<std::vector<Drill>> list_drills(std::int64_t created_by = 0);
  Result<Drill> replace_drill(std::int64_t drill_id, const NewDrill& drill, std::int64_t now_s);
  // conflict while an assignment names it.
  Result<void> delete_drill(std::int64_t drill_id);

  // Assignments: due_date "YYYY-MM-DD" (may be today or later, not earlier). A drill_id naming no drill is
  // bad_input ("drill_id: no drill 5": it comes in the body), a child_id naming no child not_found.
  Result<Assignment> assign(std::int64_t child_id, std::int64_t drill_id, std::string_view due_date, std::int64_t actor_user_id,
                            std::int64_t now_s);
  Result<std::vector<Assignment>> list_assignments(std::int64_t child_id);  // by due date, then id
  Result<Assignment> assignment(std::int64_t child_id, std::int64_t assignment_id);
  Result<void> delete_assignment(std::int64_t child_id, std::int64_t assignment_id);
  // A play of item (0-based, < the drill's item count) or the completion (item ignored); the first
  // completion sets completed_s.
  Result<Play> log_play(std::int64_t child_id, std::int64_t assignment_id, PlayEvent event, int item, std::int64_t now_s);

 private:
  store::Database& db_;
};

}  // namespace fayin::records
