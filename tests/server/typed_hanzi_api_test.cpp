// Texts typed in Hanzi over a real `fayin serve` (docs/records.md, "Texts typed in Hanzi"): a drill item typed 知道
// answers text "zhi1 dao4" and hanzi "知道" to its teacher and to the child's device; the child's attempt at it and the
// error record made of that keep them; a record typed in Hanzi answers target_hanzi/produced_hanzi in the list, in
// GET .../records/{record} (audited) and in the export; the printable report reads "知道 zhī dào"; texts typed in
// pinyin answer "" and read as before.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "server_process.hpp"
#include "shared_server_calls.hpp"
#include "support/test_bytes.hpp"

namespace fayin::testing {
namespace {

using nlohmann::json;

ServerProcess& server() { return shared_server(); }

const StaffSessions& staff() {
  static const StaffSessions s = sign_in_staff_of(server(), "hz");
  return s;
}

json answer(const HttpResult& r, int status) {
  EXPECT_EQ(r.status, status) << r.body.substr(0, 300);
  return body_of(r);
}

// A new child of teacher's, with consent; its id.
std::int64_t new_child(const std::string& teacher, const std::string& pseudonym) {
  const json child = {{"pseudonym", pseudonym},
                      {"birth_year", 2019},
                      {"hearing", "hearing_aid"},
                      {"consent", {{"given_by", "parent"}, {"date", "2024-01-15"}}}};
  return answer(call("POST", "/api/v1/children", child.dump(), teacher), 201)["child"]["id"];
}

class TypedHanziApiTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(server().started()) << server().output();
    ASSERT_FALSE(staff().teacher.empty());
  }
};

TEST_F(TypedHanziApiTest, ADrillTypedInHanziKeepsThemThroughItsAttemptsRecordsReportAndExport) {
  const std::string& teacher = staff().teacher;
  const std::int64_t id = new_child(teacher, "小华");
  const std::string base = "/api/v1/children/" + std::to_string(id);

  const std::string drill_body = R"({"name":"words","items":[{"text":"知道","pair_with":"资道","repetitions":2},{"text":"zhī"}]})";
  const json drill = answer(call("POST", "/api/v1/drills", drill_body, teacher), 201)["drill"];
  ASSERT_EQ(drill["items"].size(), 2u);
  EXPECT_EQ(drill["items"][0],
            json({{"text", "zhi1 dao4"}, {"pair_with", "zi1 dao4"}, {"repetitions", 2}, {"hanzi", "知道"}, {"pair_hanzi", "资道"}}));
  EXPECT_EQ(drill["items"][1], json({{"text", "zhi1"}, {"pair_with", ""}, {"repetitions", 1}, {"hanzi", ""}, {"pair_hanzi", ""}}));
  const std::int64_t drill_id = drill["id"];
  EXPECT_EQ(answer(call("GET", "/api/v1/drills/" + std::to_string(drill_id), "", teacher), 200)["drill"]["items"][0]["hanzi"], "知道");
  const std::int64_t assignment =
      answer(call("POST", base + "/assignments", json{{"drill_id", drill_id}, {"due_date", "2099-12-31"}}.dump(), teacher),
             201)["assignment"]["id"];

  // The child's device sees the characters.
  const json code = answer(call("POST", base + "/codes", "", teacher), 201);
  const HttpResult in = call("POST", "/api/v1/session/child", json{{"code", code["code"]}}.dump());
  ASSERT_EQ(in.status, 201) << in.body;
  const std::string device = in.header("Set-Cookie").substr(0, in.header("Set-Cookie").find(';'));
  const json mine = answer(call("GET", "/api/v1/me/assignments", "", device), 200)["assignments"];
  ASSERT_EQ(mine.size(), 1u);
  EXPECT_EQ(mine[0]["drill"]["items"][0]["hanzi"], "知道");
  EXPECT_EQ(mine[0]["drill"]["items"][0]["pair_hanzi"], "资道");

  // Its attempt at the pair's second text keeps that text's characters, and so does the record made of it.
  const json attempt = answer(call("POST", "/api/v1/me/assignments/" + std::to_string(assignment) + "/attempts?item=0&which=1",
                                   pcm16_wav(16 * 700), device, "audio/wav"),
                              201)["attempt"];
  EXPECT_EQ(attempt["text"], "zi1 dao4");
  EXPECT_EQ(attempt["hanzi"], "资道");
  const json listed = answer(call("GET", base + "/attempts", "", teacher), 200)["attempts"];
  ASSERT_EQ(listed.size(), 1u);
  EXPECT_EQ(listed[0]["hanzi"], "资道");
  const std::string made_path = base + "/attempts/" + std::to_string(attempt["id"].get<std::int64_t>()) + "/record";
  const json made = answer(call("POST", made_path, R"({"produced":"知道"})", teacher), 201)["record"];
  EXPECT_EQ(made["target"], "zi1 dao4");
  EXPECT_EQ(made["target_hanzi"], "资道");
  EXPECT_EQ(made["produced"], "zhi1 dao4");
  EXPECT_EQ(made["produced_hanzi"], "知道");
  EXPECT_EQ(made["kinds"], json::array({"retroflex"}));

  // A record typed by hand, in pinyin: no characters.
  const json typed = answer(call("POST", base + "/records", R"({"target":"zhi1","produced":"zī"})", teacher), 201)["record"];
  EXPECT_EQ(typed["target_hanzi"], "");
  EXPECT_EQ(typed["produced_hanzi"], "");

  // One record by its id, as the list shows it, audited; another child's or none: 404.
  const std::int64_t made_id = made["id"];
  const json one = answer(call("GET", base + "/records/" + std::to_string(made_id), "", teacher), 200)["record"];
  EXPECT_EQ(one, made);
  const json page = answer(call("GET", base + "/records", "", teacher), 200)["records"];
  ASSERT_EQ(page.size(), 2u);
  EXPECT_TRUE(std::any_of(page.begin(), page.end(), [&](const json& r) { return r == made; })) << page.dump();
  EXPECT_EQ(call("GET", base + "/records/" + std::to_string(made_id), "", staff().other_teacher).status, 404);
  EXPECT_EQ(call("GET", base + "/records/999999", "", teacher).status, 404);
  const json reads = answer(call("GET", "/api/v1/audit?action=read&limit=20", "", staff().admin), 200)["entries"];
  EXPECT_TRUE(std::any_of(reads.begin(), reads.end(), [&](const json& e) {
    return e["object_kind"] == "record" && e["object_id"] == made_id;
  })) << reads.dump().substr(0, 600);

  // The analysis's texts carry them where the records typed them one way only.
  const json analysed = answer(call("GET", base + "/analysis", "", teacher), 200);
  const json& texts = analysed["fallible_texts"];
  EXPECT_TRUE(std::any_of(texts.begin(), texts.end(), [](const json& t) { return t["text"] == "zi1 dao4" && t["hanzi"] == "资道"; }))
      << texts.dump();
  EXPECT_TRUE(std::any_of(texts.begin(), texts.end(), [](const json& t) { return t["text"] == "zhi1" && t["hanzi"] == ""; }))
      << texts.dump();
  ASSERT_FALSE(analysed["confusable_pairs"].empty());

  // The report reads them as written, then with tone marks.
  const HttpResult report = call("GET", base + "/report.html", "", teacher);
  ASSERT_EQ(report.status, 200) << report.body.substr(0, 300);
  const std::string drills = report.body.substr(report.body.find(R"(<section class="drills">)"));
  EXPECT_NE(drills.find(R"(<li><span lang="zh-Latn-pinyin">知道 zhī dào</span> / <span lang="zh-Latn-pinyin">资道 zī dào</span> × 2</li>)"),
            std::string::npos)
      << drills.substr(0, 1200);
  const std::string attempts = report.body.substr(report.body.find(R"(<section class="attempts">)"));
  EXPECT_NE(attempts.find(R"(<td><span lang="zh-Latn-pinyin">资道 zī dào</span></td><td class="num">0.7 s</td>)"
                          R"(<td><span lang="zh-Latn-pinyin">知道 zhī dào</span></td>)"),
            std::string::npos)
      << attempts.substr(0, 800);
  const std::string analysis = report.body.substr(report.body.find(R"(<section class="analysis">)"));
  EXPECT_NE(analysis.find(R"(<td><span lang="zh-Latn-pinyin">资道 zī dào</span></td>)"), std::string::npos)
      << "the fallible texts: " << analysis.substr(0, 600);

  // The export holds them beside the numbers.
  const json exported = answer(call("GET", base + "/export", "", staff().admin), 200);
  EXPECT_EQ(exported["attempts"][0]["hanzi"], "资道");
  EXPECT_EQ(exported["drills"][0]["items"][0]["hanzi"], "知道");
  const json& records = exported["records"];
  EXPECT_TRUE(std::any_of(records.begin(), records.end(), [](const json& r) { return r["target_hanzi"] == "资道"; })) << records.dump();
}

// The drill proposed from a child's records typed in Hanzi carries them (hanzi, pair_hanzi), a body POST /drills takes
// as it came and keeps; Hanzi given for an item must read as its text, else 422 naming the field and nothing stored.
// A proposed drill is named for its first item as typed: "Proposed: 知道 zhī dào / 资道 zī dào". Its name stays
// within the 100 code points a drill's name may have: tone marks only when the Hanzi would pass it, cut with an
// ellipsis when even those would; the drill saves as it came.
TEST_F(TypedHanziApiTest, AProposedDrillIsNamedForItsFirstItemAsTypedWithinTheNamesLimit) {
  const std::string& teacher = staff().teacher;
  const auto proposed_name = [&](const char* child, const std::string& target, const std::string& produced) {
    const std::string base = "/api/v1/children/" + std::to_string(new_child(teacher, child));
    const json body = {{"target", target}, {"produced", produced}, {"date", "2024-03-01"}};
    answer(call("POST", base + "/records", body.dump(), teacher), 201);
    const json drill = answer(call("GET", base + "/proposed-drill", "", teacher), 200)["drill"];
    answer(call("POST", "/api/v1/drills", drill.dump(), teacher), 201);
    return drill["name"].get<std::string>();
  };
  EXPECT_EQ(proposed_name("小明", "知道", "资道"), "Proposed: 知道 zhī dào / 资道 zī dào");
  std::string target, produced;
  for (int i = 0; i < 30; ++i) target += "是", produced += i ? " si4" : "si4";
  const std::string name = proposed_name("小红", target, produced);
  std::size_t code_points = 0;
  for (const char c : name) code_points += (static_cast<unsigned char>(c) & 0xC0) != 0x80;
  EXPECT_EQ(code_points, 100u) << name;
  EXPECT_EQ(name.rfind("Proposed: shì shì sh", 0), 0u) << "tone marks only, the Hanzi would not fit: " << name;
  EXPECT_EQ(name.substr(name.size() - 3), "…") << name;
}

TEST_F(TypedHanziApiTest, AProposedDrillCarriesTheHanziItsRecordsWereTypedIn) {
  const std::string& teacher = staff().teacher;
  const std::int64_t id = new_child(teacher, "小明");
  const std::string base = "/api/v1/children/" + std::to_string(id);
  for (const char* body :
       {R"({"target":"知道","produced":"资道","date":"2024-03-01"})", R"({"target":"知道","produced":"资道","date":"2024-03-02"})",
        R"({"target":"老师","produced":"lao3 si1","date":"2024-03-02"})", R"({"target":"是","produced":"si4","date":"2024-03-03"})",
        R"({"target":"事","produced":"si4","date":"2024-03-03"})"})
    answer(call("POST", base + "/records", body, teacher), 201);

  const json drill = answer(call("GET", base + "/proposed-drill", "", teacher), 200)["drill"];
  const json& items = drill["items"];
  const auto item = [&](const std::string& text, const std::string& pair_with) {
    for (const json& i : items)
      if (i["text"] == text && i["pair_with"] == pair_with) return i;
    ADD_FAILURE() << text << " / " << pair_with << " not proposed: " << items.dump();
    return json::object();
  };
  const json pair = item("zhi1 dao4", "zi1 dao4");
  EXPECT_EQ(pair["hanzi"], "知道");
  EXPECT_EQ(pair["pair_hanzi"], "资道");
  EXPECT_EQ(item("lao3 shi1", "lao3 si1")["hanzi"], "老师");
  EXPECT_EQ(item("lao3 shi1", "lao3 si1")["pair_hanzi"], "") << "heard, and typed, in pinyin";
  EXPECT_EQ(item("shi4", "si4")["hanzi"], "") << "typed as 是 and as 事: which was meant is not known";

  // Saved as it came, the drill keeps them, and its items read as typed on every page after.
  const json saved = answer(call("POST", "/api/v1/drills", drill.dump(), teacher), 201)["drill"];
  EXPECT_EQ(saved["items"], items);
  EXPECT_EQ(saved["source"], "proposed");

  // Given Hanzi must be typed in Hanzi and read as the text they are given for; each refusal stores nothing.
  const std::size_t before = answer(call("GET", "/api/v1/drills", "", teacher), 200)["drills"].size();
  const std::vector<std::pair<std::string, std::string>> refused = {
      {R"({"name":"x","items":[{"text":"zhi1 dao4","hanzi":"资道"}]})", "items[0].hanzi: '资道' reads as 'zi1 dao4', not as 'zhi1 dao4'"},
      {R"({"name":"x","items":[{"text":"zhi1 dao4","hanzi":"zhi1 dao4"}]})", "items[0].hanzi: 'zhi1 dao4' has no Hanzi"},
      {R"({"name":"x","items":[{"text":"zhi1","pair_with":"zi1","pair_hanzi":"知"}]})",
       "items[0].pair_hanzi: '知' reads as 'zhi1', not as 'zi1'"},
      {R"({"name":"x","items":[{"text":"zhi1","pair_hanzi":"资"}]})", "items[0].pair_hanzi: the item is a single text, with no pair_with"},
      {R"({"name":"x","items":[{"text":"zhi1","hanzi":"知x"}]})", "items[0].hanzi: "},
      {R"({"name":"x","items":[{"text":"zhi1","hanzi":7}]})", "items[0].hanzi: a string is required"},
  };
  for (const auto& [body, detail] : refused) {
    const json error = answer(call("POST", "/api/v1/drills", body, teacher), 422);
    EXPECT_EQ(error["error"], "invalid_request") << body;
    EXPECT_EQ(error["detail"].get<std::string>().substr(0, detail.size()), detail) << body << ": " << error.dump();
  }
  EXPECT_EQ(answer(call("GET", "/api/v1/drills", "", teacher), 200)["drills"].size(), before);
  // The same text typed in Hanzi, given with its Hanzi: kept once.
  const json both = answer(call("POST", "/api/v1/drills", R"({"name":"y","items":[{"text":"知道","hanzi":" 知道 "}]})", teacher), 201);
  EXPECT_EQ(both["drill"]["items"][0]["hanzi"], "知道");
}

}  // namespace
}  // namespace fayin::testing
