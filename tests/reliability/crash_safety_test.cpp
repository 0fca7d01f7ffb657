// Crash safety (issue 9, docs/reliability.md): a real `fayin serve` is writing therapy records from two
// clients as fast as it answers them (error records with their audio, and a child's plays) when it gets SIGKILL
// at a random moment; a new server on the same store must then hold every write it acknowledged, unchanged, and
// the store must pass SQLite's integrity and foreign key checks. Every fifth round the kill falls while a child
// with large recordings is being erased (one transaction that deletes and, with secure_delete, overwrites
// megabytes, then a WAL checkpoint): afterwards the child is there with all of its records or gone with all of
// them, and gone if the erase was acknowledged. Every record in the store, answered or not, has its audit entry
// (a change and its entry are one transaction).
//
// A write that was sent but not answered may or may not have landed: both are fine, and counted. The kill comes
// after a delay drawn from a seeded generator; the seed is printed and FAYIN_CRASH_SEED repeats it.
// FAYIN_CRASH_ROUNDS sets the number of rounds (kDefaultRounds in CI).
//
// SIGKILL ends the process, not the machine: what the server had written reached the kernel's page cache and
// survives, so this tests what the server does (transactions, acknowledging only after COMMIT, recovery at start)
// and not the disk's flush (synchronous=FULL), which only a power cut would test.
#include <gtest/gtest.h>

#include <sqlite3.h>

#include <unistd.h>

#include <array>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "server/server_process.hpp"
#include "support/test_bytes.hpp"

namespace fayin::testing {
namespace {

using nlohmann::json;

constexpr int kDefaultRounds = 25;
constexpr int kEraseEvery = 5;  // every fifth round kills during an erase
constexpr int kMinKill_ms = 20, kMaxKill_ms = 400;
constexpr int kEraseKillWindow_ms = 300;             // the kill falls 0-300 ms after the erase was sent
constexpr int kEraseRecords = 12;                    // the erased child's records, each with audio of
constexpr std::size_t kEraseAudioSamples = 200'000;  // 400 kB (16-bit mono): 4.8 MB erased
constexpr int kAudioEvery = 4;                       // every fourth error record gets audio of
constexpr std::size_t kAudioSamples = 4'000;         // 8 kB

int env_int(const char* name, int fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::atoi(v) : fallback;
}

json body_of(const HttpResult& r) { return json::parse(r.body, nullptr, false); }

// A request that must succeed (setup, not under the kill): its JSON body, or a test failure naming what failed.
json must(const ServerProcess& s, const std::string& method, const std::string& target, const std::string& body, const std::string& cookie,
          int status, const std::string& content_type = "application/json") {
  const HttpResult r = http_request(s.port(), method, target, body, content_type, session_headers(cookie));
  if (r.status != status) {
    ADD_FAILURE() << method << " " << target << ": " << r.status << " (expected " << status << ") " << r.body.substr(0, 300);
    return json();
  }
  return body_of(r);
}

// What the server acknowledged: a 2xx with the object's id. Written by the client threads, read after the kill.
struct Acknowledged {
  std::mutex mutex;
  std::map<std::int64_t, json> records;   // id -> the record as last acknowledged (POST, then PUT audio)
  std::set<std::int64_t> audio_in_doubt;  // records whose audio PUT got no answer: with or without audio is fine
  std::map<std::int64_t, json> plays;     // id -> the play
};

// What the client threads counted in one round.
struct RoundCounts {
  std::atomic<int> records_acked{0}, audio_acked{0}, plays_acked{0};
  std::atomic<int> records_unanswered{0}, audio_unanswered{0}, plays_unanswered{0};
  std::atomic<int> refused{0};  // a non-2xx answer to a valid write: a defect
  std::string first_refusal;
  std::mutex refusal_mutex;
  void refuse(const std::string& what) {
    std::lock_guard lock(refusal_mutex);
    if (refused.fetch_add(1) == 0) first_refusal = what;
  }
};

constexpr std::array<std::pair<const char*, const char*>, 6> kAttempts = {
    {{"zhi1", "zi1"}, {"chi1", "ci1"}, {"shi4", "si4"}, {"ri4", "li4"}, {"ma1", "ma1"}, {"lao3 shi1", "lao3 si1"}}};

// Error records for child as fast as the server answers, audio on every kAudioEvery-th, until the server is gone
// (a request that gets no answer ends the loop).
void write_records(unsigned short port, const std::string& cookie, std::int64_t child, int round, Acknowledged& acked,
                   RoundCounts& counts) {
  const Headers headers = session_headers(cookie);
  const std::string base = "/api/v1/children/" + std::to_string(child) + "/records";
  const std::string audio = pcm16_wav(kAudioSamples);
  for (int i = 0;; ++i) {
    const auto& [target, produced] = kAttempts[static_cast<std::size_t>(i) % kAttempts.size()];
    const json body = {{"target", target},
                       {"produced", produced},
                       {"date", "2024-03-04"},
                       {"note", "round " + std::to_string(round) + " attempt " + std::to_string(i)}};
    HttpResult r;
    try {
      r = http_request(port, "POST", base, body.dump(), "application/json", headers);
    } catch (const std::exception&) {
      counts.records_unanswered.fetch_add(1);
      return;
    }
    if (r.status != 201) return counts.refuse("POST " + base + ": " + std::to_string(r.status) + " " + r.body.substr(0, 200));
    const json record = body_of(r)["record"];
    const std::int64_t id = record["id"].get<std::int64_t>();
    {
      std::lock_guard lock(acked.mutex);
      acked.records[id] = record;
    }
    counts.records_acked.fetch_add(1);
    if (i % kAudioEvery != kAudioEvery - 1) continue;
    const std::string target_audio = base + "/" + std::to_string(id) + "/audio";
    try {
      r = http_request(port, "PUT", target_audio, audio, "audio/wav", headers);
    } catch (const std::exception&) {
      std::lock_guard lock(acked.mutex);
      acked.audio_in_doubt.insert(id);
      counts.audio_unanswered.fetch_add(1);
      return;
    }
    if (r.status != 200) return counts.refuse("PUT " + target_audio + ": " + std::to_string(r.status) + " " + r.body.substr(0, 200));
    std::lock_guard lock(acked.mutex);
    acked.records[id] = body_of(r)["record"];
    counts.audio_acked.fetch_add(1);
  }
}

// The child's player logging plays of its assignment's two items, as fast as the server answers.
void write_plays(unsigned short port, const std::string& child_cookie, std::int64_t assignment, Acknowledged& acked, RoundCounts& counts) {
  const Headers headers = session_headers(child_cookie);
  const std::string target = "/api/v1/me/assignments/" + std::to_string(assignment) + "/plays";
  for (int i = 0;; ++i) {
    HttpResult r;
    try {
      r = http_request(port, "POST", target, json{{"event", "play"}, {"item", i % 2}}.dump(), "application/json", headers);
    } catch (const std::exception&) {
      counts.plays_unanswered.fetch_add(1);
      return;
    }
    if (r.status != 201) return counts.refuse("POST " + target + ": " + std::to_string(r.status) + " " + r.body.substr(0, 200));
    const json play = body_of(r)["play"];
    std::lock_guard lock(acked.mutex);
    acked.plays[play["id"].get<std::int64_t>()] = play;
    counts.plays_acked.fetch_add(1);
  }
}

// The store opened read-only beside the running server (WAL lets it), for what the API does not show.
class ReadOnlyStore {
 public:
  explicit ReadOnlyStore(const std::filesystem::path& path) {
    if (sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK)
      ADD_FAILURE() << path << ": cannot open read-only: " << sqlite3_errmsg(db_);
    sqlite3_busy_timeout(db_, 5000);
  }
  ~ReadOnlyStore() { sqlite3_close_v2(db_); }
  ReadOnlyStore(const ReadOnlyStore&) = delete;
  ReadOnlyStore& operator=(const ReadOnlyStore&) = delete;

  // Every row of sql, each column as text (NULL as "").
  std::vector<std::vector<std::string>> rows(const std::string& sql) {
    std::vector<std::vector<std::string>> out;
    sqlite3_stmt* stmt = nullptr;
    if (sqlite3_prepare_v2(db_, sql.c_str(), -1, &stmt, nullptr) != SQLITE_OK) {
      ADD_FAILURE() << sql << ": " << sqlite3_errmsg(db_);
      return out;
    }
    int rc;
    while ((rc = sqlite3_step(stmt)) == SQLITE_ROW) {
      std::vector<std::string> row;
      for (int c = 0; c < sqlite3_column_count(stmt); ++c) {
        const auto* text = reinterpret_cast<const char*>(sqlite3_column_text(stmt, c));
        row.emplace_back(text ? text : "");
      }
      out.push_back(std::move(row));
    }
    if (rc != SQLITE_DONE) ADD_FAILURE() << sql << ": " << sqlite3_errmsg(db_);
    sqlite3_finalize(stmt);
    return out;
  }
  std::int64_t count(const std::string& sql) {
    const auto r = rows(sql);
    return r.empty() || r[0].empty() ? -1 : std::stoll(r[0][0]);
  }

 private:
  sqlite3* db_ = nullptr;
};

// A stored error record in the API's shape (api/records_routes.cpp record_json), from the store itself.
std::map<std::int64_t, json> stored_records(ReadOnlyStore& store) {
  std::map<std::int64_t, json> out;
  for (const auto& row : store.rows("SELECT e.id, e.child_id, e.target, e.produced, e.kinds, e.date, e.note, e.recorded_by, e.created_s, "
                                    "coalesce(a.bytes, 0), e.target_hanzi, e.produced_hanzi FROM error_records e"
                                    " LEFT JOIN record_audio a ON a.record_id = e.id")) {
    json kinds = json::array();
    std::stringstream ss(row[4]);
    for (std::string k; std::getline(ss, k, ',');) kinds.push_back(k);
    const std::int64_t audio = std::stoll(row[9]);
    out[std::stoll(row[0])] = {{"id", std::stoll(row[0])},
                               {"child_id", std::stoll(row[1])},
                               {"target", row[2]},
                               {"produced", row[3]},
                               {"target_hanzi", row[10]},
                               {"produced_hanzi", row[11]},
                               {"kinds", kinds},
                               {"date", row[5]},
                               {"note", row[6]},
                               {"recorded_by", std::stoll(row[7])},
                               {"created_s", std::stoll(row[8])},
                               {"has_audio", audio > 0},
                               {"audio_bytes", audio}};
  }
  return out;
}

// Equal, but for the audio fields when the audio's upload was not answered.
bool same_record(json stored, json acknowledged, bool audio_in_doubt) {
  if (audio_in_doubt)
    for (json* j : {&stored, &acknowledged}) {
      j->erase("has_audio");
      j->erase("audio_bytes");
    }
  return stored == acknowledged;
}

TEST(CrashSafetyTest, EveryAcknowledgedWriteSurvivesSigkillAndTheStoreStaysConsistent) {
  const int rounds = env_int("FAYIN_CRASH_ROUNDS", kDefaultRounds);
  const auto seed = static_cast<std::uint64_t>(std::getenv("FAYIN_CRASH_SEED") ? std::strtoull(std::getenv("FAYIN_CRASH_SEED"), nullptr, 10)
                                                                               : std::random_device{}());
  std::printf("crash safety: %d rounds, seed %llu (FAYIN_CRASH_SEED=%llu repeats the kill times)\n", rounds,
              static_cast<unsigned long long>(seed), static_cast<unsigned long long>(seed));
  std::mt19937_64 rng(seed);

  // The store outlives every server; each ServerProcess keeps only its log in a directory of its own.
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("fayin_crash_" + std::to_string(seed) + "_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const std::filesystem::path db = dir / "fayin.db";
  auto server = std::make_unique<ServerProcess>(std::vector<std::string>{}, db);
  ASSERT_TRUE(server->started()) << server->output();
  const std::string teacher = sign_in_staff(*server, "teacher", "crash.teacher");
  ASSERT_FALSE(teacher.empty());
  const json drill = must(*server, "POST", "/api/v1/drills",
                          R"({"name":"zh and z","items":[{"text":"zhi1","pair_with":"zi1"},{"text":"shi4"}]})", teacher, 201);
  ASSERT_TRUE(drill.contains("drill"));
  const std::int64_t drill_id = drill["drill"]["id"].get<std::int64_t>();
  const auto new_child = [&](const std::string& pseudonym) -> std::int64_t {
    const json made = must(*server, "POST", "/api/v1/children",
                           json{{"pseudonym", pseudonym},
                                {"birth_year", 2018},
                                {"hearing", "cochlear_implant"},
                                {"consent", {{"given_by", "parent"}, {"date", "2024-01-15"}}}}
                               .dump(),
                           teacher, 201);
    return made.contains("child") ? made["child"]["id"].get<std::int64_t>() : 0;
  };

  Acknowledged acked;
  std::int64_t total_records = 0, total_audio = 0, total_plays = 0, total_landed_unacked = 0, total_unanswered = 0;
  std::int64_t lost = 0, changed = 0, unaudited = 0, landed_unaudited = 0;
  int erases = 0, erases_acked = 0, erases_landed = 0;
  for (int round = 0; round < rounds; ++round) {
    const bool erase_round = round % kEraseEvery == kEraseEvery - 1;
    // This round's child: its records, and its assignment played on its device.
    const std::int64_t child = new_child("crash-" + std::to_string(round));
    ASSERT_NE(child, 0);
    const std::string base = "/api/v1/children/" + std::to_string(child);
    const json assignment =
        must(*server, "POST", base + "/assignments", json{{"drill_id", drill_id}, {"due_date", "2099-12-31"}}.dump(), teacher, 201);
    const json code = must(*server, "POST", base + "/codes", "", teacher, 201);
    ASSERT_TRUE(assignment.contains("assignment") && code.contains("code"));
    const HttpResult in = http_request(server->port(), "POST", "/api/v1/session/child", json{{"code", code["code"]}}.dump());
    ASSERT_EQ(in.status, 201) << in.body;
    const std::string child_cookie = in.header("Set-Cookie").substr(0, in.header("Set-Cookie").find(';'));
    const std::int64_t assignment_id = assignment["assignment"]["id"].get<std::int64_t>();

    // In an erase round, a child with kEraseRecords records and large audio, erased while the others write.
    std::int64_t doomed = 0;
    if (erase_round) {
      doomed = new_child("erase-" + std::to_string(round));
      ASSERT_NE(doomed, 0);
      const std::string big = pcm16_wav(kEraseAudioSamples);
      for (int i = 0; i < kEraseRecords; ++i) {
        const json r = must(*server, "POST", "/api/v1/children/" + std::to_string(doomed) + "/records",
                            R"({"target":"zhi1","produced":"zi1","date":"2024-03-04"})", teacher, 201);
        ASSERT_TRUE(r.contains("record"));
        must(*server, "PUT",
             "/api/v1/children/" + std::to_string(doomed) + "/records/" + std::to_string(r["record"]["id"].get<std::int64_t>()) + "/audio",
             big, teacher, 200, "audio/wav");
      }
    }

    RoundCounts counts;
    const unsigned short port = server->port();
    std::atomic<int> erase_status{0};  // 0: no answer
    std::vector<std::thread> clients;
    clients.emplace_back([&] { write_records(port, teacher, child, round, acked, counts); });
    clients.emplace_back([&] { write_plays(port, child_cookie, assignment_id, acked, counts); });
    if (erase_round)
      clients.emplace_back([&] {
        try {
          erase_status =
              http_request(port, "DELETE", "/api/v1/children/" + std::to_string(doomed), "", "application/json", session_headers(teacher))
                  .status;
        } catch (const std::exception&) {}
      });
    const int kill_ms = erase_round ? std::uniform_int_distribution<int>(0, kEraseKillWindow_ms)(rng)
                                    : std::uniform_int_distribution<int>(kMinKill_ms, kMaxKill_ms)(rng);
    std::this_thread::sleep_for(std::chrono::milliseconds(kill_ms));
    EXPECT_EQ(server->crash(), 128 + SIGKILL);
    for (std::thread& t : clients) t.join();
    EXPECT_EQ(counts.refused.load(), 0) << "round " << round << ": " << counts.first_refusal;

    const auto restart_t0 = std::chrono::steady_clock::now();
    server = std::make_unique<ServerProcess>(std::vector<std::string>{}, db);
    const auto restart_ms = std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() - restart_t0).count();
    ASSERT_TRUE(server->started()) << "round " << round << ": the server did not start again on the killed store: " << server->output();

    // Through the API: this round's child's records as the restarted server lists them.
    // Every page of the list, following `next` (docs/records.md, "Paging the records list").
    std::map<std::int64_t, json> listed_by_id;
    for (std::string before;;) {
      const json listed = must(*server, "GET", base + "/records?limit=200" + before, "", teacher, 200);
      ASSERT_TRUE(listed.contains("records") && listed.contains("more")) << listed.dump().substr(0, 300);
      for (const json& r : listed["records"]) listed_by_id[r["id"].get<std::int64_t>()] = r;
      if (!listed["more"].get<bool>()) break;
      before = "&before=" + listed["next"].get<std::string>();
    }
    int round_acked = 0, round_present = 0;
    {
      std::lock_guard lock(acked.mutex);
      for (const auto& [id, record] : acked.records) {
        if (record["child_id"].get<std::int64_t>() != child) continue;
        ++round_acked;
        const auto it = listed_by_id.find(id);
        if (it == listed_by_id.end()) continue;
        ++round_present;
        EXPECT_TRUE(same_record(it->second, record, acked.audio_in_doubt.contains(id)))
            << "round " << round << ": record " << id << " acknowledged as " << record.dump() << ", listed as " << it->second.dump();
      }
    }
    EXPECT_EQ(round_present, round_acked) << "round " << round << ": acknowledged records missing from the restarted server's list";
    const int landed_unacked = static_cast<int>(listed_by_id.size()) - round_acked;

    // In the store: integrity, foreign keys, and every write acknowledged in any round so far, with its audit entry.
    ReadOnlyStore store(db);
    const auto integrity = store.rows("PRAGMA integrity_check");
    EXPECT_TRUE(integrity.size() == 1 && integrity[0][0] == "ok")
        << "round " << round << ": integrity_check: " << (integrity.empty() ? "" : integrity[0][0]);
    const auto dangling = store.rows("PRAGMA foreign_key_check");
    EXPECT_TRUE(dangling.empty()) << "round " << round << ": foreign_key_check: " << dangling.size() << " rows, the first in "
                                  << (dangling.empty() ? "" : dangling[0][0]);
    const std::map<std::int64_t, json> stored = stored_records(store);
    std::set<std::int64_t> audited;
    for (const auto& row : store.rows("SELECT object_id FROM audit_log WHERE action = 'create' AND object_kind = 'record'"))
      audited.insert(std::stoll(row[0]));
    std::map<std::int64_t, json> stored_plays;
    for (const auto& row : store.rows("SELECT id, assignment_id, item, event, at_s FROM plays"))
      stored_plays[std::stoll(row[0])] = {{"id", std::stoll(row[0])},
                                          {"assignment_id", std::stoll(row[1])},
                                          {"item", std::stoll(row[2])},
                                          {"event", row[3]},
                                          {"at_s", std::stoll(row[4])}};
    std::int64_t round_lost = 0, round_plays_present = 0;
    {
      std::lock_guard lock(acked.mutex);
      for (const auto& [id, record] : acked.records) {
        const auto it = stored.find(id);
        if (it == stored.end()) {
          ++round_lost;
          ADD_FAILURE() << "round " << round << ": acknowledged record " << id << " is not in the store: " << record.dump();
        } else if (!same_record(it->second, record, acked.audio_in_doubt.contains(id))) {
          ++changed;
          ADD_FAILURE() << "round " << round << ": record " << id << " acknowledged as " << record.dump() << ", stored as "
                        << it->second.dump();
        }
        if (!audited.contains(id)) {
          ++unaudited;
          ADD_FAILURE() << "round " << round << ": acknowledged record " << id << " has no audit entry";
        }
      }
      for (const auto& [id, play] : acked.plays) {
        const auto it = stored_plays.find(id);
        if (it == stored_plays.end()) {
          ++round_lost;
          ADD_FAILURE() << "round " << round << ": acknowledged play " << id << " is not in the store: " << play.dump();
          continue;
        }
        EXPECT_EQ(it->second, play) << "round " << round << ": play " << id;
        if (play["assignment_id"].get<std::int64_t>() == assignment_id) ++round_plays_present;
      }
    }
    lost += round_lost;
    // A record that landed without an answer has its audit entry too: the two are one transaction.
    int round_landed_unaudited = 0;
    for (const auto& [id, r] : listed_by_id)
      if (!acked.records.contains(id) && !audited.contains(id)) {
        ++round_landed_unaudited;
        ADD_FAILURE() << "round " << round << ": record " << id << " landed (unanswered) without its audit entry";
      }
    landed_unaudited += round_landed_unaudited;
    const std::int64_t plays_landed = store.count("SELECT count(*) FROM plays WHERE assignment_id = " + std::to_string(assignment_id));
    int round_plays = 0;
    for (const auto& [id, play] : acked.plays) round_plays += play["assignment_id"].get<std::int64_t>() == assignment_id ? 1 : 0;

    std::string erase_note;
    if (erase_round) {
      // All or nothing: the child's row, its user, its records and its audio together.
      ++erases;
      const std::string id = std::to_string(doomed);
      const std::int64_t users = store.count("SELECT count(*) FROM users WHERE id = " + id);
      const std::int64_t children = store.count("SELECT count(*) FROM children WHERE user_id = " + id);
      const std::int64_t records = store.count("SELECT count(*) FROM error_records WHERE child_id = " + id);
      const std::int64_t audio =
          store.count("SELECT count(*) FROM record_audio a JOIN error_records e ON e.id = a.record_id WHERE e.child_id = " + id);
      const bool whole = users == 1 && children == 1 && records == kEraseRecords && audio == kEraseRecords;
      const bool gone = users == 0 && children == 0 && records == 0;
      EXPECT_TRUE(whole || gone) << "round " << round << ": erased child " << doomed << " half there: users " << users << ", children "
                                 << children << ", records " << records << ", audio " << audio;
      const bool answered = erase_status.load() == 204;
      EXPECT_TRUE(erase_status.load() == 0 || answered) << "round " << round << ": erase answered " << erase_status.load();
      EXPECT_TRUE(gone || !answered) << "round " << round << ": the erase of child " << doomed << " was acknowledged but it is still there";
      EXPECT_EQ(http_request(server->port(), "GET", "/api/v1/children/" + id, "", "application/json", session_headers(teacher)).status,
                gone ? 404 : 200)
          << "round " << round << ": the restarted server's answer for child " << id;
      erases_acked += answered ? 1 : 0;
      erases_landed += gone ? 1 : 0;
      erase_note = std::string("; erase of child ") + id + (answered ? " acknowledged" : " unanswered") + (gone ? ", gone" : ", whole");
    }

    total_records += round_acked;
    total_audio += counts.audio_acked.load();
    total_plays += round_plays;
    total_landed_unacked += landed_unacked + std::max<std::int64_t>(0, plays_landed - round_plays);
    total_unanswered += counts.records_unanswered + counts.audio_unanswered + counts.plays_unanswered;
    std::printf(
        "round %2d: kill at %3d ms%s; records acked %d present %d, unanswered landed %d of %d (%d without audit entry); audio acked %d;"
        " plays acked %d present %lld, unanswered landed %lld of %d; lost %lld%s; restart %lld ms\n",
        round, kill_ms, erase_round ? " (erase)" : "", round_acked, round_present, landed_unacked, counts.records_unanswered.load(),
        round_landed_unaudited, counts.audio_acked.load(), round_plays, static_cast<long long>(round_plays_present),
        static_cast<long long>(plays_landed - round_plays), counts.plays_unanswered.load(), static_cast<long long>(round_lost),
        erase_note.c_str(), static_cast<long long>(restart_ms));
    std::fflush(stdout);
  }
  std::printf(
      "crash safety totals: %d rounds (seed %llu), acknowledged writes %lld (records %lld, audio %lld, plays %lld), lost %lld, changed "
      "%lld,"
      " acknowledged without audit entry %lld; unanswered writes %lld, of which landed %lld (records landed without audit entry %lld);"
      " erases %d (acknowledged %d, landed %d)\n",
      rounds, static_cast<unsigned long long>(seed), static_cast<long long>(total_records + total_audio + total_plays),
      static_cast<long long>(total_records), static_cast<long long>(total_audio), static_cast<long long>(total_plays),
      static_cast<long long>(lost), static_cast<long long>(changed), static_cast<long long>(unaudited),
      static_cast<long long>(total_unanswered), static_cast<long long>(total_landed_unacked), static_cast<long long>(landed_unaudited),
      erases, erases_acked, erases_landed);
  EXPECT_EQ(lost, 0);
  EXPECT_EQ(changed, 0);
  EXPECT_EQ(server->stop(), 0);
  if (!HasFailure()) {
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
  } else {
    std::printf("the store is kept for a look: %s\n", db.c_str());
  }
}

}  // namespace
}  // namespace fayin::testing
