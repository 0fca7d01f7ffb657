// A child's spoken attempts (records/attempts.cpp, schema/011_attempts.sql): the WAV and its length checked, tied to
// the child, its assignment and the item's text; read back byte for byte; made into an error record with a copy of
// the audio once; in the child's data; deleted by the retention purge; kept when the assignment is withdrawn.
#include <gtest/gtest.h>

#include "records/records.hpp"
#include "records_fixture.hpp"

namespace fayin::records {
namespace {

// A mono 16-bit 16 kHz WAV of ms milliseconds.
std::string wav_of_ms(std::uint32_t ms, std::uint32_t seed = 1) { return make_wav(WavSpec{.frames = ms * 16, .seed = seed}); }

class AttemptsTest : public RecordsTest {
 protected:
  void SetUp() override {
    RecordsTest::SetUp();
    if (HasFatalFailure()) return;
    teacher_ = staff("ms.li");
    child_ = add_child(new_child({teacher_}));
    // Items: zhī paired with zī, chī alone, shì paired with sì (records_fixture's drill).
    assignment_ = records().assign(child_.id, add_drill().id, kToday, teacher_, kT0).value().id;
  }
  std::int64_t teacher_ = 0;
  Child child_;
  std::int64_t assignment_ = 0;
};

std::string message_of(const RecordsError& e) { return e.message; }

TEST_F(AttemptsTest, TheWavMustBeARealWavOfAnAttemptsLength) {
  EXPECT_EQ(check_attempt_wav(wav_of_ms(200)).value_or(-1), 200);
  EXPECT_EQ(check_attempt_wav(wav_of_ms(10'000)).value_or(-1), 10'000);
  EXPECT_EQ(check_attempt_wav(make_wav(WavSpec{.channels = 2, .rate_Hz = 48000, .frames = 48000})).value_or(-1), 1000)
      << "stereo 48 kHz: frames, not bytes, make the length";
  const auto short_one = check_attempt_wav(wav_of_ms(199));
  ASSERT_FALSE(short_one.has_value());
  EXPECT_EQ(short_one.error().kind, RecordsError::Kind::bad_input);
  EXPECT_EQ(message_of(short_one.error()), "audio: 0.20 s long; an attempt is 0.20-10.00 s") << "199 ms rounds to 0.20 but is refused";
  const auto long_one = check_attempt_wav(wav_of_ms(10'001));
  ASSERT_FALSE(long_one.has_value());
  EXPECT_EQ(message_of(long_one.error()), "audio: 10.00 s long; an attempt is 0.20-10.00 s");
  const auto text = check_attempt_wav("not a wav at all, just some text");
  ASSERT_FALSE(text.has_value());
  EXPECT_TRUE(text.error().message.starts_with("audio: ")) << text.error().message;
  std::string cut = wav_of_ms(500);
  cut.resize(cut.size() - 10);
  EXPECT_FALSE(check_attempt_wav(cut).has_value()) << "a file cut short";
}

TEST_F(AttemptsTest, AnAttemptIsStoredWithTheItemsTextAndReadBackAsItWent) {
  const std::string first = wav_of_ms(800, 7);
  auto a = records().add_attempt(child_.id, assignment_, 0, 0, first, kT0 + 5);
  ASSERT_TRUE(a.has_value()) << a.error().message;
  EXPECT_EQ(a->child_id, child_.id);
  EXPECT_EQ(a->assignment_id, assignment_);
  EXPECT_EQ(a->item, 0);
  EXPECT_EQ(a->text, "zhi1");
  EXPECT_EQ(a->duration_ms, 800);
  EXPECT_EQ(a->bytes, static_cast<std::int64_t>(first.size()));
  EXPECT_EQ(a->created_s, kT0 + 5);
  EXPECT_EQ(a->record_id, 0);
  auto pair_side = records().add_attempt(child_.id, assignment_, 2, 1, wav_of_ms(600, 8), kT0 + 6);
  ASSERT_TRUE(pair_side.has_value()) << pair_side.error().message;
  EXPECT_EQ(pair_side->text, "si4") << "which 1: the text the item is paired with";

  EXPECT_EQ(records().attempt_audio(child_.id, a->id).value_or(""), first);
  auto list = records().list_attempts(child_.id);
  ASSERT_TRUE(list.has_value());
  ASSERT_EQ(list->size(), 2u);
  EXPECT_EQ((*list)[0].id, pair_side->id) << "newest first";
  auto data = records().child_data(child_.id);
  ASSERT_TRUE(data.has_value());
  ASSERT_EQ(data->attempts.size(), 2u);
  EXPECT_EQ(data->attempts[0].id, a->id) << "the export lists them by id";
}

TEST_F(AttemptsTest, BadItemsWhichAndOtherChildrensAssignmentsAreRefusedAndStoreNothing) {
  const Child other = add_child(new_child({teacher_}));
  const std::string wav = wav_of_ms(500);
  const auto refused = [&](std::int64_t child, std::int64_t assignment, int item, int which) {
    auto a = records().add_attempt(child, assignment, item, which, wav, kT0);
    EXPECT_FALSE(a.has_value()) << "child " << child << " item " << item << " which " << which;
    return a ? RecordsError{} : a.error();
  };
  EXPECT_EQ(message_of(refused(child_.id, assignment_, 3, 0)), "item: 3 is not 0-2 (the drill's items)");
  EXPECT_EQ(message_of(refused(child_.id, assignment_, -1, 0)), "item: -1 is not 0-2 (the drill's items)");
  EXPECT_EQ(message_of(refused(child_.id, assignment_, 1, 1)), "which: item 1 is a single text, not a pair");
  EXPECT_EQ(message_of(refused(child_.id, assignment_, 0, 2)), "which: 2 is not 0 (the item's text) or 1 (its pair's)");
  EXPECT_EQ(refused(other.id, assignment_, 0, 0).kind, RecordsError::Kind::not_found) << "another child's assignment";
  EXPECT_EQ(refused(child_.id, assignment_ + 100, 0, 0).kind, RecordsError::Kind::not_found);
  ASSERT_TRUE(records().add_attempt(child_.id, assignment_, 0, 0, wav, kT0).has_value()) << "the control: this one is stored";
  EXPECT_EQ(count("SELECT count(*) FROM attempts"), 1);
  // Another child cannot read it either.
  const std::int64_t id = records().list_attempts(child_.id).value().front().id;
  EXPECT_FALSE(records().attempt_audio(other.id, id).has_value());
  EXPECT_FALSE(records().attempt(other.id, id).has_value());
  EXPECT_FALSE(records().record_attempt(other.id, id, "zi1", "", teacher_, kT0).has_value());
}

TEST_F(AttemptsTest, AnErrorRecordIsMadeOfAnAttemptOnceWithACopyOfItsAudio) {
  const std::string wav = wav_of_ms(700, 3);
  const SpokenAttempt a = records().add_attempt(child_.id, assignment_, 0, 0, wav, kT0 - 2 * kDay_s).value();
  auto r = records().record_attempt(child_.id, a.id, "zi1", "said zi", teacher_, kT0);
  ASSERT_TRUE(r.has_value()) << r.error().message;
  EXPECT_EQ(r->target, "zhi1");
  EXPECT_EQ(r->produced, "zi1");
  EXPECT_EQ(r->kinds, std::vector<std::string>{"retroflex"});
  EXPECT_EQ(r->date, "2024-02-28") << "the day of the attempt, not of the teacher's listening";
  EXPECT_EQ(r->note, "said zi");
  EXPECT_EQ(r->recorded_by, teacher_);
  EXPECT_EQ(records().audio(child_.id, r->id).value_or(""), wav);
  EXPECT_EQ(records().attempt(child_.id, a.id).value().record_id, r->id);

  auto again = records().record_attempt(child_.id, a.id, "zhi1", "", teacher_, kT0);
  ASSERT_FALSE(again.has_value());
  EXPECT_EQ(again.error().kind, RecordsError::Kind::conflict) << again.error().message;
  // A bad verdict names its field (the add_record checks) and stores nothing.
  const SpokenAttempt b = records().add_attempt(child_.id, assignment_, 1, 0, wav, kT0).value();
  auto bad = records().record_attempt(child_.id, b.id, "zi1 zi1", "", teacher_, kT0);
  ASSERT_FALSE(bad.has_value());
  EXPECT_TRUE(bad.error().message.starts_with("produced:")) << bad.error().message;
  // Deleting the record frees the attempt for another.
  ASSERT_TRUE(records().delete_record(child_.id, r->id).has_value());
  EXPECT_EQ(records().attempt(child_.id, a.id).value().record_id, 0);
  EXPECT_EQ(records().attempt_audio(child_.id, a.id).value_or(""), wav) << "the attempt keeps its own audio";
}

TEST_F(AttemptsTest, AWithdrawnAssignmentLeavesTheAttemptAndItsText) {
  const SpokenAttempt a = records().add_attempt(child_.id, assignment_, 1, 0, wav_of_ms(400), kT0).value();
  ASSERT_TRUE(records().delete_assignment(child_.id, assignment_).has_value());
  const SpokenAttempt kept = records().attempt(child_.id, a.id).value();
  EXPECT_EQ(kept.assignment_id, 0);
  EXPECT_EQ(kept.text, "chi1");
  ASSERT_TRUE(records().delete_attempt(child_.id, a.id).has_value());
  EXPECT_EQ(count("SELECT count(*) FROM attempts"), 0);
}

TEST_F(AttemptsTest, RetentionPurgesAttemptsStoredBeforeTheCutoff) {
  records().add_attempt(child_.id, assignment_, 0, 0, wav_of_ms(400, 1), kT0 - 10 * kDay_s).value();
  const SpokenAttempt recent = records().add_attempt(child_.id, assignment_, 0, 0, wav_of_ms(400, 2), kT0).value();
  auto purged = records().purge_audio_before(kT0 - kDay_s);
  ASSERT_TRUE(purged.has_value()) << purged.error().message;
  EXPECT_EQ(*purged, 1);
  auto left = records().list_attempts(child_.id).value();
  ASSERT_EQ(left.size(), 1u);
  EXPECT_EQ(left[0].id, recent.id);
}

}  // namespace
}  // namespace fayin::records
