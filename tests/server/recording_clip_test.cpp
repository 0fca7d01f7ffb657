// Clips of a speaker's recorded movement (POST /api/v1/clips {recording}): a real MOCHA-TIMIT recording is
// imported into a real server's store with `fayin import`, its clip is streamed over the WebSocket, and the
// decoded tongue follows the recording's tongue tip, read here from the file on its own.
#include <gtest/gtest.h>
#include "support/paths.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ema/ema_fixture.hpp"
#include "ema/manifest.hpp"
#include "ema/recording.hpp"
#include "server_process.hpp"
#include "stream/frame_codec.hpp"
#include "stream/wire.hpp"
#include "support/run_command.hpp"
#include "viewer_decode.hpp"
#include "ws_viewer.hpp"

namespace fayin::testing {
namespace {
using nlohmann::json;

ServerProcess& server() { return shared_server(); }

const std::string& cookie() {
  static const std::string c = sign_in_staff(server(), "teacher", "ms.wang");
  return c;
}

HttpResult api(const std::string& method, const std::string& target, const std::string& body = "") {
  return http_request(server().port(), method, target, body, "application/json", session_headers(cookie()));
}

std::string manifest_path() { return std::string(::fayin::testing::source_dir()) + "/data/manifests/mocha-fsew0.json"; }
std::string mocha_file() { return (shared_ema() / "mocha-timit-fsew0" / "fsew0_001.ema").string(); }

// fayin import of fsew0_001 into the running server's store as speaker.
void import_mocha(const std::string& speaker, const std::string& manifest = manifest_path()) {
  const CommandOutput out = run_command(::fayin::testing::fayin_binary(), {"import", "--db", server().db().string(), "--speaker", speaker,
                                                                           "--manifest", manifest, mocha_file()});
  ASSERT_EQ(out.exit_code, 0) << out.out << out.err;
}

// The recording as the importer reads it from the file (not from the server).
ema::Recording read_mocha() {
  auto manifest = ema::parse_manifest(read_file(manifest_path()), "mocha-fsew0.json");
  EXPECT_TRUE(manifest) << manifest.error().message;
  auto r = ema::load_recording(*manifest, mocha_file());
  EXPECT_TRUE(r) << r.error().message;
  return r ? *r : ema::Recording{};
}

// One coordinate of the recording at time t from its first frame, linear between frames.
double recorded_at(const ema::Recording& r, synth::Sensor sensor, int axis, double t) {
  const double u = std::clamp(t * r.sample_rate_hz, 0.0, static_cast<double>(r.frame_count() - 1));
  const auto j = static_cast<std::size_t>(u);
  const std::size_t k = std::min(j + 1, r.frame_count() - 1);
  const double w = u - static_cast<double>(j);
  const auto s = static_cast<int>(sensor);
  return (1.0 - w) * r.position_mm[j](s, axis) + w * r.position_mm[k](s, axis);
}

double correlation(const std::vector<double>& a, const std::vector<double>& b) {
  const double n = static_cast<double>(a.size());
  double ma = 0, mb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ma += a[i] / n;
    mb += b[i] / n;
  }
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  return sab / std::sqrt(saa * sbb);
}

double range_of(const std::vector<double>& v) { return *std::ranges::max_element(v) - *std::ranges::min_element(v); }

TEST(RecordingClip, StreamsTheRecordedTongueTipOnTheSpeakersHead) {
  FAYIN_REQUIRE_SHARED_EMA();
  import_mocha("fsew0");
  const ema::Recording recording = read_mocha();
  ASSERT_EQ(recording.frame_count(), 966u);
  const double fps = 60;
  HttpResult made = api("POST", "/api/v1/clips", json{{"recording", "fsew0_001"}, {"speaker", "fsew0"}, {"fps", fps}}.dump());
  ASSERT_EQ(made.status, 201) << made.body;
  const json clip = json::parse(made.body);
  EXPECT_EQ(clip["source"], json({{"kind", "recording"}, {"name", "fsew0_001"}}));
  EXPECT_EQ(clip["speaker"]["id"], "fsew0");
  EXPECT_FALSE(clip["has_audio"].get<bool>());
  EXPECT_FALSE(clip["links"].contains("audio"));
  EXPECT_TRUE(clip["model"].is_null());
  EXPECT_EQ(clip["timing"], "recording");
  // From the first recorded frame to the last; a frame every 1/fps from 0 to there, as synthesized clips have.
  const double duration_s = static_cast<double>(recording.frame_count() - 1) / recording.sample_rate_hz;
  EXPECT_NEAR(clip["duration_ms"].get<double>(), duration_s * 1000.0, 1e-6);
  const auto frame_count = clip["frame_count"].get<std::size_t>();
  EXPECT_EQ(frame_count, static_cast<std::size_t>(std::floor(duration_s * fps + 1e-9)) + 1);
  // The timeline is the recording's speech labels (fsew0_001.lab without sil and breath), at their times.
  std::vector<std::string> phones;
  for (const json& p : clip["phonemes"]) phones.push_back(p["phoneme"]);
  EXPECT_EQ(phones, (std::vector<std::string>{"dh", "i", "s", "w", "@", "z", "ii", "z", "iy", "f", "@", "r", "uh", "s"}));
  EXPECT_NEAR(clip["phonemes"][0]["start_ms"].get<double>(), 350.0, 1e-6);
  EXPECT_NEAR(clip["phonemes"][0]["end_ms"].get<double>(), 420.0, 1e-6);

  HttpResult again = api("POST", "/api/v1/clips", json{{"recording", "fsew0_001"}, {"speaker", "fsew0"}, {"fps", fps}}.dump());
  EXPECT_EQ(again.status, 200);
  EXPECT_EQ(json::parse(again.body)["id"], clip["id"]);
  const std::string id = clip["id"];
  HttpResult audio = api("GET", "/api/v1/clips/" + id + "/audio.wav");
  EXPECT_EQ(audio.status, 404);
  EXPECT_EQ(json::parse(audio.body)["error"], "no_audio");
  EXPECT_NE(json::parse(audio.body)["detail"].get<std::string>().find("is a recording clip and has no audio"), std::string::npos)
      << audio.body;

  // The trajectories link: the speaker's rest plus the recorded displacement from the recording's static frame;
  // the lip corners MOCHA lacks stay at rest.
  HttpResult traj_res = api("GET", "/api/v1/clips/" + id + "/trajectories");
  ASSERT_EQ(traj_res.status, 200);
  const json traj = json::parse(traj_res.body);
  EXPECT_EQ(traj["source"]["kind"], "recording");
  ASSERT_EQ(traj["frames"].size(), frame_count);
  const json speaker = json::parse(api("GET", "/api/v1/speakers/fsew0").body);
  const auto tt = static_cast<int>(synth::Sensor::tongue_tip);
  const auto corner = static_cast<int>(synth::Sensor::right_lip_corner);
  double worst = 0;
  for (std::size_t i = 0; i < frame_count; ++i) {
    const double t = static_cast<double>(i) / fps;
    const json& pos = traj["frames"][i]["positions_mm"];
    for (int a = 0; a < 3; ++a) {
      const double expected = speaker["rest_mm"]["tongue_tip"][a].get<double>() + recorded_at(recording, synth::Sensor::tongue_tip, a, t) -
                              recording.static_mm(tt, a);
      worst = std::max(worst, std::abs(pos[tt][a].get<double>() - expected));
      EXPECT_NEAR(pos[corner][a].get<double>(), speaker["rest_mm"]["right_lip_corner"][a].get<double>(), 1e-3) << "frame " << i;
    }
  }
  EXPECT_LT(worst, 2e-3) << "tongue tip in the trajectories vs the file, mm";

  // The stream: decode every frame, follow the tongue vertex nearest the tongue-tip sensor at frame 0 (the
  // recording's static stretch), and the jaw angle each frame carries.
  Viewer v(server().port(), cookie());
  // At the clip's own pace: faster, a busy machine's reader falls behind and the server drops deltas (backpressure).
  const std::vector<std::string> frames = play_all(v, id, 1.0);
  ASSERT_EQ(frames.size(), frame_count);
  const json& layout = clip["layout"];
  json tongue;
  for (const json& p : layout["parts"])
    if (p["part"] == "tongue") tongue = p;
  ASSERT_TRUE(tongue.is_object()) << layout.dump();
  const auto first = tongue["first_vertex"].get<std::size_t>();
  const auto count = tongue["vertex_count"].get<std::size_t>();
  const HttpResult basis = api("GET", clip["links"]["basis"].get<std::string>());
  ASSERT_EQ(basis.status, 200) << basis.body;
  const std::vector<std::vector<double>> positions = decoded_positions(layout, basis.body, frames);
  ASSERT_EQ(positions.size(), frames.size());
  std::vector<std::vector<double>> tongue_x(frames.size());  // per frame, per tongue vertex
  std::vector<double> jaw_rad;
  std::size_t landmark = 0;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    auto parsed = stream::parse_frame_message(frames[f]);
    ASSERT_TRUE(parsed) << parsed.error();
    ASSERT_EQ(parsed->header.frame_index, f);
    jaw_rad.push_back(parsed->header.jaw_angle_rad);
    auto position = [&](std::size_t vertex, int a) { return positions[f][(first + vertex) * 3 + static_cast<std::size_t>(a)]; };
    if (f == 0) {
      double best = 1e300;
      for (std::size_t i = 0; i < count; ++i) {
        double d2 = 0;
        for (int a = 0; a < 3; ++a) d2 += std::pow(position(i, a) - speaker["rest_mm"]["tongue_tip"][a].get<double>(), 2);
        if (d2 < best) {
          best = d2;
          landmark = i;
        }
      }
      std::cout << "landmark tongue vertex " << landmark << ", " << std::sqrt(best) << " mm from the tongue-tip sensor at rest\n";
    }
    tongue_x[f].resize(count);
    for (std::size_t i = 0; i < count; ++i) tongue_x[f][i] = position(i, 0);
  }
  std::vector<double> vertex_x, recorded_x, lower_lip_z;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    const double t = static_cast<double>(f) / fps;
    vertex_x.push_back(tongue_x[f][landmark]);
    recorded_x.push_back(recorded_at(recording, synth::Sensor::tongue_tip, 0, t));
    lower_lip_z.push_back(recorded_at(recording, synth::Sensor::lower_lip, 2, t));
  }
  const double r_tongue = correlation(vertex_x, recorded_x);
  const double r_jaw = correlation(jaw_rad, lower_lip_z);
  std::cout << "tongue vertex x vs recorded tongue_tip x over " << frames.size() << " frames: r = " << r_tongue << ", range "
            << range_of(vertex_x) << " mm vs " << range_of(recorded_x) << " mm; jaw angle vs lower_lip z: r = " << r_jaw << "\n";
  EXPECT_GT(r_tongue, 0.9);
  EXPECT_GT(range_of(vertex_x), 0.5 * range_of(recorded_x));
  EXPECT_LT(range_of(vertex_x), 2.0 * range_of(recorded_x));
  // The jaw opens (its angle's sign is the head's) as the lower lip drops: strongly correlated either way.
  EXPECT_GT(std::abs(r_jaw), 0.9);
}

TEST(RecordingClip, ReimportingOtherDataChangesTheClipAndTheSameDataDoesNot) {
  FAYIN_REQUIRE_SHARED_EMA();
  import_mocha("fsew0_again");
  const std::string body = json{{"recording", "fsew0_001"}, {"speaker", "fsew0_again"}, {"fps", 30}}.dump();
  HttpResult a = api("POST", "/api/v1/clips", body);
  ASSERT_EQ(a.status, 201) << a.body;
  import_mocha("fsew0_again");  // the same files give the same rows, the same data, the same clip
  HttpResult same = api("POST", "/api/v1/clips", body);
  EXPECT_EQ(same.status, 200) << same.body;
  EXPECT_EQ(json::parse(same.body)["id"], json::parse(a.body)["id"]);

  // Another static interval: another static frame, other displacements, another clip.
  json manifest = json::parse(read_file(manifest_path()));
  manifest["static_interval_s"] = {0.0, 0.1};
  const std::filesystem::path other = server().dir() / "mocha-static-0.1.json";
  std::ofstream(other) << manifest.dump();
  import_mocha("fsew0_again", other.string());
  HttpResult changed = api("POST", "/api/v1/clips", body);
  EXPECT_EQ(changed.status, 201) << changed.body;
  EXPECT_NE(json::parse(changed.body)["id"], json::parse(a.body)["id"]);
}

TEST(RecordingClip, BadRequestsNameTheField) {
  struct Case {
    json body;
    int status;
    std::string names;
  };
  std::vector<Case> cases = {
      {{{"text", "zhi1"}, {"recording", "fsew0_001"}}, 422, "text, recording"},
      {{{"speaker", "default"}}, 422, "text, recording"},
      {{{"recording", 7}}, 422, "recording"},
      {{{"recording", ""}}, 422, "recording"},
      {{{"recording", "fsew0_001"}, {"model", "cm"}}, 422, "model"},
      {{{"recording", "fsew0_001"}, {"rate", 1}}, 422, "rate"},
      {{{"recording", "fsew0_001"}, {"timing", "table"}}, 422, "timing"},
      {{{"recording", "fsew0_001"}, {"fps", 500}}, 422, "fps"},
      {{{"recording", "fsew0_001"}}, 404, "fsew0_001"},  // the default speaker has no recordings
      {{{"recording", "fsew0_001"}, {"speaker", "nobody"}}, 404, "nobody"},
  };
  if (have_shared_ema()) {
    import_mocha("fsew0_errors");
    cases.push_back({{{"recording", "fsew0_999"}, {"speaker", "fsew0_errors"}}, 404, "fsew0_999"});
  } else {
    std::cout << "needs ../shared/ema (" << ::fayin::testing::shared_dir() << ") for the unknown recording of an imported speaker\n";
  }
  for (const Case& c : cases) {
    HttpResult r = api("POST", "/api/v1/clips", c.body.dump());
    EXPECT_EQ(r.status, c.status) << c.body << " -> " << r.body;
    json j = json::parse(r.body, nullptr, false);
    ASSERT_TRUE(j.is_object()) << r.body;
    EXPECT_NE(j["detail"].get<std::string>().find(c.names), std::string::npos) << c.body << " -> " << r.body;
  }
}

}  // namespace
}  // namespace fayin::testing
