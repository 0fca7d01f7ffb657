// The therapy server as a browser meets it: a real `fayin serve` on 127.0.0.1, real HTTP and WebSocket
// clients. Frames are decoded and compared with `fayin deform` output of the same text.
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <unistd.h>
#include "support/paths.hpp"

#include <algorithm>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/read_until.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "server_process.hpp"
#include "stream/frame_codec.hpp"
#include "stream/quantize.hpp"
#include "stream/wire.hpp"
#include "support/run_command.hpp"
#include "viewer_decode.hpp"
#include "ws_viewer.hpp"

namespace fayin::testing {
namespace {
namespace beast = boost::beast;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;
using nlohmann::json;

// One server for the tests of a process, stopped (SIGTERM, wait) when the process exits.
ServerProcess& server() {
  static ServerProcess s({"--max-lag-ms", "600"});
  return s;
}

// Every resource but the API document asks for a session: one teacher's, signed in once.
const std::string& cookie() {
  static const std::string c = sign_in_staff(server(), "teacher", "ms.li");
  return c;
}

// A request as the signed-in teacher's browser sends it (Cookie and Origin).
HttpResult api(const std::string& method, const std::string& target, const std::string& body = "",
               const std::string& content_type = "application/json") {
  return http_request(server().port(), method, target, body, content_type, session_headers(cookie()));
}

json post_clip(const json& body, int expect_status_a = 201, int expect_status_b = 200) {
  HttpResult r = api("POST", "/api/v1/clips", body.dump());
  EXPECT_TRUE(r.status == expect_status_a || r.status == expect_status_b) << r.status << " " << r.body;
  return json::parse(r.body);
}

// Per streamed part: #V x 3 positions, mm, from an OBJ frame of `fayin deform` (objects named by part).
std::map<std::string, std::vector<std::array<double, 3>>> read_obj(const std::filesystem::path& path) {
  std::map<std::string, std::vector<std::array<double, 3>>> parts;
  std::ifstream in(path);
  std::string line, current;
  while (std::getline(in, line)) {
    if (line.rfind("o ", 0) == 0) current = line.substr(2);
    if (line.rfind("v ", 0) != 0) continue;
    std::istringstream s(line.substr(2));
    std::array<double, 3> v{};
    s >> v[0] >> v[1] >> v[2];
    parts[current].push_back(v);
  }
  return parts;
}

class ServerTest : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_TRUE(server().started()) << "fayin serve did not start: " << server().output(); }
};

// CSRF (server/http/origin.hpp): a state change or a WebSocket handshake from another site's page is refused
// with 403 before any handler runs; the server's own origin, or no Origin and no cookie (curl), passes.
TEST_F(ServerTest, ForeignOriginsAreRefused) {
  const unsigned short port = server().port();
  const std::string body = R"({"text":"zhi1"})";
  const auto post = [&](const std::string& headers) {
    return raw_exchange(port,
                        "POST /api/v1/texts HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(port) +
                            "\r\nContent-Type: application/json\r\nContent-Length: " + std::to_string(body.size()) +
                            "\r\nConnection: close\r\n" + headers + "\r\n" + body,
                        5000);
  };
  const std::string foreign = post("Origin: http://evil.example\r\n");
  EXPECT_TRUE(foreign.starts_with("HTTP/1.1 403")) << foreign;
  EXPECT_NE(foreign.find("bad_origin"), std::string::npos) << foreign;
  EXPECT_TRUE(post("Origin: http://127.0.0.1:" + std::to_string(port) + "\r\nCookie: " + cookie() + "\r\n").starts_with("HTTP/1.1 200"));
  // No Origin and no cookie passes the Origin rule; the route then asks for a session.
  EXPECT_TRUE(post("").starts_with("HTTP/1.1 401"));
  EXPECT_TRUE(post("Cookie: " + cookie() + "\r\n").starts_with("HTTP/1.1 403"));
  const std::string ws = raw_exchange(port,
                                      "GET /api/v1/stream HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(port) +
                                          "\r\nUpgrade: websocket\r\nConnection: Upgrade\r\nSec-WebSocket-Version: 13\r\n"
                                          "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nOrigin: http://evil.example\r\n\r\n",
                                      5000);
  EXPECT_TRUE(ws.starts_with("HTTP/1.1 403")) << ws;
  // DNS rebinding: the attacker's name with a matching Origin passes the Origin rule; the Host rule stops it.
  const std::string rebound = raw_exchange(port,
                                           "POST /api/v1/texts HTTP/1.1\r\nHost: evil.example\r\nOrigin: http://evil.example\r\n"
                                           "Content-Type: application/json\r\nContent-Length: " +
                                               std::to_string(body.size()) + "\r\nConnection: close\r\n\r\n" + body,
                                           5000);
  EXPECT_TRUE(rebound.starts_with("HTTP/1.1 421")) << rebound;
  EXPECT_NE(rebound.find("misdirected_request"), std::string::npos) << rebound;
}

// Accounts (docs/accounts.md): every resource but the API document, and the frame stream's handshake, are
// for signed-in users; without a session the answer is 401 and nothing is synthesized or streamed.
TEST_F(ServerTest, ResourcesAndTheStreamAskForASession) {
  const unsigned short port = server().port();
  for (const auto& [method, target] : std::vector<std::pair<std::string, std::string>>{{"GET", "/api/v1/speakers"},
                                                                                       {"GET", "/api/v1/library"},
                                                                                       {"GET", "/api/v1/heads/default.glb"},
                                                                                       {"POST", "/api/v1/clips"},
                                                                                       {"POST", "/api/v1/texts"}}) {
    const HttpResult r = http_request(port, method, target, method == "POST" ? R"({"text":"zhi1"})" : "");
    EXPECT_EQ(r.status, 401) << method << " " << target << ": " << r.body;
    EXPECT_NE(r.body.find("not_signed_in"), std::string::npos) << r.body;
  }
  const Headers ended = session_headers("__Host-fayin_session=AAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAA");
  EXPECT_EQ(http_request(port, "GET", "/api/v1/speakers", "", "application/json", ended).status, 401);
  EXPECT_EQ(http_request(port, "GET", "/api/v1/openapi.json").status, 200);
  const std::string handshake = "GET /api/v1/stream HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(port) +
                                "\r\nUpgrade: websocket\r\nConnection: Upgrade\r\nSec-WebSocket-Version: 13\r\n"
                                "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nOrigin: http://127.0.0.1:" +
                                std::to_string(port) + "\r\n";
  const std::string refused = raw_exchange(port, handshake + "\r\n", 5000);
  EXPECT_TRUE(refused.starts_with("HTTP/1.1 401")) << refused;
  const std::string admitted = raw_exchange(port, handshake + "Cookie: " + cookie() + "\r\n\r\n", 2000);
  EXPECT_TRUE(admitted.starts_with("HTTP/1.1 101")) << admitted;
}

TEST_F(ServerTest, HealthAndMetricsAnswer) {
  HttpResult h = api("GET", "/healthz");
  EXPECT_EQ(h.status, 200);
  HttpResult m = api("GET", "/metrics");
  EXPECT_EQ(m.status, 200);
  for (const char* name :
       {"fayin_connections_open", "fayin_clips_synthesized_total", "fayin_clip_cache_hits_total", "fayin_frames_sent_total",
        "fayin_bytes_sent_total", "fayin_frames_dropped_total", "fayin_request_duration_seconds_bucket"})
    EXPECT_NE(m.body.find(name), std::string::npos) << name;
}

TEST_F(ServerTest, SpeakersPhonemesAndTexts) {
  json speakers = json::parse(api("GET", "/api/v1/speakers").body);
  ASSERT_FALSE(speakers["speakers"].empty());
  EXPECT_EQ(speakers["speakers"][0]["id"], "default");
  EXPECT_TRUE(speakers["speakers"][0]["estimated"].get<bool>());
  json targets = json::parse(api("GET", "/api/v1/speakers/default/targets").body);
  EXPECT_TRUE(targets["targets"].contains("zh"));
  EXPECT_NE(targets["note"].get<std::string>().find("ESTIMATES"), std::string::npos);
  json phonemes = json::parse(api("GET", "/api/v1/phonemes").body);
  EXPECT_GT(phonemes["phonemes"].size(), 30u);
  json library = json::parse(api("GET", "/api/v1/library").body);
  ASSERT_EQ(library["pairs"].size(), 10u);
  EXPECT_EQ(
      library["pairs"][7],
      json({{"id", "zi-zhi"}, {"a", "zī"}, {"b", "zhī"}, {"contrast", "flat vs retroflex affricate"}, {"paper_discrimination", 1.0}}));
  ASSERT_EQ(library["groups"].size(), 3u);
  EXPECT_EQ(library["groups"][2]["texts"], json({"zī", "cī", "sī", "rī", "zhī", "chī", "shī"}));
  HttpResult t = api("POST", "/api/v1/texts", R"({"text":"知 zi1"})");
  ASSERT_EQ(t.status, 200) << t.body;
  EXPECT_EQ(json::parse(t.body)["phonemes"], json({"zh", "iii", "z", "ii"}));
  EXPECT_EQ(api("GET", "/api/v1/speakers/nobody").status, 404);
}

TEST_F(ServerTest, ClipRoundTripAndCache) {
  json first = post_clip({{"text", "zhi1 zi1"}, {"fps", 30}}, 201, 200);
  const std::string id = first["id"];
  EXPECT_EQ(id.size(), 16u);
  EXPECT_GT(first["frame_count"].get<int>(), 10);
  EXPECT_TRUE(first["speaker"]["estimated"].get<bool>());
  ASSERT_FALSE(first["phonemes"].empty());
  EXPECT_EQ(first["phonemes"][0]["phoneme"], "zh");
  HttpResult again = api("POST", "/api/v1/clips", json({{"text", "zhi1 zi1"}, {"fps", 30}}).dump());
  EXPECT_EQ(again.status, 200);
  EXPECT_EQ(json::parse(again.body)["id"], id);
  EXPECT_NE(json::parse(api("POST", "/api/v1/clips", json({{"text", "zhi1 zi1"}, {"fps", 60}}).dump()).body)["id"], id);

  HttpResult wav = api("GET", "/api/v1/clips/" + id + "/audio.wav");
  EXPECT_EQ(wav.status, 200);
  EXPECT_EQ(wav.content_type, "audio/wav");
  EXPECT_EQ(wav.body.substr(0, 4), "RIFF");
  EXPECT_EQ(wav.header("Cache-Control"), "private, max-age=86400, immutable") << "served behind a session";
  HttpResult traj = api("GET", "/api/v1/clips/" + id + "/trajectories");
  ASSERT_EQ(traj.status, 200);
  EXPECT_EQ(traj.header("Cache-Control"), "private, max-age=86400, immutable");
  EXPECT_EQ(json::parse(traj.body)["frames"].size(), first["frame_count"].get<std::size_t>());
  HttpResult glb = api("GET", "/api/v1/heads/default.glb");
  EXPECT_EQ(glb.status, 200);
  EXPECT_EQ(glb.body.substr(0, 4), "glTF");
  json head = json::parse(api("GET", "/api/v1/heads/default").body);
  EXPECT_EQ(head["stream_layout"]["vertex_count"], first["layout"]["vertex_count"]);
  json metrics_text = api("GET", "/metrics").body;
  EXPECT_NE(metrics_text.get<std::string>().find("fayin_clip_cache_hits_total"), std::string::npos);
}

TEST_F(ServerTest, ContactsGiveTheElectrodesAndEveryFramesTouchedOnes) {
  // zhī: the retroflex's apex on the roof behind the alveolar ridge lights electrodes there at some frames,
  // the silence before it none; the masks are 16 hex digits, bit i is electrodes[i].
  json clip = post_clip({{"text", "zhī"}, {"fps", 60}}, 201, 200);
  EXPECT_EQ(clip["links"]["contacts"], "/api/v1/clips/" + clip["id"].get<std::string>() + "/contacts");
  HttpResult r = api("GET", clip["links"]["contacts"].get<std::string>());
  ASSERT_EQ(r.status, 200) << r.body;
  const json c = json::parse(r.body);
  EXPECT_EQ(c["layout"], "reading-62");
  ASSERT_EQ(c["electrodes"].size(), 62u);
  EXPECT_EQ(c["electrodes"][0]["row"], 0);
  EXPECT_EQ(c["electrodes"][61]["row"], 7);
  EXPECT_GT(c["electrodes"][0]["x_mm"].get<double>(), c["electrodes"][61]["x_mm"].get<double>()) << "row 0 is in front";
  ASSERT_EQ(c["frames"].size(), clip["frame_count"].get<std::size_t>());
  EXPECT_TRUE(c["estimated"].get<bool>());
  std::uint64_t any = 0;
  for (const json& f : c["frames"]) {
    ASSERT_EQ(f.get<std::string>().size(), 16u);
    any |= std::stoull(f.get<std::string>(), nullptr, 16);
  }
  EXPECT_EQ(c["frames"][0], "0000000000000000") << "the silence before zh touches nothing";
  ASSERT_NE(any, 0u) << "zh touches the palate";
  EXPECT_EQ(any & 0x3fu, 0u) << "but not behind the incisors (the front row, bits 0-5)";
  EXPECT_EQ(api("GET", "/api/v1/clips/0123456789abcdef/contacts").status, 404);
}

TEST_F(ServerTest, BadRequestsGetJsonErrorsNamingTheInput) {
  struct Case {
    std::string body;
    int status;
    std::string names;
  };
  for (const Case& c : std::vector<Case>{{R"({"text":"zhx1"})", 422, "zhx1"},
                                         {R"({"text":"zhi1","fps":0})", 422, "fps"},
                                         {R"({"text":"zhi1","model":"fitted"})", 422, "model"},
                                         {R"({"text":"zhi1","speaker":"nobody"})", 404, "nobody"},
                                         {R"({"text":"zhi1","colour":"red"})", 422, "colour"},
                                         {R"({"text":1})", 422, "text"},
                                         {R"({"text":"zhi1")", 400, ""}}) {
    HttpResult r = api("POST", "/api/v1/clips", c.body);
    EXPECT_EQ(r.status, c.status) << c.body << " -> " << r.body;
    json j = json::parse(r.body, nullptr, false);
    ASSERT_TRUE(j.is_object()) << r.body;
    EXPECT_TRUE(j.contains("error") && j.contains("detail")) << r.body;
    EXPECT_NE(j["detail"].get<std::string>().find(c.names), std::string::npos) << r.body;
  }
  EXPECT_EQ(api("POST", "/api/v1/clips", "text=zhi1", "text/plain").status, 415);
  EXPECT_EQ(api("GET", "/api/v1/clips/0123456789abcdef").status, 404);
  EXPECT_EQ(api("DELETE", "/api/v1/speakers").status, 405);
  EXPECT_EQ(api("GET", "/api/v1/nothing").status, 404);
  EXPECT_EQ(api("GET", "/healthz").status, 200);  // and it is still up
}

// Each documented path and method, signed out and then signed in (as an admin of its own, whose session the
// walk's DELETE /session ends, so that one goes last), answers only statuses the document lists for it.
TEST_F(ServerTest, OpenApiDocumentedRoutesAnswerAsDocumented) {
  json clip = post_clip({{"text", "shi4"}, {"fps", 30}});
  json doc = json::parse(api("GET", "/api/v1/openapi.json").body);
  ASSERT_EQ(doc["openapi"].get<std::string>().substr(0, 2), "3.");
  const std::string walker = sign_in_staff(server(), "admin", "walker");
  struct Call {
    std::string method, target;
    json responses;
  };
  std::vector<Call> calls;
  for (const auto& [path, methods] : doc["paths"].items())
    for (const auto& [method, op] : methods.items()) {
      std::string target = path;
      const bool head_route = path.find("/heads/") != std::string::npos || path.find("/speakers/") != std::string::npos;
      if (auto at = target.find("{id}"); at != std::string::npos)
        target.replace(at, 4, head_route ? "default" : clip["id"].get<std::string>());
      for (auto open = target.find('{'); open != std::string::npos; open = target.find('{'))
        target.replace(open, target.find('}', open) - open + 1, "1");
      std::string upper = method;
      for (char& ch : upper) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
      calls.push_back({upper, target, op["responses"]});
    }
  std::stable_partition(calls.begin(), calls.end(), [](const Call& c) { return !(c.method == "DELETE" && c.target == "/api/v1/session"); });
  for (const bool signed_in : {false, true})
    for (const Call& c : calls) {
      const std::string body = c.method == "POST" ? R"({"text":"si4"})" : "";
      const Headers headers = signed_in ? session_headers(walker) : Headers{};
      HttpResult r = http_request(server().port(), c.method, c.target, body, "application/json", headers);
      EXPECT_TRUE(c.responses.contains(std::to_string(r.status)))
          << c.method << " " << c.target << (signed_in ? " signed in" : " signed out") << " answered " << r.status << " "
          << r.body.substr(0, 200);
    }
  EXPECT_GE(calls.size(), 13u);
}

TEST_F(ServerTest, StreamedFramesMatchFayinDeformWithinTheQuantizationStep) {
  const std::string text = "zhi1 si4";
  json clip = post_clip({{"text", text}, {"fps", 60}});
  Viewer v(server().port(), cookie());
  const std::vector<std::string> frames = play_all(v, clip["id"], 4.0);
  ASSERT_EQ(frames.size(), clip["frame_count"].get<std::size_t>());

  const std::filesystem::path out = server().dir() / "deform";
  CommandOutput d =
      run_command(::fayin::testing::fayin_binary(), {"deform", text, "--out", out.string(), "--fps", "60", "--db", server().db().string()});
  ASSERT_EQ(d.exit_code, 0) << d.err;

  const json& layout = clip["layout"];
  const std::uint32_t n = layout["vertex_count"];
  std::array<double, 3> step{};
  for (int a = 0; a < 3; ++a) step[a] = layout["box"]["step_mm"][a];
  for (int a = 0; a < 3; ++a) ASSERT_EQ(step[a], stream::kViewerStep_mm) << "axis " << a;
  // The link names the basis's version (a hash of its bytes), so that a cached basis of another head is not used.
  const std::string basis_link = clip["links"]["basis"];
  ASSERT_TRUE(basis_link.starts_with("/api/v1/heads/default/basis.bin?v=") && basis_link.size() == 34 + 16) << basis_link;
  const HttpResult basis = api("GET", basis_link);
  ASSERT_EQ(basis.status, 200) << basis.body;
  const std::vector<std::vector<double>> positions = decoded_positions(layout, basis.body, frames);
  ASSERT_EQ(positions.size(), frames.size());
  double worst = 0.0;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    auto parsed = stream::parse_frame_message(frames[f]);
    ASSERT_TRUE(parsed) << parsed.error();
    ASSERT_EQ(parsed->header.frame_index, f);
    ASSERT_EQ(parsed->header.vertex_count, n);
    EXPECT_EQ(parsed->header.keyframe(), f % clip["keyframe_interval"].get<std::size_t>() == 0);
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05zu.obj", f);
    const auto obj = read_obj(out / name);
    for (const json& part : layout["parts"]) {
      const auto& expected = obj.at(part["part"].get<std::string>());
      ASSERT_EQ(expected.size(), part["vertex_count"].get<std::size_t>());
      for (std::size_t i = 0; i < expected.size(); ++i)
        for (int a = 0; a < 3; ++a) {
          const std::size_t k = (part["first_vertex"].get<std::size_t>() + i) * 3 + static_cast<std::size_t>(a);
          // Within half a step, 0.01 mm (the residuals' rounding, stream/basis.hpp), plus the OBJ's 4 decimals' 0.05 µm.
          const double error = std::abs(positions[f][k] - expected[i][static_cast<std::size_t>(a)]);
          worst = std::max(worst, error);
          ASSERT_LE(error, 0.5 * step[a] + 0.5e-4) << "frame " << f << " part " << part["part"] << " vertex " << i;
        }
    }
  }
  std::cout << "worst error over " << frames.size() << " frames: " << worst << " mm (step " << step[0] << " mm)\n";
}

TEST_F(ServerTest, AnUncachedClipPlaysFromItsFirstFrameAndEveryFrameComesInOrderWithTheContactsOfTheRoute) {
  // The answer comes once the first frame is made (docs/streaming.md, "The first frame first"); played at once, and
  // its contacts asked for at once, the clip still gives every frame, in order, and the contacts route every frame's.
  json clip = post_clip({{"text", "zhu1 chu1 shu1 ru4 zu1 cu1 su1"}, {"fps", 60}}, 201, 201);
  const std::size_t count = clip["frame_count"];
  const std::size_t made = clip["frames_made"];
  EXPECT_GE(made, 1u);
  EXPECT_LE(made, count);
  EXPECT_EQ(clip["frame_bytes"].is_null(), made < count) << clip["frame_bytes"];
  Viewer v(server().port(), cookie());
  std::vector<std::string> frames;
  std::thread viewer([&] { frames = play_all(v, clip["id"], 4.0); });  // read as they come: none is dropped
  HttpResult contacts = api("GET", clip["links"]["contacts"].get<std::string>());
  viewer.join();
  ASSERT_EQ(contacts.status, 200) << contacts.body;
  const json frames_contacts = json::parse(contacts.body)["frames"];
  ASSERT_EQ(frames_contacts.size(), count);
  ASSERT_EQ(frames.size(), count);
  std::size_t bytes = 0;
  for (std::size_t f = 0; f < count; ++f) {
    auto parsed = stream::parse_frame_message(frames[f]);
    ASSERT_TRUE(parsed) << parsed.error();
    EXPECT_EQ(parsed->header.frame_index, f);
    EXPECT_EQ(parsed->header.palate_contacts, std::stoull(frames_contacts[f].get<std::string>(), nullptr, 16)) << "frame " << f;
    bytes += frames[f].size();
  }
  // Made (the contacts waited for it), the clip's answer gives its bytes.
  const json again = json::parse(api("GET", "/api/v1/clips/" + clip["id"].get<std::string>()).body);
  EXPECT_EQ(again["frames_made"], count);
  EXPECT_EQ(again["frame_bytes"], bytes);
}

TEST_F(ServerTest, AViewerThatTakesFramesAheadGetsThemBundledAtTheirTimesEveryFrameInOrder) {
  // play's ahead_ms (docs/streaming.md, "Frames ahead"): at 60 fps and 70 ms, the frames come 4 to a message, each
  // with how long after the message it is due: every one after the play's first message at least one interval
  // early (a tick writes the 4 slots after it), and none more than 70 ms early.
  json clip = post_clip({{"text", "zhi1 shi4"}, {"fps", 60}});
  const std::size_t count = clip["frame_count"];
  // Made whole first (the contacts route waits for it): a frame the play waited for goes on at a tick, not ahead.
  ASSERT_EQ(api("GET", clip["links"]["contacts"].get<std::string>()).status, 200);
  Viewer v(server().port(), cookie());
  v.send({{"type", "play"}, {"clip", clip["id"]}, {"speed", 1.0}, {"ahead_ms", 70}});
  std::vector<std::uint32_t> indices;
  std::size_t bundles = 0, singles = 0, largest = 0;
  for (;;) {
    bool binary = false;
    beast::error_code ec;
    const std::string m = v.read(binary, ec);
    ASSERT_FALSE(ec) << ec.message();
    if (!binary) {
      const json j = json::parse(m);
      ASSERT_NE(j["type"], "error") << m;
      if (j["type"] == "playing") { EXPECT_EQ(j["ahead_ms"], 70.0); }
      if (j["type"] == "ended") break;
      continue;
    }
    if (!stream::is_bundle(m)) {
      ++singles;
      indices.push_back(stream::parse_frame_message(m)->header.frame_index);
      continue;
    }
    const auto frames = stream::parse_bundle(m);
    ASSERT_TRUE(frames) << frames.error();
    ++bundles;
    largest = std::max(largest, frames->size());
    // The play's first message begins with the frame due at once; a tick's, a frame interval ahead (less how late
    // the tick ran: 5 ms allowed, on a loaded machine).
    if (bundles > 1) {
      EXPECT_GT((*frames)[0].wait_us, 1e6 / 60.0 - 5000) << "bundle " << bundles;
    }
    for (std::size_t i = 0; i < frames->size(); ++i) {
      const auto f = stream::parse_frame_message((*frames)[i].message);
      ASSERT_TRUE(f) << f.error();
      indices.push_back(f->header.frame_index);
      const std::uint32_t wait = (*frames)[i].wait_us;
      EXPECT_LE(wait, 70'000u) << "frame " << f->header.frame_index;
      // The waits are the schedule's, a frame interval apart (the first may be clamped at 0: its tick ran late).
      if (i > 0 && (*frames)[i - 1].wait_us > 0) {
        EXPECT_NEAR(static_cast<double>(wait - (*frames)[i - 1].wait_us), 1e6 / 60.0, 2.0) << "frame " << f->header.frame_index;
      }
    }
  }
  ASSERT_EQ(indices.size(), count);
  for (std::size_t i = 0; i < count; ++i) ASSERT_EQ(indices[i], i);
  // Bundles of 4 but for the clip's last frames and the play's first (the frames up to the clock's next tick: 2 to 5).
  EXPECT_GE(largest, 4u);
  EXPECT_LE(largest, 5u);
  EXPECT_LE(bundles + singles, count / 4 + 3) << bundles << " bundles, " << singles << " single frames";

  // When ahead_ms holds less than two frame intervals (18 frames a second: 1.26), each frame goes alone; ahead_ms
  // out of range is refused, naming it.
  v.send({{"type", "play"}, {"clip", clip["id"]}, {"speed", 0.3}, {"ahead_ms", 70}});
  EXPECT_EQ(v.read_text()["type"], "playing");
  for (int n = 0; n < 3; ++n) {
    bool binary = false;
    beast::error_code ec;
    const std::string m = v.read(binary, ec);
    ASSERT_FALSE(ec) << ec.message();
    ASSERT_TRUE(binary);
    EXPECT_FALSE(stream::is_bundle(m));
    EXPECT_TRUE(stream::parse_frame_message(m)) << "message " << n;
  }
  v.send({{"type", "stop"}});
  EXPECT_EQ(v.read_text()["type"], "stopped");
  for (const json& bad : {json(101), json(-1), json("50")}) {
    v.send({{"type", "play"}, {"clip", clip["id"]}, {"ahead_ms", bad}});
    const json reply = v.read_text();
    EXPECT_EQ(reply["error"], "bad_message") << reply;
    EXPECT_NE(reply["detail"].get<std::string>().find("'ahead_ms'"), std::string::npos) << reply;
  }
}

TEST_F(ServerTest, TwoViewersGetIdenticalFrames) {
  json clip = post_clip({{"text", "a1 o1"}, {"fps", 30}});
  Viewer a(server().port(), cookie()), b(server().port(), cookie());
  const auto fa = play_all(a, clip["id"], 4.0);
  const auto fb = play_all(b, clip["id"], 4.0);
  ASSERT_EQ(fa.size(), clip["frame_count"].get<std::size_t>());
  EXPECT_EQ(fa, fb);
}

TEST_F(ServerTest, AStalledViewerIsCutOffAndDoesNotSlowAnother) {
  json clip = post_clip({{"text", "zhi1 chi1 shi1 ri4 zi1 ci1 si1"}, {"fps", 120}});
  Viewer stalled(server().port(), cookie(), 4096);
  stalled.send({{"type", "play"}, {"clip", clip["id"]}, {"speed", 4.0}, {"loop", true}});
  // The stalled viewer never reads again. Another one plays the whole clip meanwhile, without a gap.
  Viewer healthy(server().port(), cookie());
  const auto frames = play_all(healthy, clip["id"], 1.0);
  ASSERT_EQ(frames.size(), clip["frame_count"].get<std::size_t>());
  for (std::size_t f = 0; f < frames.size(); ++f) ASSERT_EQ(stream::parse_frame_message(frames[f])->header.frame_index, f);
  // The stalled one has lost frames or been closed for lagging (its write pending over --max-lag-ms 600).
  const std::string metrics = api("GET", "/metrics").body;
  auto value = [&metrics](const std::string& name) {
    const auto at = metrics.find("\n" + name + " ");
    return at == std::string::npos ? -1.0 : std::stod(metrics.substr(at + name.size() + 2));
  };
  EXPECT_GT(value("fayin_frames_dropped_total") + value("fayin_viewers_closed_lagging_total"), 0.0) << metrics;
}

// The lagging viewer's close is logged where every event of the server is, as the request lines are (stderr,
// key=value), and never on stdout: stdout is a pipe this test (like a supervisor, or the soak) stops reading after
// the "listening" line, and a server that wrote its events there froze once 64 kB of them filled it.
TEST_F(ServerTest, AViewerClosedForLaggingIsLoggedOnStderrNotStdout) {
  ServerProcess own({"--max-lag-ms", "300"});
  ASSERT_TRUE(own.started()) << own.output();
  const std::string session = sign_in_staff(own, "teacher", "ms.lag");
  const HttpResult made =
      http_request(own.port(), "POST", "/api/v1/clips", json{{"text", "zhi1 chi1 shi1 ri4 zi1 ci1 si1"}, {"fps", 120}}.dump(),
                   "application/json", session_headers(session));
  ASSERT_TRUE(made.status == 201 || made.status == 200) << made.body;
  Viewer stalled(own.port(), session, 4096);
  stalled.send({{"type", "play"}, {"clip", json::parse(made.body)["id"]}, {"speed", 4.0}, {"loop", true}});
  // It never reads again; its writes stay pending past --max-lag-ms and the server closes it (within 20 s here).
  const auto closed = [&] {
    const std::string metrics = http_request(own.port(), "GET", "/metrics").body;
    const auto at = metrics.find("\nfayin_viewers_closed_lagging_total ");
    return at != std::string::npos && std::stod(metrics.substr(at + 36)) > 0;
  };
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (!closed() && std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(std::chrono::milliseconds(200));
  ASSERT_TRUE(closed()) << "the stalled viewer was not closed for lagging";
  EXPECT_EQ(own.stop(), 0);
  EXPECT_NE(own.log().find("level=info event=viewer_closed reason=lagging max_lag_ms=300"), std::string::npos) << own.log();
  EXPECT_EQ(own.output().find("event="), std::string::npos) << "stdout holds only the listening line: " << own.output();
}

TEST_F(ServerTest, ControlMessagesPauseSeekAndRejectNonsense) {
  json clip = post_clip({{"text", "ma1 ma1"}, {"fps", 30}});
  Viewer v(server().port(), cookie());
  v.send({{"type", "play"}, {"clip", "ffffffffffffffff"}});
  EXPECT_EQ(v.read_text()["error"], "clip_not_found");
  v.send({{"type", "dance"}});
  EXPECT_EQ(v.read_text()["error"], "bad_message");
  v.ws().text(true);
  v.ws().write(net::buffer(std::string("{\"type\":")));
  EXPECT_EQ(v.read_text()["error"], "bad_message");
  v.ws().write(net::buffer(std::string(20, '[') + std::string(20, ']')));
  EXPECT_EQ(v.read_text()["error"], "bad_message");
  v.ws().binary(true);
  v.ws().write(net::buffer(std::string("FYFR")));
  EXPECT_EQ(v.read_text()["error"], "bad_message");
  // Seek lands exactly: the keyframe before the target, then deltas up to it.
  v.send({{"type", "play"}, {"clip", clip["id"]}, {"speed", 0.05}});
  EXPECT_EQ(v.read_text()["type"], "playing");
  v.send({{"type", "pause"}});
  v.send({{"type", "seek"}, {"frame", 20}});
  std::vector<std::uint32_t> indices;
  for (int i = 0; i < 40 && (indices.empty() || indices.back() != 20); ++i) {
    bool binary = false;
    beast::error_code ec;
    std::string m = v.read(binary, ec);
    ASSERT_FALSE(ec) << ec.message();
    if (binary) indices.push_back(stream::parse_frame_message(m)->header.frame_index);
  }
  ASSERT_FALSE(indices.empty());
  EXPECT_EQ(indices.back(), 20u);
  const auto from = std::find(indices.begin(), indices.end(),
                              clip["keyframe_interval"].get<std::uint32_t>() * (20 / clip["keyframe_interval"].get<std::uint32_t>()));
  ASSERT_NE(from, indices.end());
  for (auto it = from; it + 1 != indices.end(); ++it) EXPECT_EQ(*(it + 1), *it + 1);
}

TEST_F(ServerTest, OversizedWebSocketMessageClosesTheViewerAndServerLives) {
  Viewer v(server().port(), cookie());
  v.send({{"type", "stop"}});
  EXPECT_EQ(v.read_text()["type"], "stopped");
  v.ws().text(true);
  beast::error_code ec;
  v.ws().write(net::buffer(std::string(200 * 1024, ' ')), ec);
  bool binary = false;
  v.read(binary, ec);
  EXPECT_TRUE(ec) << "the server should close a viewer that sends a message over the limit";
  EXPECT_EQ(api("GET", "/healthz").status, 200);
}

// After a real handshake (101 read), raw bytes as the next WebSocket frame; what comes back until the server
// closes (or 5 s pass).
std::string after_handshake(unsigned short port, const std::string& frame) {
  net::io_context io;
  tcp::socket s(io);
  s.connect(tcp::endpoint(net::ip::make_address("127.0.0.1"), port));
  net::write(s, net::buffer(std::string("GET /api/v1/stream HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\n"
                                        "Connection: Upgrade\r\nSec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n"
                                        "Sec-WebSocket-Version: 13\r\nOrigin: http://127.0.0.1\r\nCookie: ") +
                            cookie() + "\r\n\r\n"));
  std::string head;
  net::read_until(s, net::dynamic_buffer(head), "\r\n\r\n");
  EXPECT_EQ(head.substr(0, 12), "HTTP/1.1 101") << head;
  head.erase(0, head.find("\r\n\r\n") + 4);
  net::write(s, net::buffer(frame));
  std::string got = head;
  beast::error_code ec;
  for (;;) {
    char buf[256];
    std::size_t n = 0;
    bool done = false;
    s.async_read_some(net::buffer(buf), [&](beast::error_code e, std::size_t k) {
      ec = e;
      n = k;
      done = true;
    });
    io.restart();
    io.run_for(std::chrono::seconds(5));
    if (!done) {
      ADD_FAILURE() << "the server did not close the connection within 5 s";
      return got;
    }
    if (ec) return got;
    got.append(buf, n);
  }
}

TEST_F(ServerTest, MalformedWebSocketFramesCloseTheViewerAndServerLives) {
  // An unmasked client frame and a reserved opcode (1002 protocol error), a 64-bit length far over the
  // message limit (1009 too big).
  const std::vector<std::pair<std::string, int>> cases = {{std::string("\x81\x05hello", 7), 1002},
                                                          {std::string("\x83\x80\0\0\0\0", 6), 1002},
                                                          {std::string("\x82\xff\x7f\xff\xff\xff\xff\xff\xff\xff\0\0\0\0", 14), 1009}};
  for (const auto& [frame, code] : cases) {
    const std::string got = after_handshake(server().port(), frame);
    ASSERT_GE(got.size(), 4u) << "no close frame";
    EXPECT_EQ(static_cast<unsigned char>(got[0]), 0x88) << "the server answers with a close frame";
    EXPECT_EQ((static_cast<unsigned char>(got[2]) << 8) | static_cast<unsigned char>(got[3]), code);
  }
  EXPECT_EQ(api("GET", "/healthz").status, 200);
}

TEST(ServeCommand, BadArgumentsExitWithStatus2AndOneLineNamingTheOption) {
  for (const std::vector<std::string>& args :
       std::vector<std::vector<std::string>>{{"--listen", "nonsense"},
                                             {"--listen", "127.0.0.1:99999"},
                                             {"--threads", "0"},
                                             {"--tls-cert", "/nonexistent.pem"},
                                             {"--tls-cert", "/nonexistent.pem", "--tls-key", "/nonexistent.key"},
                                             {"--request-timeout-ms", "-5"},
                                             {"--clip-cache-mb", "0"},
                                             {"--max-queued-frames", "0"},
                                             {"--public-host", "evil example"},
                                             {"--trusted-proxy", "nonsense"},
                                             {"--trusted-proxy", "10.0.0.1:80"},
                                             {"--metrics-token-file", "/nonexistent-token"}})
    expect_serve_refuses(args);
}

// /metrics for a scraper that is not on the machine: a forwarded request is refused without the token and
// answered with it; a token too short to be a secret is refused at start.
TEST(ServeCommand, MetricsAnswerAForwardedRequestOnlyWithTheToken) {
  const auto dir = std::filesystem::temp_directory_path() / ("fayin_metrics_token_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string token = "0123456789abcdef-metrics";
  std::ofstream(dir / "token") << token << "\n";
  std::ofstream(dir / "short") << "short\n";
  {
    ServerProcess s({"--metrics-token-file", (dir / "token").string()});
    ASSERT_TRUE(s.started()) << s.output();
    const Headers forwarded = {{"X-Forwarded-For", "203.0.113.7"}};
    const HttpResult refused = http_request(s.port(), "GET", "/metrics", "", "application/json", forwarded);
    EXPECT_EQ(refused.status, 403);
    EXPECT_NE(refused.body.find("metrics_forbidden"), std::string::npos) << refused.body;
    Headers with_token = forwarded;
    with_token.emplace_back("Authorization", "Bearer " + token);
    const HttpResult answered = http_request(s.port(), "GET", "/metrics", "", "application/json", with_token);
    EXPECT_EQ(answered.status, 200);
    EXPECT_NE(answered.body.find("fayin_requests_total"), std::string::npos);
    with_token.back().second = "Bearer " + token + "x";
    EXPECT_EQ(http_request(s.port(), "GET", "/metrics", "", "application/json", with_token).status, 403);
  }
  expect_serve_refuses({"--metrics-token-file", (dir / "short").string()});
  std::filesystem::remove_all(dir);
}

TEST(ServerShutdown, SigtermClosesViewersWithACloseFrameAndExitsCleanly) {
  ServerProcess s;
  ASSERT_TRUE(s.started()) << s.output();
  Viewer v(s.port(), sign_in_staff(s, "rater", "rater.one"));
  v.send({{"type", "stop"}});
  EXPECT_EQ(v.read_text()["type"], "stopped");
  std::thread stopper([&s] { EXPECT_EQ(s.stop(), 0); });
  bool binary = false;
  beast::error_code ec;
  v.read(binary, ec);
  stopper.join();
  EXPECT_EQ(ec, websocket::error::closed) << ec.message();
  EXPECT_EQ(v.ws().reason().code, websocket::close_code::going_away);
  EXPECT_NE(s.output().find("fayin: stopped"), std::string::npos) << s.output();
}

}  // namespace
}  // namespace fayin::testing
