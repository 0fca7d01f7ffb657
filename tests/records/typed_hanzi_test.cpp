// Texts typed in Hanzi keep their characters beside their tone-numbered pinyin (schema/013_typed_hanzi.sql): a
// record's target and what was heard, a drill item's texts, and the attempt made at one (copied from its item, and
// on to the record made of it); a text typed in pinyin keeps none; a store of version 12 with rows migrates to 13
// keeping every row, each read back with no Hanzi.
#include <gtest/gtest.h>

#include "records/records.hpp"
#include "records_fixture.hpp"
#include "store/migrations.hpp"

namespace fayin::records {
namespace {

std::string wav_of_ms(std::uint32_t ms) { return make_wav(WavSpec{.frames = ms * 16}); }

TEST_F(RecordsTest, ARecordTypedInHanziKeepsThemBesideItsPinyin) {
  const Child c = add_child();
  const ErrorRecord r = add_record(c.id, "  知道　", "zi1 dao4");
  EXPECT_EQ(r.target, "zhi1 dao4");
  EXPECT_EQ(r.target_hanzi, "知道") << "without the white space around it (the ideographic space too)";
  EXPECT_EQ(r.produced, "zi1 dao4");
  EXPECT_EQ(r.produced_hanzi, "") << "typed in pinyin";
  EXPECT_EQ(r.kinds, std::vector<std::string>{"retroflex"});
  const ErrorRecord marks = add_record(c.id, "zhī dào", "资道");
  EXPECT_EQ(marks.target_hanzi, "");
  EXPECT_EQ(marks.produced, "zi1 dao4");
  EXPECT_EQ(marks.produced_hanzi, "资道");
  const ErrorRecord mixed = add_record(c.id, "你好 ma5", "ni3 hao3 ma5");
  EXPECT_EQ(mixed.target_hanzi, "你好 ma5") << "as typed, pinyin and all";
  auto again = records().record(c.id, r.id);
  ASSERT_TRUE(again.has_value()) << again.error().message;
  EXPECT_EQ(again->target_hanzi, "知道");
  auto listed = records().list_records(c.id);
  ASSERT_TRUE(listed.has_value());
  ASSERT_EQ(listed->size(), 3u);
  EXPECT_EQ(listed->front().target_hanzi, "知道");
  EXPECT_EQ((*listed)[1].produced_hanzi, "资道");
  auto other = records().record(add_child().id, r.id);
  ASSERT_FALSE(other.has_value());
  EXPECT_EQ(other.error().kind, RecordsError::Kind::not_found) << "another child's record";
}

TEST_F(RecordsTest, ADrillItemsHanziGoToItsAttemptsAndTheirRecords) {
  const Child c = add_child();
  const Drill d = add_drill(NewDrill{"words", "hand", {{"知道", "资道", 2}, {"zhī", "", 1}, {"lǎo shī", "老师", 1}}});
  ASSERT_EQ(d.items.size(), 3u);
  EXPECT_EQ(d.items[0].text, "zhi1 dao4");
  EXPECT_EQ(d.items[0].hanzi, "知道");
  EXPECT_EQ(d.items[0].pair_with, "zi1 dao4");
  EXPECT_EQ(d.items[0].pair_hanzi, "资道");
  EXPECT_EQ(d.items[1].hanzi, "");
  EXPECT_EQ(d.items[1].pair_hanzi, "");
  EXPECT_EQ(d.items[2].hanzi, "");
  EXPECT_EQ(d.items[2].pair_hanzi, "老师");
  // Replacing the drill derives them again from what is typed now.
  auto replaced = records().replace_drill(d.id, NewDrill{"words", "hand", {{"zhi1 dao4", "资道", 2}}}, kT0 + 1);
  ASSERT_TRUE(replaced.has_value()) << replaced.error().message;
  EXPECT_EQ(replaced->items[0].hanzi, "");
  EXPECT_EQ(replaced->items[0].pair_hanzi, "资道");
  ASSERT_TRUE(records().replace_drill(d.id, NewDrill{"words", "hand", {{"知道", "资道", 2}}}, kT0 + 2).has_value());

  const std::int64_t assignment = records().assign(c.id, d.id, kToday, 0, kT0).value().id;
  auto first = records().add_attempt(c.id, assignment, 0, 0, wav_of_ms(500), kT0 + 5);
  ASSERT_TRUE(first.has_value()) << first.error().message;
  EXPECT_EQ(first->text, "zhi1 dao4");
  EXPECT_EQ(first->hanzi, "知道");
  auto paired = records().add_attempt(c.id, assignment, 0, 1, wav_of_ms(500), kT0 + 6);
  ASSERT_TRUE(paired.has_value()) << paired.error().message;
  EXPECT_EQ(paired->text, "zi1 dao4");
  EXPECT_EQ(paired->hanzi, "资道");
  auto made = records().record_attempt(c.id, first->id, "zi1 dao4", "", 0, kT0 + 10);
  ASSERT_TRUE(made.has_value()) << made.error().message;
  EXPECT_EQ(made->target, "zhi1 dao4");
  EXPECT_EQ(made->target_hanzi, "知道") << "the attempt's Hanzi";
  EXPECT_EQ(made->produced_hanzi, "");
  auto heard_in_hanzi = records().record_attempt(c.id, paired->id, "资道", "", 0, kT0 + 11);
  ASSERT_TRUE(heard_in_hanzi.has_value()) << heard_in_hanzi.error().message;
  EXPECT_EQ(heard_in_hanzi->target_hanzi, "资道");
  EXPECT_EQ(heard_in_hanzi->produced_hanzi, "资道");
  EXPECT_TRUE(heard_in_hanzi->kinds.empty());

  auto data = records().child_data(c.id);
  ASSERT_TRUE(data.has_value()) << data.error().message;
  ASSERT_EQ(data->attempts.size(), 2u);
  EXPECT_EQ(data->attempts[0].hanzi, "知道");
  ASSERT_EQ(data->drills.size(), 1u);
  EXPECT_EQ(data->drills[0].items[0].pair_hanzi, "资道");
}

TEST_F(RecordsTest, AStoreOfVersion12WithRowsMigratesKeepingThemWithoutHanzi) {
  const auto file = dir_ / "v12.db";
  const auto all = schema_migrations();
  ASSERT_GE(all.size(), 13u);
  ASSERT_EQ(all[12].name, std::string_view("013_typed_hanzi.sql"));
  {
    auto old = store::Database::open(file);
    ASSERT_TRUE(old.has_value());
    ASSERT_TRUE(store::migrate(*old, all.first(12)).has_value());
    EXPECT_EQ(*store::schema_version(*old), 12);
    ASSERT_TRUE(
        old->exec(
               "INSERT INTO users (id, name, role, password_hash, created_s) VALUES"
               " (2, 'ms.li', 'teacher', '$argon2id$not-a-real-hash', 1), (3, 'child-3', 'child', NULL, 1);"
               "INSERT INTO children VALUES (3, '小明', 2018, 'none', '', 'parent', '2024-02-20', 2, 1, 1);"
               "INSERT INTO child_teachers VALUES (3, 2);"
               "INSERT INTO error_records (id, child_id, target, produced, kinds, date, recorded_by, created_s)"
               " VALUES (7, 3, 'zhi1 dao4', 'zi1 dao4', 'retroflex', '2024-02-28', 2, 5);"
               "INSERT INTO drills VALUES (4, 'zh and z', 'hand', 2, 1, 1);"
               "INSERT INTO drill_items VALUES (4, 0, 'zhi1 dao4', 'zi1 dao4', 3), (4, 1, 'chi1', '', 1);"
               "INSERT INTO assignments (id, child_id, drill_id, due_date, assigned_by, assigned_s) VALUES (5, 3, 4, '2024-03-01', 2, 1);"
               "INSERT INTO attempts (id, child_id, assignment_id, item, text, wav, bytes, duration_ms, created_s, record_id)"
               " VALUES (9, 3, 5, 0, 'zhi1 dao4', CAST('RIFF....WAVE' AS BLOB), 12, 800, 6, 7);")
            .has_value());
  }
  auto db = store::open_store(file);
  ASSERT_TRUE(db.has_value()) << db.error().message;
  EXPECT_EQ(*store::schema_version(*db), static_cast<int>(all.size()));
  Records records(*db);
  auto data = records.child_data(3);
  ASSERT_TRUE(data.has_value()) << data.error().message;
  ASSERT_EQ(data->records.size(), 1u);
  const ErrorRecord& r = data->records.front();
  EXPECT_EQ(r.id, 7);
  EXPECT_EQ(r.target, "zhi1 dao4");
  EXPECT_EQ(r.produced, "zi1 dao4");
  EXPECT_EQ(r.kinds, std::vector<std::string>{"retroflex"});
  EXPECT_EQ(r.date, "2024-02-28");
  EXPECT_EQ(r.target_hanzi, "");
  EXPECT_EQ(r.produced_hanzi, "");
  ASSERT_EQ(data->drills.size(), 1u);
  ASSERT_EQ(data->drills[0].items.size(), 2u);
  EXPECT_EQ(data->drills[0].items[0].text, "zhi1 dao4");
  EXPECT_EQ(data->drills[0].items[0].pair_with, "zi1 dao4");
  EXPECT_EQ(data->drills[0].items[0].repetitions, 3);
  EXPECT_EQ(data->drills[0].items[0].hanzi, "");
  EXPECT_EQ(data->drills[0].items[1].pair_hanzi, "");
  ASSERT_EQ(data->attempts.size(), 1u);
  EXPECT_EQ(data->attempts[0].id, 9);
  EXPECT_EQ(data->attempts[0].text, "zhi1 dao4");
  EXPECT_EQ(data->attempts[0].record_id, 7);
  EXPECT_EQ(data->attempts[0].hanzi, "");
  auto wav = records.attempt_audio(3, 9);
  ASSERT_TRUE(wav.has_value());
  EXPECT_EQ(*wav, "RIFF....WAVE");
  // The new columns hold the limit the texts have.
  EXPECT_FALSE(db->exec("UPDATE error_records SET target_hanzi = '" + std::string(201, 'x') + "' WHERE id = 7").has_value());
  // And the migrated store takes new texts with their Hanzi.
  auto added = records.add_record(3, NewRecord{"知道", "zhi1 dao4", "2024-02-29", ""}, 2, kT0);
  ASSERT_TRUE(added.has_value()) << added.error().message;
  EXPECT_EQ(added->target_hanzi, "知道");
  EXPECT_GT(added->id, 7);
}

}  // namespace
}  // namespace fayin::records
