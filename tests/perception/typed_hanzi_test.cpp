// A perception test's texts typed in Hanzi keep their characters beside their tone-numbered pinyin
// (schema/014_perception_hanzi.sql): a pair's a and b, a rating text; a text typed in pinyin keeps none; the same
// pair or text typed once in Hanzi and once in pinyin is still given twice; a store of version 13 with a test
// migrates to 14 keeping every row, its items read back with no Hanzi.
#include <gtest/gtest.h>

#include "embedded.hpp"
#include "perception_fixture.hpp"
#include "store/migrations.hpp"

namespace fayin::perception {
namespace {

NewTest typed_pairs(std::vector<std::int64_t> raters) {
  NewTest t;
  t.name = "知道 / 资道";
  t.kind = TestKind::discrimination;
  t.items = {{"知道", "\u3000资道 "}, {"shi1", "四"}, {"你好 ma5", "ni3 hao3"}};
  t.views = {View::mid};
  t.models = {Model::cm};
  t.raters = std::move(raters);
  return t;
}

TEST_F(PerceptionStoreTest, TextsTypedInHanziKeepThemBesideTheirPinyin) {
  const std::int64_t rater = staff("rater.hz");
  auto made = tests().create(typed_pairs({rater}), 1, kT0);
  ASSERT_TRUE(made.has_value()) << made.error().message;
  ASSERT_EQ(made->items.size(), 3u);
  const Item& first = made->items[0];
  EXPECT_EQ(first.a, "zhi1 dao4");
  EXPECT_EQ(first.b, "zi1 dao4");
  EXPECT_EQ(first.a_hanzi, "知道");
  EXPECT_EQ(first.b_hanzi, "资道") << "without the white space around it (the ideographic space too)";
  EXPECT_EQ(made->items[1].a_hanzi, "") << "typed in pinyin";
  EXPECT_EQ(made->items[1].b, "si4");
  EXPECT_EQ(made->items[1].b_hanzi, "四");
  EXPECT_EQ(made->items[2].a_hanzi, "你好 ma5") << "a mixed text as typed, pinyin and all";
  EXPECT_EQ(made->items[2].b_hanzi, "");
  // Read again, from the store.
  auto again = tests().test(made->id);
  ASSERT_TRUE(again.has_value()) << again.error().message;
  EXPECT_EQ(again->items[0].a_hanzi, "知道");
  EXPECT_EQ(again->items[0].b_hanzi, "资道");

  // A rating text likewise; 事 and shi4 are one text, given twice.
  NewTest rating;
  rating.name = "ratings";
  rating.kind = TestKind::rating;
  rating.items = {{"事", ""}, {"zhi1", ""}};
  rating.views = {View::both};
  rating.models = {Model::paper};
  rating.raters = {rater};
  auto rated = tests().create(rating, 1, kT0);
  ASSERT_TRUE(rated.has_value()) << rated.error().message;
  EXPECT_EQ(rated->items[0].hanzi(), "事");
  EXPECT_EQ(rated->items[1].hanzi(), "");
  rating.items = {{"事", ""}, {"shi4", ""}};
  auto twice = tests().create(rating, 1, kT0);
  ASSERT_FALSE(twice.has_value());
  EXPECT_EQ(twice.error().message, "items[1].text: 'shi4' is given twice");
  NewTest pairs = typed_pairs({rater});
  pairs.items = {{"知", "资"}, {"zi1", "zhī"}};
  auto pair_twice = tests().create(pairs, 1, kT0);
  ASSERT_FALSE(pair_twice.has_value());
  EXPECT_EQ(pair_twice.error().message, "items[1]: the pair is given twice");
  EXPECT_EQ(count("SELECT count(*) FROM perception_tests"), 2) << "the refusals stored nothing";
}

// A rater's answer names a text by its pinyin, or as typed: 知 for zhi1.
TEST_F(PerceptionStoreTest, ARaterMayNameTheFirstTextInHanzi) {
  const std::int64_t rater = staff("rater.first");
  NewTest t = typed_pairs({rater});
  t.items = {{"知", "资"}};
  auto made = tests().create(t, 1, kT0);
  ASSERT_TRUE(made.has_value()) << made.error().message;
  NewAnswer given;
  given.first = "资";
  given.response_ms = 10;
  auto answered = tests().answer(*made, rater, given, kT0);
  ASSERT_TRUE(answered.has_value()) << answered.error().message;
  EXPECT_EQ(answered->first, "zi1");
}

TEST_F(PerceptionStoreTest, AStoreOfVersion13WithATestMigratesKeepingItWithoutHanzi) {
  const auto file = dir_ / "v13.db";
  const auto all = schema_migrations();
  ASSERT_GE(all.size(), 14u);
  ASSERT_EQ(all[13].name, std::string_view("014_perception_hanzi.sql"));
  {
    auto old = store::Database::open(file);
    ASSERT_TRUE(old.has_value());
    ASSERT_TRUE(store::migrate(*old, all.first(13)).has_value());
    EXPECT_EQ(*store::schema_version(*old), 13);
    const auto inserted = old->exec(
        "INSERT INTO users (id, name, role, password_hash, created_s) VALUES (2, 'r', 'rater', '$argon2id$not-a-real-hash', 1);"
        "INSERT INTO perception_tests (id, name, kind, created_by, created_s, speaker_id, speed, repetitions, views,"
        " models) VALUES (5, 'old', 'discrimination', 2, 1, 'default', 0.5, 1, '[\"front\"]', '[\"cm\"]');"
        "INSERT INTO perception_items (id, test_id, position, a, b) VALUES (8, 5, 0, 'zhi1 dao4', 'zi1 dao4');"
        "INSERT INTO perception_raters VALUES (5, 2, 77);");
    ASSERT_TRUE(inserted.has_value()) << inserted.error().message;
  }
  {
    auto db = store::open_store(file);
    ASSERT_TRUE(db.has_value()) << db.error().message;
    EXPECT_EQ(*store::schema_version(*db), static_cast<int>(all.size()));
    PerceptionTests tests(*db);
    auto test = tests.test(5);
    ASSERT_TRUE(test.has_value()) << test.error().message;
    ASSERT_EQ(test->items.size(), 1u);
    EXPECT_EQ(test->items[0].id, 8);
    EXPECT_EQ(test->items[0].a, "zhi1 dao4");
    EXPECT_EQ(test->items[0].b, "zi1 dao4");
    EXPECT_EQ(test->items[0].a_hanzi, "");
    EXPECT_EQ(test->items[0].b_hanzi, "");
    ASSERT_EQ(test->raters.size(), 1u);
    EXPECT_EQ(test->raters[0].seed, 77u);
    // The new columns hold the texts' limit.
    EXPECT_FALSE(db->exec("UPDATE perception_items SET a_hanzi = '" + std::string(201, 'x') + "' WHERE id = 8").has_value());
  }
}

}  // namespace
}  // namespace fayin::perception
