// Perception tests in a real store (server/perception/tests.hpp, schema/006_perception.sql): creation with every
// field checked and nothing stored on a refusal, texts canonicalized, references found among the speaker's
// recordings, seeds per rater, sequences from the seed, resumption, immutable answers, and what deletion does.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>
#include <tuple>

#include "perception/stats.hpp"
#include "perception_fixture.hpp"

namespace fayin::perception {
namespace {

NewTest pairs_test(std::vector<std::int64_t> raters) {
  NewTest t;
  t.name = "zh vs z, 前 and 侧";
  t.kind = TestKind::discrimination;
  t.items = {{"zhī", "zi1"}, {"shi1", "sī"}, {"chi1", "ci1"}};
  t.views = {View::front, View::side};
  t.models = {Model::cm};
  t.raters = std::move(raters);
  return t;
}

NewTest rating_test(std::vector<std::int64_t> raters, std::string speaker = "lab") {
  NewTest t;
  t.name = "Table 3";
  t.kind = TestKind::rating;
  t.items = {{"zhī shì", ""}, {"ma1 ma5", ""}, {"ni3", ""}};
  t.views = {View::both};
  t.models = {Model::paper, Model::fitted};
  t.speaker = std::move(speaker);
  t.repetitions = 2;
  t.raters = std::move(raters);
  return t;
}

TEST_F(PerceptionStoreTest, CreateCanonicalizesTextsAndDrawsASeedPerRater) {
  const std::int64_t teacher = staff("ms.li", "teacher");
  const std::int64_t r1 = staff("rater.a"), r2 = staff("rater.b"), admin = staff("boss", "admin");
  auto made = tests().create(pairs_test({r2, r1, admin, teacher}), teacher, kT0);
  ASSERT_TRUE(made.has_value()) << made.error().message;
  EXPECT_EQ(made->name, "zh vs z, 前 and 侧");
  EXPECT_EQ(made->created_by, teacher);
  EXPECT_EQ(made->speaker, "default");
  EXPECT_TRUE(made->speaker_estimated) << "the default speaker's targets are estimates";
  EXPECT_DOUBLE_EQ(made->speed, kDefaultSpeed);
  ASSERT_EQ(made->items.size(), 3u);
  EXPECT_EQ(made->items[0].a, "zhi1");
  EXPECT_EQ(made->items[0].b, "zi1");
  EXPECT_EQ(made->items[1].b, "si1");
  EXPECT_EQ(made->items[2].position, 2);
  EXPECT_EQ(made->trials_per_rater(), 3 * 2 * 1);
  ASSERT_EQ(made->raters.size(), 4u);
  std::set<std::uint64_t> seeds;
  for (const Rater& r : made->raters) {
    EXPECT_LT(r.seed, 1ULL << 63);
    EXPECT_EQ(r.answered, 0);
    seeds.insert(r.seed);
  }
  EXPECT_EQ(seeds.size(), 4u) << "each rater draws their own seed";
  EXPECT_EQ(made->raters[0].user_id, std::min({r1, r2, admin, teacher}));
  EXPECT_EQ(made->rater(r1)->name, "rater.a");

  // Read back, listed, and listed per creator and per rater.
  auto again = tests().test(made->id);
  ASSERT_TRUE(again.has_value());
  EXPECT_EQ(again->rater(r2)->seed, made->rater(r2)->seed);
  EXPECT_EQ(again->views, (std::vector<View>{View::front, View::side}));
  EXPECT_EQ(tests().list()->size(), 1u);
  EXPECT_EQ(tests().list(teacher)->size(), 1u);
  EXPECT_EQ(tests().list(admin)->size(), 0u);
  EXPECT_EQ(tests().rated_by(r1)->size(), 1u);
  EXPECT_EQ(tests().rated_by(staff("nobody"))->size(), 0u);
}

TEST_F(PerceptionStoreTest, EveryBadFieldIsRefusedNamingItAndNothingIsStored) {
  const std::int64_t teacher = staff("ms.li", "teacher");
  const std::int64_t rater = staff("rater.a"), off = staff("rater.off", "rater", true), kid = child("child-9");
  struct Case {
    std::function<void(NewTest&)> change;
    std::string names;
  };
  const std::vector<Case> cases = {
      {[](NewTest& t) { t.name = ""; }, "name:"},
      {[](NewTest& t) { t.name = "   "; }, "name:"},
      {[](NewTest& t) { t.name = "\u00a0\u00a0"; }, "name: 1-100 characters are required"},
      {[](NewTest& t) { t.name = " \u00a0\u3000"; }, "name: 1-100 characters are required"},
      {[](NewTest& t) { t.name = std::string(101, 'x'); }, "name: 101 characters"},
      {[](NewTest& t) { t.name = "a\x01"; }, "name: control"},
      {[](NewTest& t) { t.name = "\xff"; }, "name: invalid UTF-8"},
      {[](NewTest& t) { t.items.clear(); }, "items: 1-50"},
      {[](NewTest& t) {
         t.items.assign(51, {"zhi1", "zi1"});
       },
       "items: 1-50"},
      {[](NewTest& t) { t.items[1].a = "zhx1"; }, "items[1].a:"},
      {[](NewTest& t) { t.items[2].b = ""; }, "items[2].b: no syllables"},
      {[](NewTest& t) { t.items[0].b = "zhī"; }, "items[0].b: the same text as a"},
      {[](NewTest& t) {
         t.items[2] = {"zi1", "zhi1"};
       },
       "items[2]: the pair is given twice"},
      {[](NewTest& t) { t.items[0].a = std::string(201, 'a'); }, "items[0].a: 201 bytes"},
      {[](NewTest& t) { t.views.clear(); }, "views:"},
      {[](NewTest& t) {
         t.views = {View::side, View::side};
       },
       "views[1]: 'side' is given twice"},
      {[](NewTest& t) {
         t.views = {View::mid, View::front, View::side, View::both};
       },
       "views: 4 given, at most 3"},
      {[](NewTest& t) { t.models.clear(); }, "models:"},
      {[](NewTest& t) { t.speed = 0.01; }, "speed:"},
      {[](NewTest& t) { t.speed = 4.5; }, "speed:"},
      {[](NewTest& t) { t.repetitions = 0; }, "repetitions:"},
      {[](NewTest& t) { t.repetitions = 11; }, "repetitions:"},
      {[](NewTest& t) {
         t.items.clear();
         for (int i = 0; i < 50; ++i)
           t.items.push_back(
               {"zhi" + std::to_string(i % 4 + 1), "zi" + std::to_string(i / 4 % 4 + 1) + " ma" + std::to_string(i / 16 + 1)});
         t.views = {View::front, View::side, View::both};
         t.models = {Model::paper, Model::cm};
         t.repetitions = 7;
       },
       "trials per rater, at most 2000"},
      {[](NewTest& t) { t.speaker = "nobody"; }, "speaker: no speaker 'nobody'"},
      {[](NewTest& t) { t.raters.clear(); }, "raters: 1-100"},
      {[&](NewTest& t) {
         t.raters = {rater, rater};
       },
       "raters[1]:"},
      {[&](NewTest& t) {
         t.raters = {rater, off};
       },
       "raters[1]: " + std::to_string(off) + " is not an enabled rater"},
      {[&](NewTest& t) { t.raters = {kid}; }, "raters[0]:"},
      {[](NewTest& t) { t.raters = {99999}; }, "raters[0]:"},
  };
  for (const Case& c : cases) {
    NewTest t = pairs_test({rater});
    c.change(t);
    auto made = tests().create(t, teacher, kT0);
    ASSERT_FALSE(made.has_value()) << c.names;
    EXPECT_EQ(made.error().kind, PerceptionError::Kind::bad_input) << made.error().message;
    EXPECT_NE(made.error().message.find(c.names), std::string::npos) << "'" << made.error().message << "' should name " << c.names;
    EXPECT_EQ(count("SELECT count(*) FROM perception_tests"), 0);
    EXPECT_EQ(count("SELECT count(*) FROM perception_items"), 0);
    EXPECT_EQ(count("SELECT count(*) FROM perception_raters"), 0);
  }
  // A rating test's items are single texts, each once.
  NewTest r = rating_test({rater}, "default");
  r.items[1].b = "zi1";
  EXPECT_NE(tests().create(r, teacher, kT0).error().message.find("items[1].b"), std::string::npos);
  r = rating_test({rater}, "default");
  r.items[2].a = "zhī shì";
  EXPECT_NE(tests().create(r, teacher, kT0).error().message.find("items[2].text: 'zhi1 shi4' is given twice"), std::string::npos);
  EXPECT_EQ(count("SELECT count(*) FROM perception_tests"), 0);
}

TEST_F(PerceptionStoreTest, RecordingOfTextReadsWordLabelsOrTheNameAsPinyin) {
  import_lab({recording("lab_003", {"sil", "zhi1", "shi4", "sp"}), recording("ma1_ma5", {}), recording("lab_001", {"the", "cat"}),
              recording("lab_002", {"zhi1", "shi4"}), recording("lab_004", {"sil", "你", "好", "#"})});
  const auto of = [&](std::string_view speaker, std::string_view text) {
    auto found = store::recording_of_text(db(), speaker, text);
    EXPECT_TRUE(found.has_value()) << found.error().message;
    return found.value_or(std::nullopt).value_or("<none>");
  };
  EXPECT_EQ(of("lab", "zhi1 shi4"), "lab_002") << "silence marks left out; the first in name order";
  EXPECT_EQ(of("lab", "ni3 hao3"), "lab_004") << "labels in Hanzi";
  EXPECT_EQ(of("lab", "ma1 ma5"), "ma1_ma5") << "a name read as pinyin";
  EXPECT_EQ(of("lab", "zhi1"), "<none>") << "the whole text, not a part";
  EXPECT_EQ(of("lab", "zhi1 shi4 zhi1"), "<none>");
  EXPECT_EQ(of("lab", "zhi1 shi1"), "<none>") << "tones count";
  EXPECT_EQ(of("default", "zhi1 shi4"), "<none>") << "the default speaker has no recordings";
  EXPECT_EQ(of("nobody", "zhi1 shi4"), "<none>");
  EXPECT_EQ(of("lab", ""), "<none>");
}

TEST_F(PerceptionStoreTest, OnlyPauseMarksAreLeftOutAndLabelsAreReadAsOneText) {
  import_lab({recording("a_unknown", {"sil", "zhi1", "umm", "shi4"}), recording("b_pauses", {"pau", "zhi1", "", "SP", "shi4", "#"}),
              recording("c_bank", {"银", "行"}), recording("d_walk", {"行"}), recording("e_pinyin", {"ma1", "ma5"}),
              recording("ma1_ma5", {"ni3"})});
  auto by_text = store::recordings_by_text(db(), "lab");
  ASSERT_TRUE(by_text.has_value()) << by_text.error().message;
  const auto of = [&](const std::string& text) {
    const auto it = by_text->find(text);
    return it == by_text->end() ? std::string("<none>") : it->second;
  };
  EXPECT_EQ(of("zhi1 shi4"), "b_pauses") << "a label that is not a pause mark (umm) means a_unknown is not this text";
  EXPECT_EQ(of("yin2 hang2"), "c_bank") << "银 + 行 is read as 银行";
  EXPECT_EQ(of("xing2"), "d_walk") << "行 alone";
  EXPECT_EQ(of("ma1 ma5"), "e_pinyin") << "labels and names alike: the first in name order";
  EXPECT_EQ(of("ni3"), "ma1_ma5");
  EXPECT_EQ(store::recording_of_text(db(), "lab", "yin2 hang2")->value_or("<none>"), "c_bank") << "the same answer one text at a time";
}

TEST_F(PerceptionStoreTest, RatingTextsGetTheSpeakersRecordingAsReferenceOrAudio) {
  import_lab({recording("lab_001", {"sil", "zhi1", "shi4", "sil"}), recording("ma1_ma5", {})});
  const std::int64_t rater = staff("rater.a");
  auto made = tests().create(rating_test({rater}), 0, kT0);
  ASSERT_TRUE(made.has_value()) << made.error().message;
  EXPECT_FALSE(made->speaker_estimated) << "lab's targets come from recordings";
  ASSERT_EQ(made->items.size(), 3u);
  EXPECT_EQ(made->items[0].text(), "zhi1 shi4");
  EXPECT_EQ(made->items[0].recording, "lab_001");
  EXPECT_EQ(made->items[1].recording, "ma1_ma5");
  EXPECT_EQ(made->items[2].recording, "") << "no recording of ni3: audio only";
  EXPECT_EQ(count("SELECT count(*) FROM perception_items WHERE reference = 'audio' AND recording IS NULL"), 1);
  // The reference was fixed at creation: re-importing the speaker without the recording changes nothing stored.
  import_lab({});
  EXPECT_EQ(tests().test(made->id)->items[0].recording, "lab_001");
}

TEST_F(PerceptionStoreTest, ASequenceIsEveryItemConditionAndRepetitionOnceInTheSeedsOrder) {
  const std::int64_t rater = staff("rater.a");
  auto made = tests().create(rating_test({rater}, "default"), 0, kT0);
  ASSERT_TRUE(made.has_value()) << made.error().message;
  const std::uint64_t seed = made->raters[0].seed;
  const std::vector<ScheduledTrial> seq = trial_sequence(*made, seed);
  ASSERT_EQ(static_cast<int>(seq.size()), made->trials_per_rater());
  ASSERT_EQ(seq.size(), 3u * 2u * 2u);
  const std::vector<Condition> conditions = made->conditions();
  ASSERT_EQ(conditions.size(), 2u);
  EXPECT_EQ(conditions[1], (Condition{View::both, Model::fitted}));
  // Trial i is trial_order's i-th draw over items x conditions: item k / C, condition k % C.
  const std::vector<Trial> order = trial_order(3 * 2, 2, seed);
  std::set<std::tuple<int, int, int>> seen;
  for (std::size_t i = 0; i < seq.size(); ++i) {
    EXPECT_EQ(seq[i].index, static_cast<int>(i));
    EXPECT_EQ(seq[i].item, order[i].item / 2);
    EXPECT_EQ(seq[i].condition, conditions[static_cast<std::size_t>(order[i].item % 2)]);
    EXPECT_EQ(seq[i].repetition, order[i].repetition);
    EXPECT_EQ(seq[i].swapped, order[i].swapped);
    seen.insert({seq[i].item, order[i].item % 2, seq[i].repetition});
  }
  EXPECT_EQ(seen.size(), seq.size());
  EXPECT_EQ(trial_sequence(*made, seed), seq) << "the same seed, the same sequence";
  EXPECT_NE(trial_sequence(*made, seed ^ 1), seq) << "another seed, another sequence";
}

TEST_F(PerceptionStoreTest, TwoViewsByTwoModelsAreFourConditionsViewsOuter) {
  const std::int64_t rater = staff("rater.a");
  NewTest t = pairs_test({rater});
  t.views = {View::front, View::side};
  t.models = {Model::paper, Model::cm};
  auto made = tests().create(t, 0, kT0);
  ASSERT_TRUE(made.has_value()) << made.error().message;
  const std::vector<Condition> conditions = made->conditions();
  ASSERT_EQ(conditions.size(), 4u);
  EXPECT_EQ(conditions[0], (Condition{View::front, Model::paper}));
  EXPECT_EQ(conditions[1], (Condition{View::front, Model::cm})) << "views outer: the second condition keeps the first view";
  EXPECT_EQ(conditions[2], (Condition{View::side, Model::paper}));
  EXPECT_EQ(conditions[3], (Condition{View::side, Model::cm}));
  ASSERT_EQ(made->trials_per_rater(), 3 * 4);
  // Item-condition k is item k / 4 under condition k % 4, for every k trial_order draws.
  const std::uint64_t seed = made->raters[0].seed;
  const std::vector<ScheduledTrial> seq = trial_sequence(*made, seed);
  const std::vector<Trial> order = trial_order(3 * 4, 1, seed);
  ASSERT_EQ(seq.size(), order.size());
  std::set<std::pair<int, std::size_t>> cells;
  for (std::size_t i = 0; i < seq.size(); ++i) {
    EXPECT_EQ(seq[i].item, order[i].item / 4) << i;
    EXPECT_EQ(seq[i].condition, conditions[static_cast<std::size_t>(order[i].item % 4)]) << i;
    cells.emplace(seq[i].item, static_cast<std::size_t>(order[i].item % 4));
  }
  EXPECT_EQ(cells.size(), 12u) << "every item under every condition once";
}

TEST_F(PerceptionStoreTest, TheCutawayIsAViewWhoseAnswersAreStoredAsMid) {
  const std::int64_t rater = staff("rater.a");
  NewTest t = pairs_test({rater});
  t.views = {View::mid, View::front};
  auto made = tests().create(t, 0, kT0);
  ASSERT_TRUE(made.has_value()) << made.error().message;
  EXPECT_EQ(made->views, (std::vector<View>{View::mid, View::front}));
  EXPECT_EQ(tests().test(made->id)->views, made->views) << "read back from the store";
  const std::vector<ScheduledTrial> seq = trial_sequence(*made, made->raters[0].seed);
  const auto mid = std::ranges::find_if(seq, [](const ScheduledTrial& s) { return s.condition.view == View::mid; });
  ASSERT_NE(mid, seq.end());
  const int trial = static_cast<int>(mid - seq.begin());
  const Item& item = made->items[static_cast<std::size_t>(mid->item)];
  auto answer = tests().answer(*made, rater, {trial, item.a, std::nullopt, 900, View::mid}, kT0 + 5);
  ASSERT_TRUE(answer.has_value()) << answer.error().message;
  EXPECT_EQ(answer->condition.view, View::mid);
  auto stored = tests().answers(made->id);
  ASSERT_TRUE(stored.has_value() && stored->size() == 1u);
  EXPECT_EQ(stored->front().condition.view, View::mid) << "the store's CHECK takes mid (schema/008)";
  EXPECT_EQ(to_string(View::mid), "mid");
  EXPECT_EQ(parse_view("mid"), View::mid);
}

TEST_F(PerceptionStoreTest, AnswersAreImmutableCheckedAgainstTheTrialAndResumeAtTheFirstGap) {
  const std::int64_t a = staff("rater.a"), b = staff("rater.b"), outsider = staff("rater.c");
  auto made = tests().create(pairs_test({a, b}), 0, kT0);
  ASSERT_TRUE(made.has_value()) << made.error().message;
  const std::vector<ScheduledTrial> seq = trial_sequence(*made, made->rater(a)->seed);
  const auto pair = [&](int trial) { return made->items[static_cast<std::size_t>(seq[static_cast<std::size_t>(trial)].item)]; };
  const auto played_first = [&](int trial) {
    const Item& item = pair(trial);
    return seq[static_cast<std::size_t>(trial)].swapped ? item.b : item.a;
  };
  const auto played_second = [&](int trial) {
    const Item& item = pair(trial);
    return seq[static_cast<std::size_t>(trial)].swapped ? item.a : item.b;
  };

  auto progress = tests().progress(*made, a);
  ASSERT_TRUE(progress.has_value());
  EXPECT_EQ(progress->answered, 0);
  EXPECT_EQ(progress->total, 6);
  ASSERT_TRUE(progress->next);
  EXPECT_EQ(progress->next->index, 0);

  // Trial 1 before trial 0: allowed; next is still 0. A right and a wrong answer; correct is the server's.
  auto right = tests().answer(*made, a, {1, played_first(1), std::nullopt, 1500, seq[1].condition.view}, kT0 + 5);
  ASSERT_TRUE(right.has_value()) << right.error().message;
  EXPECT_TRUE(right->correct);
  EXPECT_EQ(right->shown_first, played_first(1));
  EXPECT_EQ(right->item_id, pair(1).id);
  EXPECT_EQ(right->answered_s, kT0 + 5);
  EXPECT_EQ(tests().progress(*made, a)->next->index, 0);
  auto wrong = tests().answer(*made, a, {0, played_second(0), std::nullopt, 800, std::nullopt}, kT0 + 9);
  ASSERT_TRUE(wrong.has_value()) << wrong.error().message;
  EXPECT_FALSE(wrong->correct);
  EXPECT_EQ(wrong->first, played_second(0));
  EXPECT_EQ(tests().progress(*made, a)->next->index, 2) << "the first unanswered trial";
  EXPECT_EQ(tests().progress(*made, a)->answered, 2);
  EXPECT_EQ(tests().progress(*made, b)->answered, 0) << "b's sequence is b's own";

  // A second answer is a conflict; the first stays as it was.
  auto twice = tests().answer(*made, a, {0, played_first(0), std::nullopt, 100, std::nullopt}, kT0 + 20);
  ASSERT_FALSE(twice.has_value());
  EXPECT_EQ(twice.error().kind, PerceptionError::Kind::conflict);
  // Refusals name the field.
  const auto refused = [&](std::int64_t rater, const NewAnswer& n, PerceptionError::Kind kind, std::string names) {
    auto r = tests().answer(*made, rater, n, kT0);
    ASSERT_FALSE(r.has_value()) << names;
    EXPECT_EQ(r.error().kind, kind) << r.error().message;
    EXPECT_NE(r.error().message.find(names), std::string::npos) << r.error().message;
  };
  refused(outsider, {2, played_first(2), std::nullopt, 100, std::nullopt}, PerceptionError::Kind::not_found, "not a rater");
  refused(a, {6, played_first(2), std::nullopt, 100, std::nullopt}, PerceptionError::Kind::bad_input, "trial: 6 is not 0-5");
  refused(a, {-1, played_first(2), std::nullopt, 100, std::nullopt}, PerceptionError::Kind::bad_input, "trial:");
  refused(a, {2, "ma1", std::nullopt, 100, std::nullopt}, PerceptionError::Kind::bad_input, "first: 'ma1' is neither");
  refused(a, {2, std::nullopt, std::nullopt, 100, std::nullopt}, PerceptionError::Kind::bad_input, "first:");
  refused(a, {2, played_first(2), 3, 100, std::nullopt}, PerceptionError::Kind::bad_input, "score:");
  refused(a, {2, played_first(2), std::nullopt, -1, std::nullopt}, PerceptionError::Kind::bad_input, "response_ms:");
  refused(a, {2, played_first(2), std::nullopt, 3'600'001, std::nullopt}, PerceptionError::Kind::bad_input, "response_ms:");
  const View other = seq[2].condition.view == View::front ? View::side : View::front;
  refused(a, {2, played_first(2), std::nullopt, 100, other}, PerceptionError::Kind::bad_input, "view:");
  EXPECT_EQ(count("SELECT count(*) FROM perception_answers"), 2);

  // A spelling the front end reads names the same text.
  const std::vector<ScheduledTrial> bseq = trial_sequence(*made, made->rater(b)->seed);
  const Item& bitem = made->items[static_cast<std::size_t>(bseq[0].item)];
  const std::string bfirst = bseq[0].swapped ? bitem.b : bitem.a;
  ASSERT_TRUE(bfirst.ends_with("i1")) << bfirst;
  const std::string marked = bfirst.substr(0, bfirst.size() - 2) + "ī";  // "zhi1" as "zhī"
  auto spelled = tests().answer(*made, b, {0, marked, std::nullopt, 10, std::nullopt}, kT0);
  ASSERT_TRUE(spelled.has_value()) << spelled.error().message;
  EXPECT_EQ(spelled->first, bfirst);
  EXPECT_TRUE(spelled->correct);

  // Stored answers cannot be changed, even by SQL.
  EXPECT_FALSE(db().exec("UPDATE perception_answers SET correct = 1 - correct").has_value());
  auto stored = tests().answers(made->id);
  ASSERT_TRUE(stored.has_value());
  ASSERT_EQ(stored->size(), 3u);
  EXPECT_EQ((*stored)[0].trial, 0) << "by rater, then trial";
  EXPECT_FALSE((*stored)[0].correct);
  EXPECT_EQ((*stored)[0].response_ms, 800);
  EXPECT_EQ((*stored)[2].rater_id, b);

  // Answering every trial finishes the sequence.
  for (int i = 2; i < 6; ++i) ASSERT_TRUE(tests().answer(*made, a, {i, played_first(i), std::nullopt, 100, std::nullopt}, kT0).has_value());
  auto done = tests().progress(*made, a);
  EXPECT_EQ(done->answered, 6);
  EXPECT_FALSE(done->next.has_value());
}

TEST_F(PerceptionStoreTest, RatingAnswersTakeAScoreOneToFive) {
  const std::int64_t a = staff("rater.a");
  auto made = tests().create(rating_test({a}, "default"), 0, kT0);
  ASSERT_TRUE(made.has_value()) << made.error().message;
  for (int bad : {0, 6}) {
    auto r = tests().answer(*made, a, {0, std::nullopt, bad, 100, std::nullopt}, kT0);
    ASSERT_FALSE(r.has_value());
    EXPECT_NE(r.error().message.find("score: " + std::to_string(bad) + " is not 1-5"), std::string::npos);
  }
  EXPECT_NE(tests().answer(*made, a, {0, "zhi1", 3, 100, std::nullopt}, kT0).error().message.find("first:"), std::string::npos);
  EXPECT_NE(tests().answer(*made, a, {0, std::nullopt, std::nullopt, 100, std::nullopt}, kT0).error().message.find("score:"),
            std::string::npos);
  auto ok = tests().answer(*made, a, {0, std::nullopt, 4, 100, std::nullopt}, kT0);
  ASSERT_TRUE(ok.has_value()) << ok.error().message;
  EXPECT_EQ(ok->score, 4);
  EXPECT_EQ(count("SELECT count(*) FROM perception_answers WHERE first IS NULL AND correct IS NULL AND score = 4"), 1);
}

TEST_F(PerceptionStoreTest, DeletingATestDeletesItsAnswersAndARatersUserCannotBeDeleted) {
  const std::int64_t a = staff("rater.a");
  auto made = tests().create(pairs_test({a}), 0, kT0);
  ASSERT_TRUE(made.has_value()) << made.error().message;
  const std::vector<ScheduledTrial> seq = trial_sequence(*made, made->raters[0].seed);
  ASSERT_TRUE(tests().answer(*made, a, {0, made->items[static_cast<std::size_t>(seq[0].item)].a, std::nullopt, 5, std::nullopt}, kT0));
  // The rater's answers are not lost by deleting the user: the store refuses (RESTRICT).
  EXPECT_FALSE(db().exec("DELETE FROM users WHERE id = " + std::to_string(a)).has_value());
  EXPECT_EQ(count("SELECT count(*) FROM perception_answers"), 1);
  // A second test with the same rater stays when the first goes.
  auto kept = tests().create(pairs_test({a}), 0, kT0);
  ASSERT_TRUE(kept.has_value());
  ASSERT_TRUE(tests().remove(made->id).has_value());
  EXPECT_EQ(tests().remove(made->id).error().kind, PerceptionError::Kind::not_found);
  EXPECT_EQ(tests().test(made->id).error().kind, PerceptionError::Kind::not_found);
  EXPECT_EQ(count("SELECT count(*) FROM perception_answers"), 0);
  EXPECT_EQ(count("SELECT count(*) FROM perception_items"), 3);
  EXPECT_EQ(count("SELECT count(*) FROM perception_raters"), 1);
  EXPECT_EQ(tests().list()->size(), 1u);
}

TEST_F(PerceptionStoreTest, TheSchemaRefusesWhatTheCodeNeverWrites) {
  const std::int64_t a = staff("rater.a");
  const std::int64_t kid = child("child-3");
  auto made = tests().create(pairs_test({a}), 0, kT0);
  ASSERT_TRUE(made.has_value());
  const std::string id = std::to_string(made->id);
  EXPECT_FALSE(db().exec("INSERT INTO perception_raters (test_id, user_id, seed) VALUES (" + id + ", " + std::to_string(kid) + ", 1)"))
      << "a child is never a rater";
  EXPECT_FALSE(db().exec("INSERT INTO perception_items (test_id, position, a, reference) VALUES (" + id + ", 5, 'ma1', 'audio')"))
      << "a rating item in a discrimination test";
  EXPECT_FALSE(db().exec("INSERT INTO perception_items (test_id, position, a, b) VALUES (" + id + ", 6, 'ma1', 'ma1')")) << "a = b";
  const std::string item = std::to_string(made->items[0].id);
  const std::string row =
      "INSERT INTO perception_answers (test_id, rater_id, trial, item_id, repetition, view, model, shown_first, first,"
      " correct, score, response_ms, answered_s) VALUES (" +
      id + ", " + std::to_string(a) + ", 0, " + item + ", 0, 'front', 'cm', ";
  EXPECT_FALSE(db().exec(row + "'zhi1', 'zhi1', 0, NULL, 1, 1)")) << "correct must say whether first is what played first";
  EXPECT_FALSE(db().exec(row + "'zhi1', 'zhi1', 1, 3, 1, 1)")) << "a pair's answer has no score";
  EXPECT_FALSE(
      db().exec("INSERT INTO perception_answers (test_id, rater_id, trial, item_id, repetition, view, model, score, response_ms,"
                " answered_s) VALUES (" +
                id + ", " + std::to_string(staff("rater.b")) + ", 0, " + item + ", 0, 'front', 'cm', 3, 1, 1)"))
      << "only a rater of the test answers";
  auto other = tests().create(pairs_test({a}), 0, kT0);
  ASSERT_TRUE(other.has_value());
  const std::string other_item = std::to_string(other->items[0].id);
  EXPECT_FALSE(
      db().exec("INSERT INTO perception_answers (test_id, rater_id, trial, item_id, repetition, view, model, shown_first, first,"
                " correct, response_ms, answered_s) VALUES (" +
                id + ", " + std::to_string(a) + ", 0, " + other_item + ", 0, 'front', 'cm', 'zhi1', 'zi1', 0, 1, 1)"))
      << "an answer names an item of its own test";
  EXPECT_TRUE(db().exec(row + "'zhi1', 'zi1', 0, NULL, 1, 1)")) << "the control: a well-formed row is taken";
}

}  // namespace
}  // namespace fayin::perception
