// Server-side pictures and the printable report on a real `fayin serve` (api/render_routes.cpp,
// api/report_routes.cpp): frame.png in each view and sheet.png are PNGs of the asked size, every bad query is
// a 400 naming its parameter, a clip not cached is 404, signed out is 401; the report of a child is its own
// teacher's (another teacher gets 404), escapes what the store holds, embeds its drills' contact sheets (one per
// four texts of a drill) and is audited; servers with rendering switched off (FAYIN_RENDER=off, --no-render) say
// so in their log, answer 503 rendering_unavailable for pictures and still serve the report, without pictures and
// saying so; a server whose render queue holds nothing (--render-queue 0) answers 503 render_busy with
// Retry-After.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <tuple>

#include "server_process.hpp"
#include "support/read_file.hpp"
#include "support/test_bytes.hpp"

namespace fayin::testing {
namespace {

using nlohmann::json;

ServerProcess& server() { return shared_server(); }

HttpResult call(unsigned short port, const std::string& method, const std::string& target, const std::string& body = "",
                const std::string& cookie = "") {
  return http_request(port, method, target, body, "application/json", cookie.empty() ? Headers{} : session_headers(cookie));
}

HttpResult call(const std::string& method, const std::string& target, const std::string& body = "", const std::string& cookie = "") {
  return call(server().port(), method, target, body, cookie);
}

json body_of(const HttpResult& r) { return json::parse(r.body, nullptr, false); }

struct Png {
  bool valid = false;
  std::uint32_t width = 0, height = 0;
};

// The PNG signature and the IHDR chunk that must follow it (RFC 2083 §3.1, §4.1.1): width and height big-endian.
Png read_png(const std::string& bytes) {
  static const std::string kSignature("\x89PNG\r\n\x1a\n", 8);
  Png p;
  if (bytes.size() < 33 || bytes.compare(0, 8, kSignature) != 0 || bytes.compare(12, 4, "IHDR") != 0) return p;
  const auto be32 = [&bytes](std::size_t at) {
    std::uint32_t v = 0;
    for (std::size_t i = 0; i < 4; ++i) v = v << 8 | static_cast<unsigned char>(bytes[at + i]);
    return v;
  };
  p.valid = be32(8) == 13;  // IHDR's length
  p.width = be32(16);
  p.height = be32(20);
  return p;
}

// Every data: PNG the page embeds, decoded.
std::vector<std::string> embedded_pngs(const std::string& html) {
  static const std::string kPrefix = "data:image/png;base64,";
  std::vector<std::string> out;
  for (auto at = html.find(kPrefix); at != std::string::npos; at = html.find(kPrefix, at + 1)) {
    const auto start = at + kPrefix.size();
    out.push_back(base64_decode(std::string_view(html).substr(start, html.find('"', start) - start)));
  }
  return out;
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string server_log(const ServerProcess& s) { return s.output() + read_file(s.dir() / "server.log"); }

// Staff, one clip, and a child of the teacher with records, a drill and an assignment; the names carry markup.
struct World : StaffSessions {
  explicit World(StaffSessions staff) : StaffSessions(std::move(staff)) {}
  std::int64_t teacher_id = 0;
  std::string clip;
  double duration_s = 0;
  std::int64_t child = 0, drill = 0, assignment = 0;
};

constexpr const char* kPseudonym = "<script>alert('x')</script>小明";
constexpr const char* kDrillName = "zh & z <img src=x onerror=alert(1)>";

const World& world() {
  static const World w = [] {
    World m(sign_in_staff_of(server(), "render"));
    m.teacher_id = body_of(call("GET", "/api/v1/session", "", m.teacher))["user"]["id"].get<std::int64_t>();
    const json clip = body_of(call("POST", "/api/v1/clips", R"({"text":"zhi1 shi4"})", m.teacher));
    m.clip = clip.value("id", "");
    m.duration_s = clip.value("duration_ms", 0.0) / 1000.0;
    const json child = {{"pseudonym", kPseudonym},
                        {"birth_year", 2019},
                        {"hearing", "cochlear_implant"},
                        {"notes", "likes \"trains\" & <b>drums</b>"},
                        {"consent", {{"given_by", "parent"}, {"date", "2024-01-15"}}}};
    m.child = body_of(call("POST", "/api/v1/children", child.dump(), m.teacher))["child"].value("id", std::int64_t{0});
    const std::string records = "/api/v1/children/" + std::to_string(m.child) + "/records";
    for (const auto& [target, produced, date] :
         {std::tuple{"zhi1", "zi1", "2026-01-05"}, std::tuple{"zi1", "zhi1", "2026-01-06"}, std::tuple{"shi4", "si4", "2026-01-13"},
          std::tuple{"shi4", "shi4", "2026-01-20"}, std::tuple{"ma3", "ma1", "2026-01-20"}})
      EXPECT_EQ(call("POST", records, json({{"target", target}, {"produced", produced}, {"date", date}}).dump(), m.teacher).status, 201);
    const json drill = {{"name", kDrillName},
                        {"items", {{{"text", "zhi1"}, {"pair_with", "zi1"}, {"repetitions", 3}}, {{"text", "shi4"}}}}};
    m.drill = body_of(call("POST", "/api/v1/drills", drill.dump(), m.teacher))["drill"].value("id", std::int64_t{0});
    const json assignment = {{"drill_id", m.drill}, {"due_date", "2030-01-01"}};
    m.assignment =
        body_of(call("POST", "/api/v1/children/" + std::to_string(m.child) + "/assignments", assignment.dump(), m.teacher))["assignment"]
            .value("id", std::int64_t{0});
    return m;
  }();
  return w;
}

std::string frame(const std::string& query) { return "/api/v1/clips/" + world().clip + "/frame.png" + query; }
std::string report_of(std::int64_t child) { return "/api/v1/children/" + std::to_string(child) + "/report.html"; }

TEST(RenderApi, FrameIsAPngOfTheAskedSizeInEveryView) {
  const World& w = world();
  ASSERT_FALSE(w.clip.empty());
  ASSERT_EQ(server_log(server()).find("rendering off"), std::string::npos) << "this machine has no working EGL: " << server_log(server());
  for (const char* view : {"front", "side", "both"}) {
    const HttpResult r = call("GET", frame(std::string("?t=0.1&view=") + view + "&width=320&height=200"), "", w.teacher);
    ASSERT_EQ(r.status, 200) << view << ": " << r.body.substr(0, 300);
    EXPECT_EQ(r.content_type, "image/png");
    EXPECT_NE(r.header("Cache-Control").find("max-age="), std::string::npos) << r.header("Cache-Control");
    const Png png = read_png(r.body);
    EXPECT_TRUE(png.valid) << view;
    EXPECT_EQ(png.width, 320u) << view;
    EXPECT_EQ(png.height, 200u) << view;
  }
  // Without a size: 640 x 480; without a view: front. The clip's last instant is inside it.
  const HttpResult plain = call("GET", frame("?t=" + std::to_string(w.duration_s)), "", w.teacher);
  ASSERT_EQ(plain.status, 200) << plain.body.substr(0, 300);
  const Png png = read_png(plain.body);
  EXPECT_TRUE(png.valid);
  EXPECT_EQ(png.width, 640u);
  EXPECT_EQ(png.height, 480u);
  const std::string metrics = call("GET", "/metrics").body;
  EXPECT_NE(metrics.find("fayin_renders_total"), std::string::npos);
  EXPECT_EQ(metrics.find("fayin_renders_total 0\n"), std::string::npos) << "no render counted";
  EXPECT_NE(metrics.find("fayin_render_queue_busy_total"), std::string::npos);
}

TEST(RenderApi, SheetIsAPng) {
  const World& w = world();
  const HttpResult r = call("GET", "/api/v1/clips/" + w.clip + "/sheet.png", "", w.teacher);
  ASSERT_EQ(r.status, 200) << r.body.substr(0, 300);
  EXPECT_EQ(r.content_type, "image/png");
  const Png png = read_png(r.body);
  EXPECT_TRUE(png.valid);
  EXPECT_GT(png.width, 0u);
  EXPECT_GT(png.height, 0u);
  EXPECT_EQ(call("GET", "/api/v1/clips/" + w.clip + "/sheet.png?size=2", "", w.teacher).status, 400);
}

TEST(RenderApi, BadQueriesAreRefusedNamingTheParameter) {
  const World& w = world();
  const std::string after_end = "?t=" + std::to_string(w.duration_s + 5.0);
  for (const auto& [query, name] :
       {std::pair{"", "t"}, std::pair{"?t=", "t"}, std::pair{"?t=abc", "t"}, std::pair{"?t=-1", "t"}, std::pair{"?t=nan", "t"},
        std::pair{"?t=1e400", "t"}, std::pair{after_end.c_str(), "t"}, std::pair{"?t=0&view=top", "view"}, std::pair{"?t=0&view=", "view"},
        std::pair{"?t=0&width=0", "width"}, std::pair{"?t=0&width=5000", "width"}, std::pair{"?t=0&width=12.5", "width"},
        std::pair{"?t=0&height=abc", "height"}, std::pair{"?t=0&height=15", "height"}, std::pair{"?t=0&colour=red", "query"}}) {
    const HttpResult r = call("GET", frame(query), "", w.teacher);
    EXPECT_EQ(r.status, 400) << query << ": " << r.body;
    const json j = body_of(r);
    EXPECT_EQ(j.value("error", ""), "bad_query") << query;
    EXPECT_EQ(j.value("detail", "").rfind(std::string(name) + ":", 0), 0u) << query << ": " << j.value("detail", "");
  }
}

TEST(RenderApi, UnknownClipIs404AndSignedOutIs401) {
  const World& w = world();
  EXPECT_EQ(call("GET", "/api/v1/clips/0123456789abcdef/frame.png?t=0", "", w.teacher).status, 404);
  const HttpResult missing = call("GET", "/api/v1/clips/0123456789abcdef/sheet.png", "", w.teacher);
  EXPECT_EQ(missing.status, 404);
  EXPECT_EQ(missing.header("Cache-Control"), "no-store") << "a clip made later must not meet a cached 404";
  EXPECT_EQ(call("GET", frame("?t=0")).status, 401);
  EXPECT_EQ(call("GET", "/api/v1/clips/" + w.clip + "/sheet.png").status, 401);
  // Every staff role may see pictures of clips, as it may fetch the clips.
  EXPECT_EQ(call("GET", frame("?t=0&width=32&height=32"), "", w.rater).status, 200);
}

std::set<std::tuple<std::string, std::string, std::int64_t, std::int64_t>> audit_entries() {
  std::set<std::tuple<std::string, std::string, std::int64_t, std::int64_t>> seen;
  const json entries = body_of(call("GET", "/api/v1/audit?limit=1000", "", world().admin))["entries"];
  for (const json& e : entries)
    seen.emplace(e["action"], e["object_kind"], e["object_id"].get<std::int64_t>(), e["actor_user_id"].get<std::int64_t>());
  return seen;
}

TEST(RenderApi, ReportIsTheOwnTeachersEscapedWithPicturesAndAudited) {
  const World& w = world();
  ASSERT_GT(w.child, 0);
  const auto read_by_teacher = [&w](const std::string& kind, std::int64_t id) {
    return audit_entries().contains({"read", kind, id, w.teacher_id});
  };
  ASSERT_FALSE(read_by_teacher("analysis", w.child));

  const HttpResult r = call("GET", report_of(w.child), "", w.teacher);
  ASSERT_EQ(r.status, 200) << r.body.substr(0, 300);
  EXPECT_EQ(r.content_type.rfind("text/html", 0), 0u) << r.content_type;
  EXPECT_EQ(r.header("Cache-Control"), "no-store");
  // The report runs nothing: its policy allows no script at all, its own inline styles and data: pictures only.
  EXPECT_EQ(r.header("Content-Security-Policy"),
            "default-src 'none'; style-src 'unsafe-inline'; img-src data:; frame-ancestors 'none'; base-uri 'none'; form-action 'none'");
  EXPECT_EQ(r.header("X-Content-Type-Options"), "nosniff");
  const std::string& html = r.body;
  // What the store holds is text, never markup: the page has no script at all, and no element the names made.
  EXPECT_EQ(lower(html).find("<script"), std::string::npos);
  EXPECT_EQ(lower(html).find("<img src=x"), std::string::npos);
  EXPECT_EQ(html.find("<b>drums"), std::string::npos);
  EXPECT_NE(html.find("&lt;script&gt;alert('x')&lt;/script&gt;小明"), std::string::npos);
  EXPECT_NE(html.find("zh &amp; z &lt;img src=x onerror=alert(1)&gt;"), std::string::npos);
  EXPECT_NE(html.find("likes &quot;trains&quot; &amp; &lt;b&gt;drums&lt;/b&gt;"), std::string::npos);
  // Period, analysis, trend, assignment and print CSS.
  EXPECT_NE(html.find("2026-01-05 – 2026-01-20"), std::string::npos);
  EXPECT_NE(html.find("Confusable pairs"), std::string::npos);
  EXPECT_NE(html.find(">zhī</span> / <span lang=\"zh-Latn-pinyin\">zī<"), std::string::npos) << "the pair zhi1 / zi1, tone-marked";
  EXPECT_NE(html.find("Syllables heard wrong by initial, final and tone"), std::string::npos);
  EXPECT_NE(html.find("<svg"), std::string::npos);
  EXPECT_NE(html.find("<polyline class=\"series\" data-kind=\"all\""), std::string::npos);
  EXPECT_NE(html.find("2026-W02"), std::string::npos);
  EXPECT_NE(html.find("@page { size: A4"), std::string::npos);
  EXPECT_NE(html.find("break-before: page"), std::string::npos);
  EXPECT_NE(html.find("0 / 2"), std::string::npos) << "items played of the assignment";
  // The drill's contact sheet rides in the page.
  const std::vector<std::string> pngs = embedded_pngs(html);
  ASSERT_EQ(pngs.size(), 1u);
  const Png sheet = read_png(pngs[0]);
  EXPECT_TRUE(sheet.valid);
  EXPECT_GT(sheet.width, 0u);
  EXPECT_EQ(html.find("Pictures unavailable"), std::string::npos);

  EXPECT_TRUE(read_by_teacher("child", w.child));
  EXPECT_TRUE(read_by_teacher("analysis", w.child));
  EXPECT_TRUE(read_by_teacher("assignment", w.assignment));
  const std::string log = body_of(call("GET", "/api/v1/audit?limit=1000", "", w.admin)).dump();
  EXPECT_EQ(log.find("小明"), std::string::npos) << "the audit log holds content";

  EXPECT_EQ(call("GET", report_of(w.child), "", w.other_teacher).status, 404);
  EXPECT_EQ(call("GET", report_of(w.child), "", w.rater).status, 403);
  EXPECT_EQ(call("GET", report_of(w.child)).status, 401);
  EXPECT_EQ(call("GET", report_of(999999), "", w.admin).status, 404);
  EXPECT_EQ(call("GET", "/api/v1/children/abc/report.html", "", w.admin).status, 404);
  EXPECT_EQ(call("GET", report_of(w.child), "", w.admin).status, 200);
}

TEST(RenderApi, AReportDrawsEveryGroupOfFourTextsOfADrill) {
  const World& w = world();
  // A child of its own, so that the world's report keeps its one sheet; a drill of ten distinct texts among
  // pairs and repeats: ba1 pa1 ma1 fa1 | da1 ta1 na1 la1 | ga1 ka1.
  const json child = {{"pseudonym", "sheets"},
                      {"birth_year", 2019},
                      {"hearing", "hearing_aid"},
                      {"consent", {{"given_by", "parent"}, {"date", "2024-01-15"}}}};
  const auto child_id = body_of(call("POST", "/api/v1/children", child.dump(), w.teacher))["child"].value("id", std::int64_t{0});
  ASSERT_GT(child_id, 0);
  json items = json::array();
  for (const auto& [text, pair] :
       {std::pair{"ba1", "pa1"}, std::pair{"ma1", ""}, std::pair{"ba1", ""}, std::pair{"fa1", "da1"}, std::pair{"ta1", ""},
        std::pair{"na1", "la1"}, std::pair{"pa1", "ma1"}, std::pair{"ga1", ""}, std::pair{"ka1", "ba1"}})
    items.push_back({{"text", text}, {"pair_with", pair}});
  const auto drill =
      body_of(call("POST", "/api/v1/drills", json({{"name", "ten texts"}, {"items", items}}).dump(), w.teacher))["drill"].value(
          "id", std::int64_t{0});
  ASSERT_GT(drill, 0);
  ASSERT_EQ(call("POST", "/api/v1/children/" + std::to_string(child_id) + "/assignments",
                 json({{"drill_id", drill}, {"due_date", "2030-01-01"}}).dump(), w.teacher)
                .status,
            201);

  const HttpResult r = call("GET", report_of(child_id), "", w.teacher);
  ASSERT_EQ(r.status, 200) << r.body.substr(0, 300);
  const std::vector<std::string> pngs = embedded_pngs(r.body);
  ASSERT_EQ(pngs.size(), 3u) << "ceil(10 / 4) sheets";
  for (const std::string& png : pngs) EXPECT_TRUE(read_png(png).valid);
  EXPECT_EQ(r.body.find("picture-missing"), std::string::npos);
  for (const char* caption :
       {"1 / 3 · <span lang=\"zh-Latn-pinyin\">bā · pā · mā · fā</span>", "2 / 3 · <span lang=\"zh-Latn-pinyin\">dā · tā · nā · lā</span>",
        "3 / 3 · <span lang=\"zh-Latn-pinyin\">gā · kā</span>"})
    EXPECT_NE(r.body.find(std::string("<figcaption>") + caption + "</figcaption>"), std::string::npos) << caption;
}

TEST(RenderApi, RenderingOffAnswers503AndTheReportSaysSo) {
  const World& w = world();
  // The second server shares the first one's store (its sessions and the child), with rendering switched off.
  ::setenv("FAYIN_RENDER", "off", 1);
  ServerProcess off({}, server().db());
  ::unsetenv("FAYIN_RENDER");
  ASSERT_TRUE(off.started()) << off.output();
  EXPECT_NE(server_log(off).find("rendering off"), std::string::npos) << server_log(off);

  const json clip = body_of(call(off.port(), "POST", "/api/v1/clips", R"({"text":"zhi1 shi4"})", w.teacher));
  ASSERT_EQ(clip.value("id", ""), w.clip);
  for (const std::string& target : {frame("?t=0.1&view=both"), "/api/v1/clips/" + w.clip + "/sheet.png"}) {
    const HttpResult r = call(off.port(), "GET", target, "", w.teacher);
    EXPECT_EQ(r.status, 503) << target;
    const json j = body_of(r);
    EXPECT_EQ(j.value("error", ""), "rendering_unavailable") << r.body;
    EXPECT_EQ(j.value("detail", "").rfind("rendering off", 0), 0u) << r.body;
  }
  // A bad query is still a bad query.
  EXPECT_EQ(call(off.port(), "GET", frame("?t=abc"), "", w.teacher).status, 400);

  const HttpResult r = call(off.port(), "GET", report_of(w.child), "", w.teacher);
  ASSERT_EQ(r.status, 200) << r.body.substr(0, 300);
  EXPECT_NE(r.body.find("Pictures unavailable"), std::string::npos);
  EXPECT_EQ(r.body.find("data:image/png"), std::string::npos);
  EXPECT_NE(r.body.find("&lt;script&gt;alert('x')&lt;/script&gt;小明"), std::string::npos);
  EXPECT_NE(r.body.find("<svg"), std::string::npos);
}

TEST(RenderApi, AFullQueueAnswers503WithRetryAfterAndTheReportSaysSo) {
  const World& w = world();
  // --render-queue 0: no picture may wait, so every one is refused at once, deterministically.
  ServerProcess busy({"--render-queue", "0"}, server().db());
  ASSERT_TRUE(busy.started()) << busy.output();
  ASSERT_EQ(body_of(call(busy.port(), "POST", "/api/v1/clips", R"({"text":"zhi1 shi4"})", w.teacher)).value("id", ""), w.clip);
  for (const std::string& target : {frame("?t=0.1&view=front&width=64&height=64"), "/api/v1/clips/" + w.clip + "/sheet.png"}) {
    const HttpResult r = call(busy.port(), "GET", target, "", w.teacher);
    EXPECT_EQ(r.status, 503) << target << ": " << r.body;
    EXPECT_EQ(body_of(r).value("error", ""), "render_busy") << r.body;
    EXPECT_EQ(r.header("Retry-After"), "1") << target;
    EXPECT_EQ(r.header("Cache-Control"), "no-store") << "a refusal must not be cached: " << target;
  }
  const HttpResult report = call(busy.port(), "GET", report_of(w.child), "", w.teacher);
  ASSERT_EQ(report.status, 200) << report.body.substr(0, 300);
  EXPECT_EQ(report.body.find("data:image/png"), std::string::npos);
  EXPECT_NE(report.body.find("render queue full"), std::string::npos) << "the drill says why it has no picture";
  const std::string metrics = call(busy.port(), "GET", "/metrics").body;
  EXPECT_NE(metrics.find("fayin_render_queue_busy_total 3\n"), std::string::npos) << "frame, sheet and the report's sheet";
  EXPECT_NE(metrics.find("fayin_renders_total 0\n"), std::string::npos);
}

TEST(RenderApi, NoRenderAnswers503NamingTheFlagAndTheReportSaysSo) {
  const World& w = world();
  ServerProcess off({"--no-render"}, server().db());
  ASSERT_TRUE(off.started()) << off.output();
  EXPECT_NE(server_log(off).find("rendering off: --no-render"), std::string::npos) << server_log(off);
  ASSERT_EQ(body_of(call(off.port(), "POST", "/api/v1/clips", R"({"text":"zhi1 shi4"})", w.teacher)).value("id", ""), w.clip);
  for (const std::string& target : {frame("?t=0"), "/api/v1/clips/" + w.clip + "/sheet.png"}) {
    const HttpResult r = call(off.port(), "GET", target, "", w.teacher);
    EXPECT_EQ(r.status, 503) << target;
    const json j = body_of(r);
    EXPECT_EQ(j.value("error", ""), "rendering_unavailable") << r.body;
    EXPECT_NE(j.value("detail", "").find("--no-render"), std::string::npos) << r.body;
    EXPECT_EQ(r.header("Retry-After"), "") << "no point in asking again";
  }
  const HttpResult r = call(off.port(), "GET", report_of(w.child), "", w.teacher);
  ASSERT_EQ(r.status, 200) << r.body.substr(0, 300);
  EXPECT_NE(r.body.find("Pictures unavailable"), std::string::npos);
  EXPECT_NE(r.body.find("--no-render"), std::string::npos);
  EXPECT_EQ(r.body.find("data:image/png"), std::string::npos);
}

TEST(RenderApi, ARenderQueueOutOfRangeIsBadInput) {
  ServerProcess bad({"--render-queue", "100000"});
  EXPECT_FALSE(bad.started());
  EXPECT_NE(server_log(bad).find("--render-queue: must be 0-256"), std::string::npos) << server_log(bad);
}

}  // namespace
}  // namespace fayin::testing
