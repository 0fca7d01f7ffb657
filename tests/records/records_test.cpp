// Records over a real migrated store: children (with their user, teachers and consent), error records and
// audio, drills, assignments and plays, the export of one child, its complete erasure (no row and no byte
// left), the audio retention purge, and migration 005 on a store that already has accounts.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <optional>
#include <vector>

#include "auth/accounts.hpp"
#include "records/records.hpp"
#include "records_fixture.hpp"
#include "store/migrations.hpp"

namespace fayin::records {
namespace {

// The refusal of a call: its kind and message (and a failed expectation if it succeeded).
template <typename T>
RecordsError refused(const Result<T>& result) {
  EXPECT_FALSE(result.has_value()) << "succeeded";
  return result ? RecordsError{RecordsError::Kind::failure, "(succeeded)"} : result.error();
}

// Expects a bad_input refusal whose message starts with "field:".
template <typename T>
void expect_bad(const Result<T>& result, std::string_view field) {
  const RecordsError e = refused(result);
  EXPECT_EQ(e.kind, RecordsError::Kind::bad_input) << e.message;
  EXPECT_TRUE(e.message.starts_with(std::string(field) + ":")) << "'" << e.message << "' should name " << field;
}

template <typename T>
void expect_kind(const Result<T>& result, RecordsError::Kind kind) {
  EXPECT_EQ(refused(result).kind, kind) << refused(result).message;
}

std::string file_bytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::string repeat(std::string_view s, int n) {
  std::string out;
  for (int i = 0; i < n; ++i) out += s;
  return out;
}

// Children ---------------------------------------------------------------------------------------------------

TEST_F(RecordsTest, AddChildCreatesItsChildUserAndStoresEveryField) {
  const std::int64_t li = staff("ms.li");
  const std::int64_t wang = staff("mr.wang");
  const std::int64_t admin = staff("admin", "admin");
  const Child c = add_child(new_child({wang, li, wang}), admin);
  EXPECT_GT(c.id, wang);
  EXPECT_EQ(c.login_name, "child-" + std::to_string(c.id));
  EXPECT_EQ(c.pseudonym, "小明");
  EXPECT_EQ(c.birth_year, 2018);
  EXPECT_EQ(c.hearing, Hearing::cochlear_implant);
  EXPECT_EQ(c.notes, "likes trains");
  EXPECT_EQ(c.consent.given_by, "parent");
  EXPECT_EQ(c.consent.date, "2024-02-20");
  EXPECT_EQ(c.consent.recorded_by, admin);
  EXPECT_EQ(c.consent.recorded_s, kT0);
  EXPECT_EQ(c.teacher_ids, (std::vector<std::int64_t>{li, wang})) << "ascending, each once";
  EXPECT_FALSE(c.disabled);
  EXPECT_EQ(c.created_s, kT0);
  // The child is a user of role child without a password, named for its id.
  auto user = db().prepare("SELECT name, role, password_hash IS NULL, created_s FROM users WHERE id = ?1");
  ASSERT_TRUE(*user->bind(1, c.id).step());
  EXPECT_EQ(user->text(0), c.login_name);
  EXPECT_EQ(user->text(1), "child");
  EXPECT_EQ(user->integer(2), 1);
  EXPECT_EQ(user->integer(3), kT0);
  // Read back as stored.
  auto again = records().child(c.id);
  ASSERT_TRUE(again.has_value()) << again.error().message;
  EXPECT_EQ(again->pseudonym, c.pseudonym);
  EXPECT_EQ(again->teacher_ids, c.teacher_ids);
  EXPECT_EQ(again->consent.recorded_by, admin);
}

TEST_F(RecordsTest, HearingNamesRoundTrip) {
  for (Hearing h : {Hearing::none, Hearing::hearing_aid, Hearing::cochlear_implant, Hearing::bimodal})
    EXPECT_EQ(parse_hearing(to_string(h)), h);
  EXPECT_EQ(to_string(Hearing::hearing_aid), "hearing_aid");
  EXPECT_FALSE(parse_hearing("Cochlear_implant").has_value());
  EXPECT_FALSE(parse_hearing("").has_value());
}

TEST_F(RecordsTest, AddChildRefusesEachBadFieldNamingItAndStoresNothing) {
  const std::int64_t li = staff("ms.li");
  const std::int64_t rater = staff("mr.rate", "rater");
  const std::int64_t off = staff("ms.gone", "teacher", true);
  const std::int64_t users_before = count("SELECT count(*) FROM users");
  struct Case {
    std::string field;
    void (*change)(NewChild&, std::int64_t rater, std::int64_t off);
  };
  const Case cases[] = {
      {"pseudonym", [](NewChild& c, auto, auto) { c.pseudonym = ""; }},
      {"pseudonym", [](NewChild& c, auto, auto) { c.pseudonym = std::string(65, 'a'); }},
      {"pseudonym", [](NewChild& c, auto, auto) { c.pseudonym = "Xiao\xffMing"; }},
      {"pseudonym", [](NewChild& c, auto, auto) { c.pseudonym = "Xiao\nMing"; }},
      {"pseudonym", [](NewChild& c, auto, auto) { c.pseudonym = "Xiao\x1b[2JMing"; }},
      {"pseudonym", [](NewChild& c, auto, auto) { c.pseudonym = "   "; }},
      {"birth_year", [](NewChild& c, auto, auto) { c.birth_year = 1999; }},
      {"birth_year", [](NewChild& c, auto, auto) { c.birth_year = 2101; }},
      {"hearing", [](NewChild& c, auto, auto) { c.hearing = static_cast<Hearing>(9); }},
      {"notes", [](NewChild& c, auto, auto) { c.notes = std::string(kMaxNotesLength + 1, 'n'); }},
      {"notes", [](NewChild& c, auto, auto) { c.notes = "bell\a"; }},
      {"notes", [](NewChild& c, auto, auto) { c.notes = "\xc3\x28"; }},
      {"consent.given_by", [](NewChild& c, auto, auto) { c.consent_given_by = "mother"; }},
      {"consent.given_by", [](NewChild& c, auto, auto) { c.consent_given_by = ""; }},
      {"consent.date", [](NewChild& c, auto, auto) { c.consent_date = "2023-02-29"; }},
      {"consent.date", [](NewChild& c, auto, auto) { c.consent_date = "2024-3-01"; }},
      {"consent.date", [](NewChild& c, auto, auto) { c.consent_date = "2024-03-02"; }},
      {"consent.date", [](NewChild& c, auto, auto) { c.consent_date = ""; }},
      {"consent.date", [](NewChild& c, auto, auto) { c.consent_date = "2024-02-20T10:00"; }},
      {"teacher_ids", [](NewChild& c, auto, auto) { c.teacher_ids.push_back(999); }},
      {"teacher_ids", [](NewChild& c, std::int64_t r, auto) { c.teacher_ids.push_back(r); }},
      {"teacher_ids", [](NewChild& c, auto, std::int64_t o) { c.teacher_ids.push_back(o); }},
  };
  for (const Case& k : cases) {
    NewChild c = new_child({li});
    k.change(c, rater, off);
    SCOPED_TRACE(k.field);
    expect_bad(records().add_child(c, 0, kT0), k.field);
  }
  EXPECT_EQ(count("SELECT count(*) FROM users"), users_before) << "no child user left behind";
  EXPECT_EQ(count("SELECT count(*) FROM children"), 0);
  EXPECT_EQ(count("SELECT count(*) FROM child_teachers"), 0);

  NewChild c = new_child();
  c.birth_year = 1890;
  EXPECT_EQ(refused(records().add_child(c, 0, kT0)).message, "birth_year: 1890 is not 2000-2100");
  c = new_child();
  c.pseudonym = "";
  EXPECT_EQ(refused(records().add_child(c, 0, kT0)).message, "pseudonym: 1-64 characters are required");
  c = new_child();
  c.consent_date = "2024-03-02";
  EXPECT_EQ(refused(records().add_child(c, 0, kT0)).message, "consent.date: 2024-03-02 is after today (2024-03-01)");
  c = new_child({rater});
  EXPECT_EQ(refused(records().add_child(c, 0, kT0)).message, "teacher_ids: " + std::to_string(rater) + " is not an enabled teacher");
  // Another child as a teacher: refused by role. A child made by hand is the user it needs.
  const Child kid = add_child();
  c = new_child({kid.id});
  expect_bad(records().add_child(c, 0, kT0), "teacher_ids");
}

TEST_F(RecordsTest, LengthsCountCodePointsAndNotesMayHaveLines) {
  NewChild c = new_child();
  c.pseudonym = repeat("明", 64);  // 192 bytes, 64 code points
  c.notes = repeat("音", static_cast<int>(kMaxNotesLength) - 2) + "\n\t";
  c.consent_date = std::string(kToday);  // today is allowed
  const Child added = add_child(c);
  EXPECT_EQ(added.pseudonym, c.pseudonym);
  EXPECT_EQ(added.notes, c.notes);
  c.pseudonym = repeat("明", 65);
  EXPECT_EQ(refused(records().add_child(c, 0, kT0)).message, "pseudonym: 65 characters, at most 64 are allowed");
  c.pseudonym = "明";
  c.notes += "x";
  EXPECT_EQ(refused(records().add_child(c, 0, kT0)).message, "notes: 4001 characters, at most 4000 are allowed");
  c.notes = "";
  c.birth_year = kMaxBirthYear;
  c.consent_date = "2024-02-29";  // a leap day
  EXPECT_TRUE(records().add_child(c, 0, kT0).has_value());
}

TEST_F(RecordsTest, ChildIdsAreNotReusedAfterAnErasure) {
  const Child first = add_child();
  const Child second = add_child();
  EXPECT_EQ(second.id, first.id + 1);
  ASSERT_TRUE(audit().append({0, "erase", "child", second.id, ""}, kT0).has_value());
  ASSERT_TRUE(records().erase_child(second.id).has_value());
  // SQLite alone would hand out second.id again; the audit log still names it.
  const Child third = add_child();
  EXPECT_GT(third.id, second.id);
  // A staff user who happens to be called like the next child's login pushes the child one id further.
  staff("child-" + std::to_string(third.id + 2));
  const Child fourth = add_child();
  EXPECT_EQ(fourth.login_name, "child-" + std::to_string(fourth.id));
  EXPECT_NE(fourth.login_name, "child-" + std::to_string(third.id + 2));
}

TEST_F(RecordsTest, ChildThatDoesNotExistIsNotFound) {
  const std::int64_t li = staff("ms.li");
  expect_kind(records().child(999), RecordsError::Kind::not_found);
  expect_kind(records().child(li), RecordsError::Kind::not_found);  // a teacher is not a child
  expect_kind(records().child(0), RecordsError::Kind::not_found);
  EXPECT_EQ(refused(records().child(999)).message, "child 999 not found");
  expect_kind(records().update_child(999, ChildPatch{}), RecordsError::Kind::not_found);
  expect_kind(records().erase_child(999), RecordsError::Kind::not_found);
  expect_kind(records().erase_child(li), RecordsError::Kind::not_found);
  expect_kind(records().child_data(999), RecordsError::Kind::not_found);
  expect_kind(records().list_records(999), RecordsError::Kind::not_found);
  expect_kind(records().list_assignments(999), RecordsError::Kind::not_found);
  EXPECT_EQ(count("SELECT count(*) FROM users WHERE id = " + std::to_string(li)), 1) << "erase_child left the teacher";
}

TEST_F(RecordsTest, ListsChildrenOfATeacherOrAll) {
  const std::int64_t li = staff("ms.li");
  const std::int64_t wang = staff("mr.wang");
  const Child a = add_child(new_child({li}));
  const Child b = add_child(new_child({wang}));
  const Child c = add_child(new_child({li, wang}));
  const Child d = add_child();
  const auto ids = [](const std::vector<Child>& v) {
    std::vector<std::int64_t> out;
    for (const Child& x : v) out.push_back(x.id);
    return out;
  };
  EXPECT_EQ(ids(*records().list_children()), (std::vector<std::int64_t>{a.id, b.id, c.id, d.id}));
  EXPECT_EQ(ids(*records().list_children(li)), (std::vector<std::int64_t>{a.id, c.id}));
  EXPECT_EQ(ids(*records().list_children(wang)), (std::vector<std::int64_t>{b.id, c.id}));
  EXPECT_TRUE(records().list_children(999)->empty());
  EXPECT_TRUE(*records().is_teacher_of(li, a.id));
  EXPECT_FALSE(*records().is_teacher_of(li, b.id));
  EXPECT_TRUE(*records().is_teacher_of(wang, c.id));
  EXPECT_FALSE(*records().is_teacher_of(li, d.id));
  EXPECT_FALSE(*records().is_teacher_of(li, 999));
}

TEST_F(RecordsTest, UpdateChildChangesOnlyTheGivenFields) {
  const std::int64_t li = staff("ms.li");
  const std::int64_t wang = staff("mr.wang");
  const Child c = add_child(new_child({li}));
  ChildPatch patch;
  patch.pseudonym = "小红";
  patch.hearing = Hearing::bimodal;
  auto updated = records().update_child(c.id, patch);
  ASSERT_TRUE(updated.has_value()) << updated.error().message;
  EXPECT_EQ(updated->pseudonym, "小红");
  EXPECT_EQ(updated->hearing, Hearing::bimodal);
  EXPECT_EQ(updated->birth_year, c.birth_year);
  EXPECT_EQ(updated->notes, c.notes);
  EXPECT_EQ(updated->teacher_ids, c.teacher_ids);
  EXPECT_EQ(updated->consent.date, c.consent.date);

  patch = ChildPatch{};
  patch.birth_year = 2020;
  patch.notes = "";
  patch.teacher_ids = std::vector<std::int64_t>{wang};
  updated = records().update_child(c.id, patch);
  ASSERT_TRUE(updated.has_value()) << updated.error().message;
  EXPECT_EQ(updated->birth_year, 2020);
  EXPECT_EQ(updated->notes, "");
  EXPECT_EQ(updated->teacher_ids, std::vector<std::int64_t>{wang});
  EXPECT_EQ(updated->pseudonym, "小红");

  EXPECT_EQ(records().update_child(c.id, ChildPatch{})->pseudonym, "小红") << "an empty patch changes nothing";
  patch = ChildPatch{};
  patch.teacher_ids = std::vector<std::int64_t>{};
  EXPECT_TRUE(records().update_child(c.id, patch)->teacher_ids.empty());
}

TEST_F(RecordsTest, UpdateChildRefusesBadFieldsAndChangesNothing) {
  const std::int64_t li = staff("ms.li");
  const Child c = add_child(new_child({li}));
  ChildPatch p;
  p.pseudonym = "ok";
  p.birth_year = 1999;
  expect_bad(records().update_child(c.id, p), "birth_year");
  p = ChildPatch{};
  p.pseudonym = std::string(65, 'x');
  expect_bad(records().update_child(c.id, p), "pseudonym");
  p = ChildPatch{};
  p.notes = "\x01";
  expect_bad(records().update_child(c.id, p), "notes");
  p = ChildPatch{};
  p.hearing = static_cast<Hearing>(-1);
  expect_bad(records().update_child(c.id, p), "hearing");
  // A bad teacher list is found inside the transaction: what came before it in the patch is rolled back.
  p = ChildPatch{};
  p.pseudonym = "changed";
  p.teacher_ids = std::vector<std::int64_t>{li, 999};
  expect_bad(records().update_child(c.id, p), "teacher_ids");
  const Child after = *records().child(c.id);
  EXPECT_EQ(after.pseudonym, c.pseudonym);
  EXPECT_EQ(after.birth_year, c.birth_year);
  EXPECT_EQ(after.notes, c.notes);
  EXPECT_EQ(after.hearing, c.hearing);
  EXPECT_EQ(after.teacher_ids, c.teacher_ids);
}

TEST_F(RecordsTest, DisabledChildUserShowsAsDisabled) {
  const Child c = add_child();
  ASSERT_TRUE(db().exec("UPDATE users SET disabled = 1 WHERE id = " + std::to_string(c.id)).has_value());
  EXPECT_TRUE(records().child(c.id)->disabled);
}

// Error records ------------------------------------------------------------------------------------------------

TEST_F(RecordsTest, RecordStoresToneNumberedTextsAndDerivesItsKinds) {
  const Child c = add_child();
  const std::int64_t li = staff("ms.li");
  auto r = records().add_record(c.id, NewRecord{"zhī shì", "zi1 si4", "2024-02-28", "at school\nsecond try"}, li, kT0 + 5);
  ASSERT_TRUE(r.has_value()) << r.error().message;
  EXPECT_GT(r->id, 0);
  EXPECT_EQ(r->child_id, c.id);
  EXPECT_EQ(r->target, "zhi1 shi4");
  EXPECT_EQ(r->produced, "zi1 si4");
  EXPECT_EQ(r->kinds, std::vector<std::string>{"retroflex"});
  EXPECT_EQ(r->date, "2024-02-28");
  EXPECT_EQ(r->note, "at school\nsecond try");
  EXPECT_EQ(r->recorded_by, li);
  EXPECT_EQ(r->created_s, kT0 + 5);
  EXPECT_EQ(r->audio_bytes, 0);
  EXPECT_EQ(r->audio_s, 0);
  EXPECT_EQ(count("SELECT count(*) FROM error_records WHERE kinds = 'retroflex'"), 1);

  const ErrorRecord correct = add_record(c.id, "ma1", "mā");
  EXPECT_TRUE(correct.kinds.empty()) << "a correct attempt";
  EXPECT_EQ(correct.date, kToday) << "no date: today";
  const ErrorRecord several = add_record(c.id, "zhi1 ma3", "zi2 na1");
  EXPECT_EQ(several.kinds, (std::vector<std::string>{"retroflex", "initial", "tone"})) << "zh -> z, m -> n, tones";
  auto stored = db().prepare("SELECT kinds FROM error_records WHERE id = ?1");
  ASSERT_TRUE(*stored->bind(1, several.id).step());
  EXPECT_EQ(stored->text(0), "retroflex,initial,tone");
}

TEST_F(RecordsTest, RecordAcceptsHanzi) {
  const Child c = add_child();
  const ErrorRecord r = add_record(c.id, "知道", "zi1 dao4");
  EXPECT_EQ(r.target, "zhi1 dao4");
  EXPECT_EQ(r.kinds, std::vector<std::string>{"retroflex"});
}

TEST_F(RecordsTest, RecordRefusesEachBadFieldAndStoresNothing) {
  const Child c = add_child();
  const auto add = [&](std::string target, std::string produced, std::string date = "", std::string note = "") {
    return records().add_record(c.id, NewRecord{std::move(target), std::move(produced), std::move(date), std::move(note)}, 0, kT0);
  };
  expect_bad(add("zhx1", "zi1"), "target");
  EXPECT_EQ(refused(add("zhx1", "zi1")).message, "target: text: \"zhx1\" at column 1: not a Mandarin syllable");
  expect_bad(add("zhi1", "zi1 qq"), "produced");
  expect_bad(add("", "zi1"), "target");
  EXPECT_EQ(refused(add("", "zi1")).message, "target: no syllables");
  expect_bad(add("zhi1", "，。"), "produced");
  expect_bad(add("zhi1 shi4", "zi1"), "produced");
  EXPECT_EQ(refused(add("zhi1 shi4", "zi1")).message, "produced: 1 syllables, the target has 2");
  expect_bad(add("zhi1", "zi1", "2024-03-02"), "date");
  expect_bad(add("zhi1", "zi1", "2024-02-30"), "date");
  expect_bad(add("zhi1", "zi1", "yesterday"), "date");
  expect_bad(add("zhi1", "zi1", "", std::string(kMaxNoteLength + 1, 'n')), "note");
  expect_bad(add("zhi1", "zi1", "", "\x7f"), "note");
  expect_bad(add(repeat("ma1 ", 51), repeat("ma1 ", 51)), "target");  // 204 bytes as given
  expect_bad(add("zhi1", "zi\xff"), "produced");
  // 40 Hanzi are 120 bytes as given but more than 200 tone-numbered.
  EXPECT_EQ(refused(add(repeat("装", 40), repeat("zang1 ", 40))).message, "target: 319 bytes tone-numbered, at most 200 are allowed")
      << "zhuang1 and a space for each";
  expect_kind(records().add_record(999, NewRecord{"zhi1", "zi1", "", ""}, 0, kT0), RecordsError::Kind::not_found);
  EXPECT_EQ(count("SELECT count(*) FROM error_records"), 0);
}

TEST_F(RecordsTest, RecordsListByDateThenIdAndDeleteOnlyTheChildsOwn) {
  const Child c = add_child();
  const Child other = add_child();
  const ErrorRecord late = add_record(c.id, "zhi1", "zi1", "2024-02-29");
  const ErrorRecord early = add_record(c.id, "chi1", "ci1", "2024-01-05");
  const ErrorRecord late2 = add_record(c.id, "shi1", "si1", "2024-02-29");
  const ErrorRecord theirs = add_record(other.id);
  auto list = records().list_records(c.id);
  ASSERT_TRUE(list.has_value());
  ASSERT_EQ(list->size(), 3u);
  EXPECT_EQ((*list)[0].id, early.id);
  EXPECT_EQ((*list)[1].id, late.id);
  EXPECT_EQ((*list)[2].id, late2.id);
  EXPECT_TRUE(records().list_records(add_child().id)->empty());

  expect_kind(records().delete_record(c.id, theirs.id), RecordsError::Kind::not_found);
  expect_kind(records().delete_record(c.id, 999), RecordsError::Kind::not_found);
  ASSERT_TRUE(records().set_audio(c.id, late.id, make_wav(), kT0).has_value());
  ASSERT_TRUE(records().delete_record(c.id, late.id).has_value());
  EXPECT_EQ(records().list_records(c.id)->size(), 2u);
  EXPECT_EQ(records().list_records(other.id)->size(), 1u);
  EXPECT_EQ(count("SELECT count(*) FROM record_audio"), 0) << "the audio went with its record";
  expect_kind(records().delete_record(c.id, late.id), RecordsError::Kind::not_found);
}

// Pages of a child's records, followed by their cursors, are the whole list newest first, each record once, and
// only the last says no more follow; a cursor after a deleted record still continues where it was.
TEST_F(RecordsTest, RecordPagesFollowedByTheirCursorsAreTheWholeListNewestFirst) {
  const Child c = add_child();
  const Child other = add_child();
  for (int i = 0; i < 23; ++i) add_record(c.id, "zhi1", "zi1", "2024-01-0" + std::to_string(1 + i % 7));  // several a day
  add_record(other.id);
  auto all = records().list_records(c.id);
  ASSERT_TRUE(all.has_value());
  std::vector<std::int64_t> expected;
  for (auto it = all->rbegin(); it != all->rend(); ++it) expected.push_back(it->id);

  for (const std::size_t limit : {std::size_t{1}, std::size_t{5}, std::size_t{23}, kMaxRecordPage}) {
    std::vector<std::int64_t> paged;
    std::optional<RecordCursor> before;
    for (int pages = 0; pages < 30; ++pages) {
      auto page = records().record_page(c.id, limit, before);
      ASSERT_TRUE(page.has_value()) << page.error().message;
      EXPECT_LE(page->records.size(), limit);
      for (const ErrorRecord& r : page->records) paged.push_back(r.id);
      if (!page->more) break;
      ASSERT_FALSE(page->records.empty());
      auto cursor = parse_record_cursor(record_cursor(page->records.back()));
      ASSERT_TRUE(cursor.has_value()) << cursor.error().message;
      before = *cursor;
    }
    EXPECT_EQ(paged, expected) << "limit " << limit;
  }
  auto first = records().record_page(c.id, 5, std::nullopt);
  ASSERT_TRUE(first.has_value());
  EXPECT_TRUE(first->more);
  ASSERT_TRUE(records().delete_record(c.id, first->records.back().id).has_value());
  auto next = records().record_page(c.id, 5, RecordCursor{first->records.back().date, first->records.back().id});
  ASSERT_TRUE(next.has_value());
  EXPECT_EQ(next->records.front().id, expected[5]) << "the cursor needs no record to exist";
  EXPECT_TRUE(records().record_page(add_child().id, kDefaultRecordPage, std::nullopt)->records.empty());
  EXPECT_FALSE(records().record_page(add_child().id, kDefaultRecordPage, std::nullopt)->more);

  expect_bad(records().record_page(c.id, 0, std::nullopt), "limit");
  expect_bad(records().record_page(c.id, kMaxRecordPage + 1, std::nullopt), "limit");
  expect_kind(records().record_page(999, 5, std::nullopt), RecordsError::Kind::not_found);
  EXPECT_EQ(record_cursor(first->records.front()), first->records.front().date + "." + std::to_string(first->records.front().id));
  for (const char* bad : {"", "x", "2024-01-01", "2024-01-01.", "2024-02-30.3", "2024-01-01.0", "2024-01-01.-4", "2024-01-01.+4",
                          "2024-01-01.4x", "2024-01-01.99999999999999999999", " 2024-01-01.4", "2024-1-01.4"})
    expect_bad(parse_record_cursor(bad), "before");
}

TEST_F(RecordsTest, AudioIsCheckedStoredReplacedAndReadBack) {
  const Child c = add_child();
  const Child other = add_child();
  const ErrorRecord r = add_record(c.id);
  const std::string wav = make_wav(WavSpec{1, 1, 16000, 16, 1600, 7});
  auto set = records().set_audio(c.id, r.id, wav, kT0 + 10);
  ASSERT_TRUE(set.has_value()) << set.error().message;
  EXPECT_EQ(set->audio_bytes, static_cast<std::int64_t>(wav.size()));
  EXPECT_EQ(set->audio_s, kT0 + 10);
  auto back = records().audio(c.id, r.id);
  ASSERT_TRUE(back.has_value()) << back.error().message;
  EXPECT_EQ(*back, wav) << "byte for byte, NULs included";
  EXPECT_EQ(records().list_records(c.id)->front().audio_bytes, static_cast<std::int64_t>(wav.size()));

  const std::string stereo = make_wav(WavSpec{1, 2, 44100, 16, 441, 8});
  ASSERT_TRUE(records().set_audio(c.id, r.id, stereo, kT0 + 20).has_value());
  EXPECT_EQ(*records().audio(c.id, r.id), stereo);
  EXPECT_EQ(records().list_records(c.id)->front().audio_s, kT0 + 20);
  EXPECT_EQ(count("SELECT count(*) FROM record_audio"), 1) << "replaced, not added";

  const RecordsError bad = refused(records().set_audio(c.id, r.id, make_wav(WavSpec{1, 1, 96000}), kT0 + 30));
  EXPECT_EQ(bad.kind, RecordsError::Kind::bad_input);
  EXPECT_EQ(bad.message, "audio: 96000 Hz; 8000-48000 is supported");
  expect_bad(records().set_audio(c.id, r.id, "not a wav", kT0), "audio");
  EXPECT_EQ(*records().audio(c.id, r.id), stereo) << "a refused file changes nothing";

  expect_kind(records().set_audio(other.id, r.id, wav, kT0), RecordsError::Kind::not_found);
  expect_kind(records().audio(other.id, r.id), RecordsError::Kind::not_found);
  const ErrorRecord silent = add_record(c.id);
  EXPECT_EQ(refused(records().audio(c.id, silent.id)).message, "record " + std::to_string(silent.id) + " has no audio");
  expect_kind(records().audio(c.id, silent.id), RecordsError::Kind::not_found);
}

TEST_F(RecordsTest, PurgeDeletesAudioStoredBeforeTheCutoffAndKeepsRecords) {
  const Child c = add_child();
  const ErrorRecord old_one = add_record(c.id);
  const ErrorRecord new_one = add_record(c.id);
  ASSERT_TRUE(records().set_audio(c.id, old_one.id, make_wav(), kT0).has_value());
  ASSERT_TRUE(records().set_audio(c.id, new_one.id, make_wav(), kT0 + 100 * kDay_s).has_value());
  EXPECT_EQ(*records().purge_audio_before(kT0), 0) << "stored at the cutoff: kept";
  EXPECT_EQ(*records().purge_audio_before(kT0 + 1), 1);
  expect_kind(records().audio(c.id, old_one.id), RecordsError::Kind::not_found);
  EXPECT_TRUE(records().audio(c.id, new_one.id).has_value());
  EXPECT_EQ(records().list_records(c.id)->size(), 2u) << "records stay";
  EXPECT_EQ(records().list_records(c.id)->front().audio_bytes, 0);
  EXPECT_EQ(*records().purge_audio_before(kT0 + 1), 0);
  EXPECT_EQ(*records().purge_audio_before(kT0 + 1000 * kDay_s), 1);
  EXPECT_EQ(count("SELECT count(*) FROM record_audio"), 0);
  EXPECT_EQ(count("SELECT count(*) FROM error_records"), 2);
}

// Drills ---------------------------------------------------------------------------------------------------------

TEST_F(RecordsTest, DrillStoresToneNumberedItemsInOrder) {
  const std::int64_t li = staff("ms.li");
  auto d = records().add_drill(new_drill(), li, kT0);
  ASSERT_TRUE(d.has_value()) << d.error().message;
  EXPECT_GT(d->id, 0);
  EXPECT_EQ(d->name, "zh and z");
  EXPECT_EQ(d->source, "hand");
  EXPECT_EQ(d->created_by, li);
  EXPECT_EQ(d->created_s, kT0);
  EXPECT_EQ(d->updated_s, kT0);
  ASSERT_EQ(d->items.size(), 3u);
  EXPECT_EQ(d->items[0].text, "zhi1");
  EXPECT_EQ(d->items[0].pair_with, "zi1");
  EXPECT_EQ(d->items[0].repetitions, 3);
  EXPECT_EQ(d->items[1].text, "chi1");
  EXPECT_EQ(d->items[1].pair_with, "");
  EXPECT_EQ(d->items[2].pair_with, "si4");
  auto again = records().drill(d->id);
  ASSERT_TRUE(again.has_value());
  EXPECT_EQ(again->items.size(), 3u);
  EXPECT_EQ(again->items[2].repetitions, 2);
  NewDrill proposed = new_drill("from pairs");
  proposed.source = "proposed";
  EXPECT_EQ(records().add_drill(proposed, li, kT0)->source, "proposed");
  proposed.source = "library";
  proposed.items.assign(kMaxDrillItems, DrillItem{"ma1", "", kMaxRepetitions});
  EXPECT_EQ(records().add_drill(proposed, li, kT0)->items.size(), kMaxDrillItems);
}

TEST_F(RecordsTest, DrillRefusesEachBadFieldAndStoresNothing) {
  const auto bad = [&](void (*change)(NewDrill&), std::string_view field) {
    NewDrill d = new_drill();
    change(d);
    SCOPED_TRACE(field);
    expect_bad(records().add_drill(d, 0, kT0), field);
  };
  bad([](NewDrill& d) { d.name = ""; }, "name");
  bad([](NewDrill& d) { d.name = std::string(kMaxDrillNameLength + 1, 'd'); }, "name");
  bad([](NewDrill& d) { d.name = "tab\tname"; }, "name");
  bad([](NewDrill& d) { d.source = "import"; }, "source");
  bad([](NewDrill& d) { d.items.clear(); }, "items");
  bad([](NewDrill& d) { d.items.assign(kMaxDrillItems + 1, DrillItem{"ma1", "", 1}); }, "items");
  bad([](NewDrill& d) { d.items[1].text = "chx1"; }, "items[1].text");
  bad([](NewDrill& d) { d.items[1].text = ""; }, "items[1].text");
  bad([](NewDrill& d) { d.items[0].pair_with = "zzz"; }, "items[0].pair_with");
  bad([](NewDrill& d) { d.items[2].repetitions = 0; }, "items[2].repetitions");
  bad([](NewDrill& d) { d.items[2].repetitions = kMaxRepetitions + 1; }, "items[2].repetitions");
  NewDrill d = new_drill();
  d.items[2].repetitions = 21;
  EXPECT_EQ(refused(records().add_drill(d, 0, kT0)).message, "items[2].repetitions: 21 is not 1-20");
  EXPECT_EQ(count("SELECT count(*) FROM drills"), 0);
  EXPECT_EQ(count("SELECT count(*) FROM drill_items"), 0);
}

TEST_F(RecordsTest, DrillsListByCreatorAndAreReplacedWhole) {
  const std::int64_t li = staff("ms.li");
  const std::int64_t wang = staff("mr.wang");
  const Drill a = add_drill(new_drill("a"), li);
  const Drill b = add_drill(new_drill("b"), wang);
  const Drill c = add_drill(new_drill("c"), li);
  EXPECT_EQ(records().list_drills()->size(), 3u);
  auto mine = records().list_drills(li);
  ASSERT_EQ(mine->size(), 2u);
  EXPECT_EQ((*mine)[0].id, a.id);
  EXPECT_EQ((*mine)[1].id, c.id);
  EXPECT_EQ(records().list_drills(wang)->front().id, b.id);
  EXPECT_TRUE(records().list_drills(999)->empty());

  NewDrill changed{"a, shorter", "library", {{"rì", "lì", 5}}};
  auto replaced = records().replace_drill(a.id, changed, kT0 + 60);
  ASSERT_TRUE(replaced.has_value()) << replaced.error().message;
  EXPECT_EQ(replaced->name, "a, shorter");
  EXPECT_EQ(replaced->source, "library");
  EXPECT_EQ(replaced->created_by, li);
  EXPECT_EQ(replaced->created_s, kT0);
  EXPECT_EQ(replaced->updated_s, kT0 + 60);
  ASSERT_EQ(replaced->items.size(), 1u);
  EXPECT_EQ(replaced->items[0].text, "ri4");
  EXPECT_EQ(replaced->items[0].pair_with, "li4");
  EXPECT_EQ(count("SELECT count(*) FROM drill_items WHERE drill_id = " + std::to_string(a.id)), 1);

  changed.items[0].text = "bad1x";
  expect_bad(records().replace_drill(a.id, changed, kT0 + 120), "items[0].text");
  EXPECT_EQ(records().drill(a.id)->updated_s, kT0 + 60) << "a refused replacement changes nothing";
  expect_kind(records().replace_drill(999, new_drill(), kT0), RecordsError::Kind::not_found);
  expect_kind(records().drill(999), RecordsError::Kind::not_found);
}

TEST_F(RecordsTest, AssignedDrillCannotBeDeleted) {
  const Child c = add_child();
  const Drill d = add_drill();
  const Drill spare = add_drill(new_drill("spare"));
  auto a = records().assign(c.id, d.id, kToday, 0, kT0);
  ASSERT_TRUE(a.has_value()) << a.error().message;
  const RecordsError e = refused(records().delete_drill(d.id));
  EXPECT_EQ(e.kind, RecordsError::Kind::conflict);
  EXPECT_EQ(e.message, "drill " + std::to_string(d.id) + " is assigned (1 assignment)");
  // The schema holds the line too (ON DELETE RESTRICT), whoever deletes.
  EXPECT_FALSE(db().exec("DELETE FROM drills WHERE id = " + std::to_string(d.id)).has_value());
  EXPECT_TRUE(records().drill(d.id).has_value());
  ASSERT_TRUE(records().delete_drill(spare.id).has_value());
  EXPECT_EQ(count("SELECT count(*) FROM drill_items WHERE drill_id = " + std::to_string(spare.id)), 0);
  ASSERT_TRUE(records().delete_assignment(c.id, a->id).has_value());
  ASSERT_TRUE(records().delete_drill(d.id).has_value());
  expect_kind(records().drill(d.id), RecordsError::Kind::not_found);
  expect_kind(records().delete_drill(d.id), RecordsError::Kind::not_found);
}

// Assignments and plays ------------------------------------------------------------------------------------------

TEST_F(RecordsTest, AssignmentsNeedAChildADrillAndADueDateFromToday) {
  const std::int64_t li = staff("ms.li");
  const Child c = add_child();
  const Child other = add_child();
  const Drill d = add_drill();
  auto a = records().assign(c.id, d.id, "2024-03-15", li, kT0 + 7);
  ASSERT_TRUE(a.has_value()) << a.error().message;
  EXPECT_EQ(a->child_id, c.id);
  EXPECT_EQ(a->drill_id, d.id);
  EXPECT_EQ(a->drill_name, d.name);
  EXPECT_EQ(a->due_date, "2024-03-15");
  EXPECT_EQ(a->assigned_by, li);
  EXPECT_EQ(a->assigned_s, kT0 + 7);
  EXPECT_EQ(a->completed_s, 0);
  EXPECT_EQ(a->plays, 0);
  EXPECT_EQ(a->items_played, 0);
  EXPECT_EQ(a->item_count, 3);

  expect_bad(records().assign(c.id, d.id, "2024-02-29", li, kT0), "due_date");
  EXPECT_EQ(refused(records().assign(c.id, d.id, "2024-02-29", li, kT0)).message, "due_date: 2024-02-29 is before today (2024-03-01)");
  expect_bad(records().assign(c.id, d.id, "2024-04-31", li, kT0), "due_date");
  expect_bad(records().assign(c.id, d.id, "", li, kT0), "due_date");
  expect_bad(records().assign(c.id, 999, "2024-03-15", li, kT0), "drill_id");
  expect_kind(records().assign(999, d.id, "2024-03-15", li, kT0), RecordsError::Kind::not_found);
  EXPECT_EQ(count("SELECT count(*) FROM assignments"), 1);

  const Assignment soon = *records().assign(c.id, d.id, std::string(kToday), li, kT0);
  const Assignment later = *records().assign(c.id, d.id, "2024-03-15", li, kT0);
  auto list = records().list_assignments(c.id);
  ASSERT_EQ(list->size(), 3u);
  EXPECT_EQ((*list)[0].id, soon.id) << "by due date";
  EXPECT_EQ((*list)[1].id, a->id) << "then id";
  EXPECT_EQ((*list)[2].id, later.id);
  EXPECT_TRUE(records().list_assignments(other.id)->empty());
  expect_kind(records().assignment(other.id, a->id), RecordsError::Kind::not_found);
  expect_kind(records().delete_assignment(other.id, a->id), RecordsError::Kind::not_found);
  EXPECT_EQ(records().assignment(c.id, a->id)->due_date, "2024-03-15");
}

TEST_F(RecordsTest, PlaysAreCountedAndTheFirstCompletionCounts) {
  const Child c = add_child();
  const Child other = add_child();
  const Drill d = add_drill();
  const Assignment a = *records().assign(c.id, d.id, kToday, 0, kT0);
  auto p = records().log_play(c.id, a.id, PlayEvent::play, 0, kT0 + 1);
  ASSERT_TRUE(p.has_value()) << p.error().message;
  EXPECT_GT(p->id, 0);
  EXPECT_EQ(p->assignment_id, a.id);
  EXPECT_EQ(p->item, 0);
  EXPECT_EQ(p->event, PlayEvent::play);
  EXPECT_EQ(p->at_s, kT0 + 1);
  ASSERT_TRUE(records().log_play(c.id, a.id, PlayEvent::play, 0, kT0 + 2).has_value());
  ASSERT_TRUE(records().log_play(c.id, a.id, PlayEvent::play, 2, kT0 + 3).has_value());

  expect_bad(records().log_play(c.id, a.id, PlayEvent::play, 3, kT0), "item");
  EXPECT_EQ(refused(records().log_play(c.id, a.id, PlayEvent::play, 3, kT0)).message, "item: 3 is not 0-2 (the drill has 3 items)");
  expect_bad(records().log_play(c.id, a.id, PlayEvent::play, -1, kT0), "item");
  expect_bad(records().log_play(c.id, a.id, static_cast<PlayEvent>(7), 0, kT0), "event");
  expect_kind(records().log_play(other.id, a.id, PlayEvent::play, 0, kT0), RecordsError::Kind::not_found);
  expect_kind(records().log_play(c.id, 999, PlayEvent::play, 0, kT0), RecordsError::Kind::not_found);

  Assignment now = *records().assignment(c.id, a.id);
  EXPECT_EQ(now.plays, 3);
  EXPECT_EQ(now.items_played, 2);
  EXPECT_EQ(now.completed_s, 0);

  auto done = records().log_play(c.id, a.id, PlayEvent::complete, 42, kT0 + 100);
  ASSERT_TRUE(done.has_value()) << done.error().message;
  EXPECT_EQ(done->item, -1) << "the item of a completion is ignored";
  EXPECT_EQ(done->event, PlayEvent::complete);
  EXPECT_EQ(records().assignment(c.id, a.id)->completed_s, kT0 + 100);
  ASSERT_TRUE(records().log_play(c.id, a.id, PlayEvent::complete, 0, kT0 + 200).has_value());
  now = *records().assignment(c.id, a.id);
  EXPECT_EQ(now.completed_s, kT0 + 100) << "the first completion stays";
  EXPECT_EQ(now.plays, 3) << "completions are not plays";
  EXPECT_EQ(count("SELECT count(*) FROM plays"), 5);

  ASSERT_TRUE(records().delete_assignment(c.id, a.id).has_value());
  EXPECT_EQ(count("SELECT count(*) FROM plays"), 0) << "plays go with their assignment";
}

TEST_F(RecordsTest, ChildDataHoldsEverythingOfOneChild) {
  const std::int64_t li = staff("ms.li");
  const Child c = add_child(new_child({li}));
  const Child other = add_child();
  const ErrorRecord r2 = add_record(c.id, "shi4", "si4", "2024-02-20");
  const ErrorRecord r1 = add_record(c.id, "zhi1", "zi1", "2024-01-10");
  add_record(other.id);
  ASSERT_TRUE(records().set_audio(c.id, r1.id, make_wav(), kT0).has_value());
  const Drill d1 = add_drill(new_drill("one"));
  const Drill unused = add_drill(new_drill("unused"));
  const Drill d2 = add_drill(new_drill("two"));
  const Assignment a1 = *records().assign(c.id, d2.id, "2024-03-20", li, kT0);
  const Assignment a2 = *records().assign(c.id, d1.id, "2024-03-10", li, kT0);
  const Assignment a3 = *records().assign(c.id, d1.id, "2024-03-30", li, kT0);
  const Assignment theirs = *records().assign(other.id, unused.id, "2024-03-10", li, kT0);
  const Play p1 = *records().log_play(c.id, a2.id, PlayEvent::play, 1, kT0 + 1);
  ASSERT_TRUE(records().log_play(other.id, theirs.id, PlayEvent::play, 0, kT0 + 2).has_value());
  const Play p2 = *records().log_play(c.id, a1.id, PlayEvent::complete, 0, kT0 + 3);

  auto data = records().child_data(c.id);
  ASSERT_TRUE(data.has_value()) << data.error().message;
  EXPECT_EQ(data->child.id, c.id);
  EXPECT_EQ(data->child.pseudonym, c.pseudonym);
  EXPECT_EQ(data->child.teacher_ids, std::vector<std::int64_t>{li});
  ASSERT_EQ(data->records.size(), 2u);
  EXPECT_EQ(data->records[0].id, r1.id) << "by date";
  EXPECT_EQ(data->records[0].audio_bytes, static_cast<std::int64_t>(make_wav().size()));
  EXPECT_EQ(data->records[1].id, r2.id);
  ASSERT_EQ(data->assignments.size(), 3u);
  EXPECT_EQ(data->assignments[0].id, a1.id) << "by id";
  EXPECT_EQ(data->assignments[1].id, a2.id);
  EXPECT_EQ(data->assignments[2].id, a3.id);
  EXPECT_EQ(data->assignments[0].completed_s, kT0 + 3);
  ASSERT_EQ(data->drills.size(), 2u) << "the drills its assignments name, each once";
  EXPECT_EQ(data->drills[0].id, d1.id);
  EXPECT_EQ(data->drills[1].id, d2.id);
  EXPECT_EQ(data->drills[0].items.size(), 3u);
  ASSERT_EQ(data->plays.size(), 2u);
  EXPECT_EQ(data->plays[0].id, p1.id);
  EXPECT_EQ(data->plays[0].item, 1);
  EXPECT_EQ(data->plays[1].id, p2.id);
  EXPECT_EQ(data->plays[1].event, PlayEvent::complete);
}

// Erasure ---------------------------------------------------------------------------------------------------------

// Every table that holds something of a child, and how to count that child's rows in it.
std::vector<std::string> rows_of(std::int64_t id) {
  const std::string c = std::to_string(id);
  return {
      "SELECT count(*) FROM users WHERE id = " + c,
      "SELECT count(*) FROM children WHERE user_id = " + c,
      "SELECT count(*) FROM child_teachers WHERE child_id = " + c,
      "SELECT count(*) FROM error_records WHERE child_id = " + c,
      "SELECT count(*) FROM record_audio WHERE record_id NOT IN (SELECT id FROM error_records)",
      "SELECT count(*) FROM record_audio a JOIN error_records r ON r.id = a.record_id WHERE r.child_id = " + c,
      "SELECT count(*) FROM assignments WHERE child_id = " + c,
      "SELECT count(*) FROM plays WHERE assignment_id NOT IN (SELECT id FROM assignments)",
      "SELECT count(*) FROM attempts WHERE child_id = " + c,
      "SELECT count(*) FROM sessions WHERE user_id = " + c,
      "SELECT count(*) FROM child_codes WHERE child_user_id = " + c,
  };
}

TEST_F(RecordsTest, EraseChildLeavesNoRowOfItAndKeepsTheAuditLog) {
  const std::int64_t li = staff("ms.li");
  const Child c = add_child(new_child({li}));
  const Child kept = add_child(new_child({li}));
  for (const Child& x : {c, kept}) {
    const ErrorRecord r = add_record(x.id);
    ASSERT_TRUE(records().set_audio(x.id, r.id, make_wav(), kT0).has_value());
    const Assignment a = *records().assign(x.id, add_drill().id, kToday, li, kT0);
    ASSERT_TRUE(records().log_play(x.id, a.id, PlayEvent::play, 0, kT0).has_value());
    ASSERT_TRUE(records().add_attempt(x.id, a.id, 0, 0, make_wav(WavSpec{.frames = 8000}), kT0).has_value());  // 0.5 s said
    ASSERT_TRUE(db().exec("INSERT INTO child_codes (code_hash, child_user_id, issued_by_user_id, created_s, expires_s)"
                          " VALUES ('" +
                          std::string(63, 'a') + std::to_string(x.id % 10) + "', " + std::to_string(x.id) + ", " + std::to_string(li) +
                          ", 1, 2)")
                    .has_value());
    ASSERT_TRUE(db().exec("INSERT INTO sessions (token_hash, user_id, created_s, last_seen_s, idle_expires_s,"
                          " absolute_expires_s) VALUES ('" +
                          std::string(63, 'b') + std::to_string(x.id % 10) + "', " + std::to_string(x.id) + ", 1, 1, 2, 3)")
                    .has_value());
    ASSERT_TRUE(audit().append({li, "create", "child", x.id, "10.0.0.1"}, kT0).has_value());
    ASSERT_TRUE(audit().append({x.id, "login", "session", 1, "10.0.0.9"}, kT0).has_value());  // the child's own device
  }
  for (const std::string& sql : rows_of(c.id))
    if (sql.find("NOT IN") == std::string::npos) { EXPECT_GT(count(sql), 0) << "before: " << sql; }
  const std::int64_t audit_rows = count("SELECT count(*) FROM audit_log");
  const std::int64_t drills = count("SELECT count(*) FROM drills");

  ASSERT_TRUE(records().erase_child(c.id).has_value());
  for (const std::string& sql : rows_of(c.id)) EXPECT_EQ(count(sql), 0) << sql;
  expect_kind(records().child(c.id), RecordsError::Kind::not_found);
  EXPECT_EQ(count("SELECT count(*) FROM audit_log"), audit_rows) << "the audit log keeps its ids";
  EXPECT_EQ(count("SELECT count(*) FROM audit_log WHERE object_id = " + std::to_string(c.id)), 1);
  // The entries the child was the actor of stay, without its device's address; the other child's keep theirs.
  EXPECT_EQ(count("SELECT count(*) FROM audit_log WHERE actor_user_id = " + std::to_string(c.id) + " AND address = ''"), 1);
  EXPECT_EQ(count("SELECT count(*) FROM audit_log WHERE actor_user_id = " + std::to_string(kept.id) + " AND address = '10.0.0.9'"), 1);
  EXPECT_EQ(count("SELECT count(*) FROM audit_log WHERE address = '10.0.0.1'"), 2) << "the teacher's addresses stay";
  EXPECT_EQ(count("SELECT count(*) FROM drills"), drills) << "drills are the teacher's, not the child's";
  EXPECT_EQ(count("SELECT count(*) FROM users WHERE id = " + std::to_string(li)), 1);
  // The other child is untouched.
  for (const std::string& sql : rows_of(kept.id))
    if (sql.find("NOT IN") == std::string::npos) { EXPECT_GT(count(sql), 0) << "kept: " << sql; }
}

// users has no AUTOINCREMENT: a staff user added after the erasure of the newest child must not get its id,
// or the child's audit entries (its plays, its sign-ins) would seem to be the new user's.
TEST_F(RecordsTest, AStaffUserAddedAfterAnErasureNeverGetsTheErasedChildsId) {
  const Child c = add_child(new_child({staff("ms.li")}));
  ASSERT_TRUE(audit().append({c.id, "play", "assignment", 1, ""}, kT0).has_value());
  ASSERT_TRUE(records().erase_child(c.id).has_value());
  auto added = auth::Accounts(db()).add_user("ms.wang", auth::Role::teacher, "a long enough password", kT0);
  ASSERT_TRUE(added.has_value()) << added.error().message;
  EXPECT_GT(added->id, c.id);
}

TEST_F(RecordsTest, EraseChildLeavesNoByteOfItInTheDatabaseFiles) {
  NewChild secret = new_child();
  secret.pseudonym = "Qzxv-谭小明-pseudonym";
  secret.notes = "notes-Jwqpk-only-here";
  const Child c = add_child(secret);
  NewChild other = new_child();
  other.pseudonym = "Kept-Pvbn-pseudonym";
  const Child kept = add_child(other);
  const ErrorRecord r = add_record(c.id);
  const WavSpec spec{1, 1, 16000, 16, 8000, 4242};  // 16,000 bytes of samples: several overflow pages
  const std::string wav = make_wav(spec);
  ASSERT_TRUE(records().set_audio(c.id, r.id, wav, kT0).has_value());
  // A change of pseudonym before the erasure must not leave the old one behind either.
  ChildPatch rename;
  rename.pseudonym = secret.pseudonym + "-2";
  ASSERT_TRUE(records().update_child(c.id, rename).has_value());

  const std::string sample_run = samples(spec).substr(9000, 48);
  const auto everywhere = [&] { return file_bytes(path()) + file_bytes(path().string() + "-wal"); };
  const auto holds = [](const std::string& file, std::string_view needle) { return file.find(needle) != std::string::npos; };
  {
    const std::string before = everywhere();
    ASSERT_TRUE(holds(before, secret.pseudonym)) << "the test would prove nothing";
    ASSERT_TRUE(holds(before, secret.notes));
    ASSERT_TRUE(holds(before, sample_run));
  }
  ASSERT_TRUE(records().erase_child(c.id).has_value());
  EXPECT_EQ(std::filesystem::file_size(path().string() + "-wal"), 0u) << "the WAL was truncated";
  const std::string after = everywhere();
  EXPECT_FALSE(holds(after, secret.pseudonym)) << "pseudonym (either version) still in the file";
  EXPECT_FALSE(holds(after, secret.notes));
  EXPECT_FALSE(holds(after, sample_run)) << "audio still in the file";
  EXPECT_TRUE(holds(after, other.pseudonym)) << "the other child is still there";
  EXPECT_TRUE(records().child(kept.id).has_value());
}

TEST_F(RecordsTest, DeletedRecordAndPurgedAudioLeaveNoBytes) {
  const Child c = add_child();
  const ErrorRecord r = add_record(c.id);
  const ErrorRecord keep = add_record(c.id);
  const WavSpec a{1, 1, 16000, 16, 4000, 501}, b{1, 1, 16000, 16, 4000, 502};
  ASSERT_TRUE(records().set_audio(c.id, r.id, make_wav(a), kT0).has_value());
  ASSERT_TRUE(records().set_audio(c.id, keep.id, make_wav(b), kT0 + 10).has_value());
  const auto everywhere = [&] { return file_bytes(path()) + file_bytes(path().string() + "-wal"); };
  const std::string run_a = samples(a).substr(5000, 48), run_b = samples(b).substr(5000, 48);
  ASSERT_NE(everywhere().find(run_a), std::string::npos);
  ASSERT_EQ(*records().purge_audio_before(kT0 + 1), 1);
  EXPECT_EQ(everywhere().find(run_a), std::string::npos) << "purged audio still in the file";
  EXPECT_NE(everywhere().find(run_b), std::string::npos);
}

// Schema -----------------------------------------------------------------------------------------------------------

TEST_F(RecordsTest, SchemaRefusesRowsOutsideItsRules) {
  const std::int64_t li = staff("ms.li");
  const Child c = add_child();
  const std::string id = std::to_string(c.id);
  const std::string teacher = std::to_string(li);
  // A child row for a staff user, a teacher who is a child, impossible dates, kinds out of order.
  EXPECT_FALSE(
      db().exec("INSERT INTO children VALUES (" + teacher + ", 'x', 2018, 'none', '', 'parent', '2024-01-01', 0, 0, 0)").has_value());
  EXPECT_FALSE(db().exec("INSERT INTO child_teachers VALUES (" + id + ", " + id + ")").has_value());
  const std::string record = "INSERT INTO error_records (child_id, target, produced, kinds, date, recorded_by, created_s) VALUES (" + id;
  EXPECT_TRUE(db().exec(record + ", 'zhi1', 'zi1', 'retroflex', '2024-02-29', 0, 0)").has_value());
  EXPECT_FALSE(db().exec(record + ", 'zhi1', 'zi1', 'retroflex', '2023-02-29', 0, 0)").has_value());
  EXPECT_FALSE(db().exec(record + ", 'zhi1', 'zi1', 'tone,initial', '2024-02-29', 0, 0)").has_value());
  EXPECT_FALSE(db().exec(record + ", 'zhi1', 'zi1', 'nasal', '2024-02-29', 0, 0)").has_value());
  EXPECT_FALSE(db().exec(record + ", '', 'zi1', '', '2024-02-29', 0, 0)").has_value());
  const std::string last = "(SELECT max(id) FROM error_records)";
  EXPECT_FALSE(db().exec("INSERT INTO record_audio VALUES (" + last + ", X'00', 1, 0)").has_value()) << "not RIFF";
  EXPECT_FALSE(db().exec("INSERT INTO record_audio VALUES (" + last + ", 'RIFF....WAVE', 12, 0)").has_value()) << "TEXT in a BLOB";
  EXPECT_FALSE(db().exec("INSERT INTO record_audio VALUES (" + last + ", CAST('RIFF....WAVE' AS BLOB), 11, 0)").has_value())
      << "bytes wrong";
  EXPECT_TRUE(db().exec("INSERT INTO record_audio VALUES (" + last + ", CAST('RIFF....WAVE' AS BLOB), 12, 0)").has_value());
  EXPECT_FALSE(db().exec("INSERT INTO drills (name, source, created_by, created_s, updated_s) VALUES ('', 'hand', 0, 0, 0)").has_value());
  const Drill d = add_drill();
  EXPECT_FALSE(db().exec("INSERT INTO drill_items VALUES (" + std::to_string(d.id) + ", 100, 'ma1', '', 1)").has_value());
  EXPECT_FALSE(db().exec("INSERT INTO drill_items VALUES (" + std::to_string(d.id) + ", 5, 'ma1', '', 21)").has_value());
  const Assignment a = *records().assign(c.id, d.id, kToday, 0, kT0);
  EXPECT_FALSE(db().exec("INSERT INTO plays (assignment_id, item, event, at_s) VALUES (" + std::to_string(a.id) + ", 0, 'complete', 0)")
                   .has_value());
  EXPECT_FALSE(
      db().exec("INSERT INTO plays (assignment_id, item, event, at_s) VALUES (" + std::to_string(a.id) + ", -1, 'play', 0)").has_value());
  EXPECT_FALSE(db().exec("INSERT INTO plays (assignment_id, item, event, at_s) VALUES (999, 0, 'play', 0)").has_value()) << "foreign key";
  EXPECT_EQ(count("SELECT count(*) FROM plays"), 0);
}

TEST_F(RecordsTest, StoreWithAccountsMigratesToRecordsKeepingItsUsers) {
  const auto file = dir_ / "old.db";
  std::int64_t teacher = 0;
  {
    auto old = store::Database::open(file);
    ASSERT_TRUE(old.has_value());
    const auto migrations = schema_migrations();
    ASSERT_GE(migrations.size(), 5u);
    ASSERT_EQ(migrations[3].name, "004_accounts.sql");
    ASSERT_EQ(migrations[4].name, "005_records.sql");
    auto applied = store::migrate(*old, migrations.first(4));
    ASSERT_TRUE(applied.has_value()) << applied.error().message;
    EXPECT_EQ(*store::schema_version(*old), 4);
    ASSERT_TRUE(old->exec("INSERT INTO users (name, role, password_hash, created_s) VALUES"
                          " ('admin', 'admin', '$argon2id$not-a-real-hash', 1), ('ms.li', 'teacher', '$argon2id$not-a-real-hash', 2),"
                          " ('child-3', 'child', NULL, 3)")
                    .has_value());
    ASSERT_TRUE(old->exec("INSERT INTO audit_log (at_s, actor_user_id, action, object_kind, object_id) VALUES"
                          " (1, 0, 'create', 'user', 1)")
                    .has_value());
    EXPECT_FALSE(old->exec("SELECT count(*) FROM children").has_value()) << "no records before 005";
    teacher = 2;
  }
  auto db = store::open_store(file);
  ASSERT_TRUE(db.has_value()) << db.error().message;
  // The newest migration's number: the numbers may have gaps (012 was written before 011).
  EXPECT_EQ(*store::schema_version(*db), std::stoi(std::string(schema_migrations().back().name.substr(0, 3))));
  auto users = db->prepare("SELECT count(*) FROM users");
  ASSERT_TRUE(*users->step());
  EXPECT_EQ(users->integer(0), 3);
  for (const char* table :
       {"children", "child_teachers", "error_records", "record_audio", "drills", "drill_items", "assignments", "plays"}) {
    auto stmt = db->prepare(std::string("SELECT strict FROM pragma_table_list WHERE name = '") + table + "'");
    ASSERT_TRUE(stmt.has_value());
    ASSERT_TRUE(*stmt->step()) << table;
    EXPECT_EQ(stmt->integer(0), 1) << table << " is STRICT";
  }
  Records records(*db);
  auto c = records.add_child(new_child({teacher}), 1, kT0);
  ASSERT_TRUE(c.has_value()) << c.error().message;
  EXPECT_EQ(c->id, 4) << "after the users already there";
  EXPECT_EQ(c->login_name, "child-4");
  EXPECT_EQ(c->teacher_ids, std::vector<std::int64_t>{teacher});
  auto fk = db->prepare("SELECT count(*) FROM pragma_foreign_key_check");
  ASSERT_TRUE(*fk->step());
  EXPECT_EQ(fk->integer(0), 0);
}

}  // namespace
}  // namespace fayin::records
