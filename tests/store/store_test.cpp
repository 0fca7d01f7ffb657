// The store: migrations are applied once and recorded, the default speaker is seeded once and read back
// exactly, connections are configured as DESIGN.md §5 says, and failures lose nothing already stored.
#include <gtest/gtest.h>

#include <cstdio>

#include <sys/wait.h>
#include <unistd.h>

#include <sqlite3.h>
#include <filesystem>
#include <stdexcept>

#include "store/default_speaker.hpp"
#include "store/migrations.hpp"
#include "store/speakers.hpp"
#include "support/temp_dir.hpp"
#include "text/phoneme.hpp"

namespace fayin::store {
namespace {

class StoreTest : public ::fayin::testing::TempDirTest {
 protected:
  std::filesystem::path path() const { return dir_ / "fayin.db"; }
};

std::int64_t scalar(Database& db, const char* sql) {
  auto stmt = db.prepare(sql);
  EXPECT_TRUE(stmt.has_value());
  EXPECT_TRUE(*stmt->step());
  return stmt->integer(0);
}

std::string scalar_text(Database& db, const char* sql) {
  auto stmt = db.prepare(sql);
  EXPECT_TRUE(*stmt->step());
  return stmt->text(0);
}

TEST_F(StoreTest, NewStoreIsMigratedAndSeededWithTheEstimatedDefaultSpeaker) {
  auto db = open_store(path());
  ASSERT_TRUE(db.has_value()) << db.error().message;
  EXPECT_TRUE(std::filesystem::exists(path()));
  // The newest migration's number: the numbers may have gaps (012 was written before 011).
  EXPECT_EQ(*schema_version(*db), std::stoi(std::string(schema_migrations().back().name.substr(0, 3))));
  EXPECT_EQ(scalar(*db, "SELECT count(*) FROM sensors"), 10);
  EXPECT_EQ(scalar(*db, "SELECT count(*) FROM sensors WHERE label = 'T1' AND role = 'tongue_tip'"), 1);
  EXPECT_EQ(scalar(*db, "SELECT count(*) FROM phonemes"), static_cast<std::int64_t>(text::phoneme_inventory().size()));
  EXPECT_EQ(scalar_text(*db, "SELECT provenance FROM speakers WHERE id = 'default'"), "estimate");
  EXPECT_EQ(scalar(*db, "SELECT count(*) FROM phoneme_targets WHERE speaker_id = 'default'"), 34 * 7);
  EXPECT_EQ(scalar(*db, "SELECT count(*) FROM phoneme_targets WHERE provenance != 'estimate'"), 0);
}

TEST_F(StoreTest, ReopeningIsIdempotent) {
  { ASSERT_TRUE(open_store(path()).has_value()); }
  auto db = open_store(path());
  ASSERT_TRUE(db.has_value());
  EXPECT_EQ(scalar(*db, "SELECT count(*) FROM schema_migrations"), static_cast<std::int64_t>(schema_migrations().size()));
  EXPECT_EQ(scalar(*db, "SELECT count(*) FROM speakers"), 1);
  EXPECT_EQ(scalar(*db, "SELECT count(*) FROM phoneme_targets"), 34 * 7);
}

TEST_F(StoreTest, ConnectionUsesWalFullSyncAndForeignKeys) {
  auto db = open_store(path());
  ASSERT_TRUE(db.has_value());
  EXPECT_EQ(scalar_text(*db, "PRAGMA journal_mode"), "wal");
  EXPECT_EQ(scalar(*db, "PRAGMA synchronous"), 2);  // FULL
  EXPECT_EQ(scalar(*db, "PRAGMA foreign_keys"), 1);
  EXPECT_EQ(scalar(*db, "PRAGMA busy_timeout"), kBusyTimeout_ms);
  auto bad = db->exec("INSERT INTO rest_positions VALUES ('nobody', 'tongue_tip', 0, 0, 0)");
  EXPECT_FALSE(bad.has_value()) << "a row for an unknown speaker must be refused";
}

TEST_F(StoreTest, DefaultSpeakerRoundTripsExactly) {
  auto db = open_store(path());
  ASSERT_TRUE(db.has_value());
  auto loaded = load_speaker(*db, kDefaultSpeakerId);
  ASSERT_TRUE(loaded.has_value()) << loaded.error().message;
  const synth::Speaker expected = *default_speaker();
  EXPECT_EQ(loaded->provenance, synth::Provenance::estimate);
  EXPECT_EQ(loaded->rest_mm, expected.rest_mm);
  ASSERT_EQ(loaded->targets.size(), expected.targets.size());
  for (const auto& [id, t] : expected.targets) {
    const synth::PhonemeTarget& got = loaded->targets.at(id);
    EXPECT_EQ(got.displacement_mm, t.displacement_mm) << id;
    EXPECT_EQ(got.dominance, t.dominance) << id;
  }
  EXPECT_NE(loaded->sources.find("engineering estimates"), std::string::npos);
  auto listed = list_speakers(*db);
  ASSERT_TRUE(listed.has_value());
  ASSERT_EQ(listed->size(), 1u);
  EXPECT_EQ((*listed)[0].phoneme_count, 34);
}

// A recorded speaker's key fractions (where new text's key times fall) are stored and read back; the default
// speaker's are the midpoint.
TEST_F(StoreTest, KeyFractionsRoundTrip) {
  auto db = open_store(path());
  ASSERT_TRUE(db.has_value());
  synth::Speaker s = *default_speaker();
  s.id = "lab";
  s.name = "lab";
  s.targets["zh"].key_fraction = 0.3;
  s.targets["a"].key_fraction = 0.72;
  ASSERT_TRUE(save_speaker(*db, s).has_value());
  auto loaded = load_speaker(*db, "lab");
  ASSERT_TRUE(loaded.has_value()) << loaded.error().message;
  EXPECT_EQ(loaded->targets.at("zh").key_fraction, 0.3);
  EXPECT_EQ(loaded->targets.at("a").key_fraction, 0.72);
  EXPECT_EQ(loaded->targets.at("i").key_fraction, 0.5);
  s.targets["i"].key_fraction = 1.5;
  s.id = "lab2";
  EXPECT_FALSE(save_speaker(*db, s).has_value()) << "the schema keeps a fraction within [0, 1]";
}

TEST_F(StoreTest, UnknownSpeakerIsAnErrorNamingIt) {
  auto db = open_store(path());
  auto missing = load_speaker(*db, "clinic-7");
  ASSERT_FALSE(missing.has_value());
  EXPECT_EQ(missing.error().message, "speaker 'clinic-7' not found");
}

TEST_F(StoreTest, FailedSaveLosesNothingAlreadyStored) {
  auto db = open_store(path());
  synth::Speaker broken = *default_speaker();
  broken.targets["zh"].dominance(0) = 0.0;  // violates the schema's CHECK (dominance > 0)
  auto saved = save_speaker(*db, broken);
  ASSERT_FALSE(saved.has_value());
  EXPECT_NE(saved.error().message.find("phoneme zh"), std::string::npos) << saved.error().message;
  EXPECT_EQ(scalar(*db, "SELECT count(*) FROM phoneme_targets WHERE speaker_id = 'default'"), 34 * 7);
}

TEST_F(StoreTest, FailingMigrationRollsBackAndNewerSchemaIsRefused) {
  auto db = Database::open(path());
  ASSERT_TRUE(db.has_value());
  const EmbeddedFile bad[] = {{"001_ok.sql", "CREATE TABLE a (x INTEGER);"},
                              {"002_bad.sql", "CREATE TABLE b (x INTEGER); INSERT INTO nowhere VALUES (1);"}};
  auto applied = migrate(*db, bad);
  ASSERT_FALSE(applied.has_value());
  EXPECT_NE(applied.error().message.find("002_bad.sql"), std::string::npos);
  EXPECT_EQ(*schema_version(*db), 1);
  EXPECT_EQ(scalar(*db, "SELECT count(*) FROM sqlite_master WHERE name = 'b'"), 0);

  // A binary that knows no migration meets a database at version 1.
  auto refused = migrate(*db, std::span<const EmbeddedFile>{});
  ASSERT_FALSE(refused.has_value());
  EXPECT_NE(refused.error().message.find("newer"), std::string::npos);
}

TEST_F(StoreTest, TheMidViewMigrationKeepsEveryAnswerAndItsKeys) {
  auto db = Database::open(path());
  ASSERT_TRUE(db.has_value());
  const std::span<const EmbeddedFile> all = schema_migrations();
  ASSERT_EQ(all[7].name, std::string_view("008_perception_mid_view.sql"));
  ASSERT_TRUE(migrate(*db, all.first(7)).has_value());
  // A store of version 7 with one answer of a front-view trial.
  ASSERT_TRUE(db->exec("INSERT INTO users (id, name, role, password_hash, created_s) VALUES (5, 'rater.a', 'rater', "
                       "'0123456789abcdef0123', 1);"
                       "INSERT INTO perception_tests (id, name, kind, created_by, created_s, speaker_id, speed, repetitions,"
                       " views, models) VALUES (3, 't', 'discrimination', 5, 1, 'default', 0.5, 1, '[\"front\"]', '[\"cm\"]');"
                       "INSERT INTO perception_items (id, test_id, position, a, b) VALUES (11, 3, 0, 'zi1', 'zhi1');"
                       "INSERT INTO perception_raters (test_id, user_id, seed) VALUES (3, 5, 7);"
                       "INSERT INTO perception_answers (id, test_id, rater_id, trial, item_id, repetition, view, model,"
                       " shown_first, first, correct, response_ms, answered_s)"
                       " VALUES (21, 3, 5, 0, 11, 0, 'front', 'cm', 'zi1', 'zi1', 1, 800, 2);")
                  .has_value());
  EXPECT_FALSE(db->exec("INSERT INTO perception_answers (test_id, rater_id, trial, item_id, repetition, view, model,"
                        " shown_first, first, correct, response_ms, answered_s)"
                        " VALUES (3, 5, 1, 11, 0, 'mid', 'cm', 'zi1', 'zi1', 1, 800, 2);")
                   .has_value())
      << "version 7 refuses the mid view";
  auto applied = migrate(*db, all);
  ASSERT_TRUE(applied.has_value()) << applied.error().message;
  EXPECT_EQ(*applied, static_cast<int>(all.size()) - 7);
  EXPECT_EQ(scalar(*db, "SELECT count(*) FROM perception_answers WHERE id = 21 AND view = 'front' AND item_id = 11"), 1);
  EXPECT_TRUE(db->exec("INSERT INTO perception_answers (test_id, rater_id, trial, item_id, repetition, view, model,"
                       " shown_first, first, correct, response_ms, answered_s)"
                       " VALUES (3, 5, 1, 11, 0, 'mid', 'cm', 'zi1', 'zhi1', 0, 800, 2);")
                  .has_value());
  EXPECT_GT(scalar(*db, "SELECT max(id) FROM perception_answers"), 21) << "ids go on after the copied ones";
  // The keys, the index and the no-update trigger came back with the table.
  EXPECT_FALSE(db->exec("UPDATE perception_answers SET score = 3 WHERE id = 21;").has_value());
  EXPECT_FALSE(db->exec("INSERT INTO perception_answers (test_id, rater_id, trial, item_id, repetition, view, model,"
                        " shown_first, first, correct, response_ms, answered_s)"
                        " VALUES (3, 5, 2, 99, 0, 'mid', 'cm', 'zi1', 'zi1', 1, 800, 2);")
                   .has_value())
      << "an item of no test";
  EXPECT_EQ(scalar(*db, "SELECT count(*) FROM sqlite_master WHERE name = 'perception_answers_by_item'"), 1);
  EXPECT_EQ(scalar(*db, "DELETE FROM perception_tests WHERE id = 3 RETURNING 0"), 0);
  EXPECT_EQ(scalar(*db, "SELECT count(*) FROM perception_answers"), 0) << "deleting the test cascades to its answers";
}

TEST_F(StoreTest, ConcurrentFirstOpensMigrateOnce) {
  // Several processes starting on a new store at once: each must see it migrated exactly once.
  std::vector<pid_t> children;
  for (int i = 0; i < 6; ++i) {
    const pid_t pid = ::fork();
    if (pid == 0) {
      auto opened = open_store(path());
      if (!opened) std::fprintf(stderr, "child %d: %s\n", i, opened.error().message.c_str());
      ::_exit(opened ? 0 : 1);
    }
    children.push_back(pid);
  }
  for (pid_t pid : children) {
    int status = 0;
    ::waitpid(pid, &status, 0);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  }
  auto db = open_store(path());
  ASSERT_TRUE(db.has_value());
  EXPECT_EQ(scalar(*db, "SELECT count(*) FROM schema_migrations"), static_cast<std::int64_t>(schema_migrations().size()));
}

TEST_F(StoreTest, DamagedSensorRowsAreAnErrorNotACrash) {
  {
    auto db = open_store(path());
    ASSERT_TRUE(db->exec("UPDATE sensors SET ordinal = 40 WHERE role = 'upper_lip'").has_value());
  }
  auto db = Database::open(path());
  auto loaded = load_speaker(*db, kDefaultSpeakerId);
  ASSERT_FALSE(loaded.has_value());
  EXPECT_NE(loaded.error().message.find("sensor ordinal 40"), std::string::npos) << loaded.error().message;

  ASSERT_TRUE(db->exec("UPDATE sensors SET ordinal = 3 WHERE role = 'upper_lip';"
                       "DELETE FROM rest_positions WHERE sensor = 'tongue_tip'")
                  .has_value());
  auto incomplete = load_speaker(*db, kDefaultSpeakerId);
  ASSERT_FALSE(incomplete.has_value());
  EXPECT_NE(incomplete.error().message.find("rest positions incomplete"), std::string::npos);
}

TEST_F(StoreTest, ChangedEmbeddedEstimateReplacesTheStoredDefaultSpeaker) {
  {
    auto db = open_store(path());
    ASSERT_TRUE(db->exec("UPDATE phoneme_targets SET dz_mm = 99 WHERE phoneme = 'zh' AND sensor = 'tongue_tip'").has_value());
  }
  auto db = open_store(path());
  auto loaded = load_speaker(*db, kDefaultSpeakerId);
  ASSERT_TRUE(loaded.has_value());
  EXPECT_EQ(loaded->targets.at("zh").displacement_mm, default_speaker()->targets.at("zh").displacement_mm);
}

// A transaction inside another is a savepoint of it: its rollback undoes only its part, an outer rollback
// undoes everything, and a throw rolls back as far as it goes.
TEST_F(StoreTest, NestedTransactionsAreSavepointsOfTheOuterOne) {
  auto db = Database::open(path());
  ASSERT_TRUE(db) << db.error().message;
  ASSERT_TRUE(db->exec("CREATE TABLE t(v INTEGER)"));
  const auto insert = [&](int v) { return db->exec("INSERT INTO t VALUES (" + std::to_string(v) + ")"); };
  const auto refuse = [] { return std::expected<void, StoreError>(std::unexpected(StoreError{"refused"})); };

  auto kept = db->transaction([&]() -> std::expected<void, StoreError> {
    if (auto ok = insert(1); !ok) return ok;
    EXPECT_FALSE(db->transaction([&]() -> std::expected<void, StoreError> {
      if (auto ok = insert(2); !ok) return ok;
      return refuse();
    }));
    return db->transaction([&] { return insert(3); });
  });
  ASSERT_TRUE(kept) << kept.error().message;
  EXPECT_EQ(scalar(*db, "SELECT group_concat(v) = '1,3' FROM t"), 1) << "the refused inner part alone was undone";

  EXPECT_FALSE(db->transaction([&]() -> std::expected<void, StoreError> {
    EXPECT_TRUE(db->transaction([&] { return insert(4); }));
    return refuse();
  }));
  EXPECT_EQ(scalar(*db, "SELECT count(*) FROM t"), 2) << "an inner part that succeeded goes with the outer rollback";

  EXPECT_THROW((void)db->transaction([&]() -> std::expected<void, StoreError> {
    if (auto ok = insert(5); !ok) return ok;
    return db->transaction([&]() -> std::expected<void, StoreError> {
      (void)insert(6);
      throw std::runtime_error("thrown inside");
    });
  }),
               std::runtime_error);
  EXPECT_EQ(scalar(*db, "SELECT count(*) FROM t"), 2);
  EXPECT_EQ(sqlite3_get_autocommit(db->handle()), 1) << "no transaction is left open";
  EXPECT_TRUE(db->transaction([&] { return insert(7); })) << "and the next one is an outer transaction again";
  EXPECT_EQ(scalar(*db, "SELECT count(*) FROM t"), 3);
}

TEST_F(StoreTest, UnwritablePathIsAnErrorNamingIt) {
  auto db = open_store(dir_ / "missing-dir" / "x.db");
  ASSERT_FALSE(db.has_value());
  EXPECT_NE(db.error().message.find("missing-dir"), std::string::npos) << db.error().message;
}

}  // namespace
}  // namespace fayin::store
