#include "api/routes.hpp"

#include "api/auth_routes.hpp"
#include "api/clip_lookup.hpp"
#include "api/json_response.hpp"
#include "api/perception_routes.hpp"
#include "api/records_routes.hpp"
#include "api/render_routes.hpp"
#include "api/report_routes.hpp"
#include "api/room_routes.hpp"
#include "api/route_helpers.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cmath>

#include "deform/control_layout.hpp"
#include "deform/palate_contact.hpp"
#include "embedded.hpp"
#include "http/json_body.hpp"
#include "pipeline/utterance.hpp"
#include "report/trajectory_format.hpp"
#include "store/speakers.hpp"
#include "synth/sensors.hpp"
#include "text/library.hpp"
#include "text/phoneme.hpp"

namespace fayin::api {
namespace {

// A clip's audio and trajectories are served only to a session (cached_clip checks it): a shared cache must not
// keep them for the next person behind the same proxy, the browser may.
constexpr const char* kSessionAssetCache = "private, max-age=86400, immutable";

using nlohmann::json;

ApiResponse bytes_response(std::string content_type, std::string body, std::string cache_control) {
  ApiResponse r;
  r.content_type = std::move(content_type);
  r.body = std::move(body);
  r.headers.emplace_back("Cache-Control", std::move(cache_control));
  return r;
}

ApiResponse clip_error(const stream::ClipError& e) {
  switch (e.kind) {
    case stream::ClipError::Kind::bad_request: return http::error_response(422, "invalid_clip_request", e.message);
    case stream::ClipError::Kind::not_found: return http::error_response(404, "not_found", e.message);
    case stream::ClipError::Kind::failure: break;
  }
  return http::error_response(500, "synthesis_failed", e.message);
}

json pose_json(const synth::Pose& p) {
  json sensors = json::object();
  for (int s = 0; s < synth::kSensorCount; ++s)
    sensors[std::string(synth::articulatory_sensors()[static_cast<std::size_t>(s)].role)] = {p(s, 0), p(s, 1), p(s, 2)};
  return sensors;
}

json layout_json(const stream::HeadModel& h) {
  json parts = json::array();
  for (const stream::StreamPart& p : h.layout.parts)
    parts.push_back({{"part", deform::part_name(p.part)}, {"first_vertex", p.first_vertex}, {"vertex_count", p.vertex_count}});
  json rigid = json::array();
  for (mesh::Part p : h.layout.rigid_parts) rigid.push_back(deform::part_name(p));
  const stream::QuantizationBox& b = h.layout.box;
  return {{"vertex_count", h.layout.vertex_count},
          {"parts", std::move(parts)},
          {"rigid_parts", std::move(rigid)},
          {"jaw_hinge_mm", {h.head.jaw_hinge_mm.x(), h.head.jaw_hinge_mm.y(), h.head.jaw_hinge_mm.z()}},
          {"jaw_axis", {h.head.jaw_axis.x(), h.head.jaw_axis.y(), h.head.jaw_axis.z()}},
          {"box", {{"min_mm", {b.min_mm.x(), b.min_mm.y(), b.min_mm.z()}}, {"step_mm", {b.step_mm.x(), b.step_mm.y(), b.step_mm.z()}}}}};
}

json head_json(const stream::HeadModel& h) {
  return {{"id", h.id},
          {"speaker", h.id},
          {"name", h.head.name},
          {"vertices", h.head.vertex_count()},
          {"glb", "/api/v1/heads/" + h.id + ".glb"},
          {"basis", "/api/v1/heads/" + h.id + "/basis.bin?v=" + h.basis_version},
          {"stream_layout", layout_json(h)}};
}

json clip_json(const stream::Clip& c) {
  json phonemes = json::array();
  for (const synth::TimedPhoneme& p : c.timeline.phonemes)
    phonemes.push_back({{"phoneme", p.phoneme},
                        {"syllable", p.syllable},
                        {"start_ms", p.start_s * 1000.0},
                        {"end_ms", p.end_s * 1000.0},
                        {"key_ms", p.key_s * 1000.0}});
  // Of a clip whose last frames are still being made (an uncached clip's POST answer), not known yet: null.
  json frame_bytes = nullptr;
  if (c.complete()) {
    std::size_t sum = 0;
    for (const auto& f : c.frames) sum += f->size();
    frame_bytes = sum;
  }
  const std::string base = "/api/v1/clips/" + c.id;
  json links = {{"self", base},
                {"trajectories", base + "/trajectories"},
                {"contacts", base + "/contacts"},
                {"head", "/api/v1/heads/" + c.head->id + ".glb"},
                {"basis", "/api/v1/heads/" + c.head->id + "/basis.bin?v=" + c.head->basis_version},
                {"stream", "/api/v1/stream"}};
  if (!c.wav.empty()) links["audio"] = base + "/audio.wav";
  // A recording's clip was not synthesized: no model, rate or timing made it (its labels time it).
  const bool recorded = !c.request.recording.empty();
  return {{"id", c.id},
          {"text", c.text},
          {"source", recorded ? json{{"kind", "recording"}, {"name", c.request.recording}} : json{{"kind", "synthesis"}}},
          {"speaker",
           {{"id", c.request.speaker},
            {"provenance", synth::to_string(c.speaker_provenance)},
            {"estimated", c.speaker_provenance == synth::Provenance::estimate},
            {"note", c.speaker_note}}},
          {"model", recorded ? json(nullptr) : json(synth::to_string(c.request.model))},
          {"rate", recorded ? json(nullptr) : json(c.request.rate)},
          {"fps", c.request.fps},
          {"timing", recorded ? std::string("recording") : std::string(pipeline::to_string(c.timing))},
          {"duration_ms", c.timeline.duration_s * 1000.0},
          {"frame_count", c.frame_count},
          {"keyframe_interval", c.keyframe_interval},
          {"frame_bytes", std::move(frame_bytes)},
          {"frames_made", c.frames_made()},
          {"has_audio", !c.wav.empty()},
          {"syllables", report::syllables_json(c.syllables)},
          {"phonemes", std::move(phonemes)},
          {"head", c.head->id},
          {"layout", layout_json(*c.head)},
          {"warnings", c.warnings},
          {"make_ms", c.make_ms},
          {"links", std::move(links)}};
}

// The fields of a clip request; every error names the field. A clip synthesizes a text or replays one of the
// speaker's imported recordings: exactly one of text and recording.
std::expected<stream::ClipRequest, ApiResponse> clip_request(const json& body) {
  auto bad = [](std::string detail) { return std::unexpected(http::error_response(422, "invalid_clip_request", detail)); };
  if (!body.is_object())
    return bad("body: a JSON object {text, speaker?, model?, rate?, fps?, timing?} or {recording, speaker?, fps?} is expected");
  for (const auto& [key, value] : body.items())
    if (key != "text" && key != "recording" && key != "speaker" && key != "model" && key != "rate" && key != "fps" && key != "timing")
      return bad("body: unknown field '" + key.substr(0, 40) + "'");
  stream::ClipRequest r;
  const bool text = body.contains("text");
  const bool recording = body.contains("recording");
  if (text == recording)
    return bad(text ? "text, recording: give one of them, not both (a text is synthesized, a recording replayed)"
                    : "text, recording: one of them is required (a text to synthesize or an imported recording's name)");
  if (recording) {
    if (!body["recording"].is_string() || body["recording"].get<std::string>().empty())
      return bad("recording: a recording's name (a string, e.g. 'fsew0_001') is expected");
    for (const char* field : {"model", "rate", "timing"})
      if (body.contains(field))
        return bad(std::string(field) + ": not allowed with recording (a recording clip replays the recorded movement at its own times)");
    r.recording = body["recording"].get<std::string>();
  } else {
    if (!body["text"].is_string()) return bad("text: a string is required");
    r.text = body["text"].get<std::string>();
  }
  if (body.contains("speaker")) {
    if (!body["speaker"].is_string()) return bad("speaker: a string (a speaker id) is expected");
    r.speaker = body["speaker"].get<std::string>();
  }
  if (body.contains("model")) {
    if (!body["model"].is_string()) return bad("model: 'paper' or 'cm' is expected");
    auto m = synth::parse_model(body["model"].get<std::string>());
    if (!m) return bad("model: " + m.error());
    r.model = *m;
  }
  if (body.contains("rate")) {
    if (!body["rate"].is_number()) return bad("rate: a number is expected");
    r.rate = body["rate"].get<double>();
  }
  if (body.contains("fps")) {
    if (!body["fps"].is_number()) return bad("fps: a number is expected");
    r.fps = body["fps"].get<double>();
  }
  if (body.contains("timing")) {
    const std::string t = body["timing"].is_string() ? body["timing"].get<std::string>() : "";
    if (t != "espeak" && t != "table") return bad("timing: 'espeak' or 'table' is expected");
    r.timing = t == "espeak" ? pipeline::TimingSource::espeak : pipeline::TimingSource::table;
  }
  return r;
}

class Handlers {
 public:
  explicit Handlers(Services s) : s_(s) {}

  std::expected<std::vector<store::SpeakerSummary>, ApiResponse> speaker_list() {
    std::lock_guard lock(s_.db_mutex);
    auto list = store::list_speakers(s_.db);
    if (!list) return std::unexpected(http::error_response(500, "store_failed", list.error().message));
    return std::move(*list);
  }

  void speakers(const ApiRequest&, Respond respond) {
    auto list = speaker_list();
    if (!list) return respond(list.error());
    json out = json::array();
    for (const store::SpeakerSummary& sp : *list)
      out.push_back({{"id", sp.id},
                     {"name", sp.name},
                     {"provenance", synth::to_string(sp.provenance)},
                     {"estimated", sp.provenance == synth::Provenance::estimate},
                     {"phonemes", sp.phoneme_count}});
    respond(json_response(200, {{"speakers", std::move(out)}}));
  }

  std::expected<synth::Speaker, ApiResponse> speaker(const std::string& id) {
    std::lock_guard lock(s_.db_mutex);
    auto sp = store::load_speaker(s_.db, id);
    if (sp) return *sp;
    if (sp.error().not_found)
      return std::unexpected(http::error_response(404, "not_found", "speaker '" + id.substr(0, 64) + "' not found"));
    return std::unexpected(http::error_response(500, "store_failed", sp.error().message));
  }

  void speaker_detail(const ApiRequest& req, Respond respond) {
    auto sp = speaker(req.params.at("id"));
    if (!sp) return respond(sp.error());
    respond(json_response(
        200, {{"id", sp->id},
              {"name", sp->name},
              {"provenance", synth::to_string(sp->provenance)},
              {"estimated", sp->provenance == synth::Provenance::estimate},
              {"note", report::provenance_note(*sp)},
              {"sources", sp->sources},
              {"rest_mm", pose_json(sp->rest_mm)},
              {"phonemes", sp->targets.size()},
              {"links", {{"targets", "/api/v1/speakers/" + sp->id + "/targets"}, {"head", "/api/v1/heads/" + sp->id + ".glb"}}}}));
  }

  void speaker_targets(const ApiRequest& req, Respond respond) {
    auto sp = speaker(req.params.at("id"));
    if (!sp) return respond(sp.error());
    json targets = json::object();
    for (const auto& [id, t] : sp->targets) {
      json dominance = json::object();
      for (int s = 0; s < synth::kSensorCount; ++s)
        dominance[std::string(synth::articulatory_sensors()[static_cast<std::size_t>(s)].role)] = t.dominance(s);
      targets[id] = {{"displacement_mm", pose_json(t.displacement_mm)},
                     {"dominance", std::move(dominance)},
                     {"tokens", t.tokens},
                     {"provenance", synth::to_string(t.provenance)}};
    }
    respond(json_response(200, {{"speaker", sp->id},
                                {"estimated", sp->provenance == synth::Provenance::estimate},
                                {"note", report::provenance_note(*sp)},
                                {"units", "mm, head frame: x anterior, y left, z up; displacement = key - static"},
                                {"targets", std::move(targets)}}));
  }

  void phonemes(const ApiRequest&, Respond respond) {
    json out = json::array();
    for (const text::Phoneme& p : text::phoneme_inventory())
      out.push_back({{"id", p.id},
                     {"ipa", p.ipa},
                     {"manner", text::to_string(p.manner)},
                     {"aspirated", p.aspirated},
                     {"vowel", p.manner == text::Manner::vowel}});
    json sensors = json::array();
    for (const synth::SensorInfo& s : synth::articulatory_sensors()) sensors.push_back({{"role", s.role}, {"label", s.label}});
    respond(json_response(200, {{"phonemes", std::move(out)}, {"sensors", std::move(sensors)}}));
  }

  void library(const ApiRequest&, Respond respond) {
    json pairs = json::array();
    for (const text::ConfusablePair& p : text::confusable_pairs())
      pairs.push_back({{"id", p.id}, {"a", p.a}, {"b", p.b}, {"contrast", p.contrast}, {"paper_discrimination", p.paper_discrimination}});
    // The library's lists of texts, as JSON arrays of strings.
    const auto strings = [](const auto& list) { return std::vector<std::string_view>(list.begin(), list.end()); };
    json groups = json::array();
    for (const text::TextGroup& g : text::fallible_text_groups())
      groups.push_back({{"id", g.id}, {"name_en", g.name_en}, {"name_zh", g.name_zh}, {"texts", strings(g.texts)}});
    json words = json::array();
    for (const text::CommonWord& w : text::common_words())
      words.push_back({{"text", w.text}, {"hanzi", w.hanzi}, {"english", w.english}, {"contains", strings(w.contains)}});
    respond(json_response(200, {{"pairs", std::move(pairs)}, {"groups", std::move(groups)}, {"words", std::move(words)}}));
  }

  void texts(const ApiRequest& req, Respond respond) {
    auto body = http::parse_json_body(req);
    if (!body) return respond(body.error());
    if (!body->is_object() || !body->contains("text") || !(*body)["text"].is_string())
      return respond(http::error_response(422, "invalid_text_request", "text: a string is required"));
    pipeline::UtteranceRequest u;
    u.text = (*body)["text"].get<std::string>();
    auto parsed = pipeline::parse_utterance(u);
    if (!parsed) return respond(http::error_response(422, "invalid_text", parsed.error().message));
    std::vector<std::string> phonemes;
    for (const text::Syllable& s : parsed->syllables) phonemes.insert(phonemes.end(), s.phonemes.begin(), s.phonemes.end());
    respond(json_response(200, {{"text", u.text}, {"syllables", report::syllables_json(parsed->syllables)}, {"phonemes", phonemes}}));
  }

  void create_clip(const ApiRequest& req, Respond respond) {
    auto body = http::parse_json_body(req);
    if (!body) return respond(body.error());
    auto request = clip_request(*body);
    if (!request) return respond(request.error());
    // Identifying a clip reads the store and making one takes milliseconds: both run on the work queue,
    // never on a network thread (a cache hit waits behind the jobs queued before it).
    const bool taken = s_.work.post([this, r = *request, respond] {
      auto identity = s_.maker.identify(r);
      if (!identity) return respond(clip_error(identity.error()));
      stream::ClipCache::Lookup found = s_.cache.get_or_make(*identity, [this, &r] { return start_clip(r); });
      if (!found.clip) return respond(clip_error(found.clip.error()));
      // Only a cached clip can be played or fetched again: one larger than the whole cache is refused.
      if ((*found.clip)->bytes() > s_.cache.max_bytes())
        return respond(http::error_response(413, "clip_too_large",
                                            fmt::format("text: the clip needs {} bytes, more than the clip cache's {} (--clip-cache-mb); "
                                                        "shorten the text or lower fps",
                                                        (*found.clip)->bytes(), s_.cache.max_bytes())));
      count_clip_lookup(s_.metrics, s_.cache, found.hit);
      ApiResponse res = json_response(found.hit ? 200 : 201, clip_json(**found.clip));
      res.headers.emplace_back("Location", "/api/v1/clips/" + (*found.clip)->id);
      respond(std::move(res));
    });
    if (!taken)
      respond(http::error_response(503, "busy", fmt::format("clips: {} requests are already waiting; try again shortly", kMaxPendingJobs)));
  }

  // Makes a clip's first frames and hands the rest to the frames thread, before the clip can be found in the cache:
  // a job posted there for a clip found (when_complete, at the back) then runs after its last frame is made. The
  // rest goes ahead of the rests still waiting: the newest clip is the one about to be played, and a burst of clips
  // asked for (the bench's 20) would otherwise hold its viewers up for all of theirs. Without that thread (or when
  // its queue is full) every frame is made here.
  stream::ClipCache::Made start_clip(const stream::ClipRequest& r) {
    auto started = s_.maker.start(r);
    if (!started) return std::unexpected(started.error());
    if (!started->finish) return std::move(started->clip);
    const bool posted = s_.frames != nullptr && s_.frames->post_first([finish = started->finish, clip = started->clip, cache = &s_.cache] {
      finish();
      cache->remeasure(clip);
    });
    if (!posted) started->finish();
    return std::move(started->clip);
  }

  // Runs job once every frame of the clip is made: now when they are, else on the frames thread after the making of
  // the rest (start_clip posted it there first). 503 when that queue is full.
  void when_complete(std::shared_ptr<const stream::Clip> clip, Respond respond, std::function<void(const stream::Clip&, Respond)> job) {
    if (clip->complete()) return job(*clip, std::move(respond));
    const bool taken = s_.frames != nullptr && s_.frames->post([clip, respond, job] {
      if (!clip->wait_complete())
        return respond(http::error_response(500, "clip_failed", "clip '" + clip->id + "': making its frames failed"));
      job(*clip, respond);
    });
    if (!taken)
      respond(http::error_response(503, "busy", fmt::format("clips: {} requests are already waiting; try again shortly", kMaxPendingJobs)));
  }

  std::expected<std::shared_ptr<const stream::Clip>, ApiResponse> cached_clip(const ApiRequest& req) {
    return api::cached_clip(s_.cache, req);
  }

  void clip(const ApiRequest& req, Respond respond) {
    auto c = cached_clip(req);
    if (!c) return respond(c.error());
    respond(json_response(200, clip_json(**c)));
  }

  void clip_audio(const ApiRequest& req, Respond respond) {
    auto c = cached_clip(req);
    if (!c) return respond(c.error());
    if ((*c)->wav.empty() && !(*c)->request.recording.empty())
      return respond(http::error_response(404, "no_audio",
                                          "clip '" + (*c)->id + "' is a recording clip and has no audio (recording '" +
                                              (*c)->request.recording.substr(0, 256) + "': the imported EMA has none stored)"));
    if ((*c)->wav.empty())
      return respond(http::error_response(
          404, "no_audio", "clip '" + (*c)->id + "' was timed by the duration table and has no audio (timing 'espeak' has)"));
    respond(bytes_response("audio/wav", (*c)->wav, kSessionAssetCache));
  }

  void clip_trajectories(const ApiRequest& req, Respond respond) {
    auto c = cached_clip(req);
    if (!c) return respond(c.error());
    respond(bytes_response("application/json", (*c)->trajectories_json, kSessionAssetCache));
  }

  // Per frame, the EPG electrodes the tongue touches (deform/palate_contact.hpp): bit i of a frame's 16 hex digits
  // is electrodes[i].
  void clip_contacts(const ApiRequest& req, Respond respond) {
    auto c = cached_clip(req);
    if (!c) return respond(c.error());
    when_complete(std::move(*c), std::move(respond), contacts);
  }

  // The answer of clip_contacts, of a clip whose frames are all made.
  static void contacts(const stream::Clip& clip, Respond respond) {
    json electrodes = json::array();
    for (const deform::Electrode& e : clip.head->binding.epg.electrodes)
      electrodes.push_back(
          {{"row", e.row}, {"column", e.column}, {"x_mm", e.position_mm.x()}, {"y_mm", e.position_mm.y()}, {"z_mm", e.position_mm.z()}});
    json frames = json::array();
    for (std::uint64_t on : clip.palate_contacts) frames.push_back(fmt::format("{:016x}", on));
    respond(json_response(200, {{"clip", clip.id},
                                {"fps", clip.request.fps},
                                {"layout", "reading-62"},
                                {"contact_distance_mm", deform::kContactDistance_mm},
                                {"electrode_radius_mm", deform::kElectrodeRadius_mm},
                                {"electrodes", std::move(electrodes)},
                                {"frames", std::move(frames)},
                                {"provenance", synth::to_string(clip.speaker_provenance)},
                                {"estimated", clip.speaker_provenance == synth::Provenance::estimate}}));
  }

  void heads(const ApiRequest&, Respond respond) {
    auto list = speaker_list();
    if (!list) return respond(list.error());
    json out = json::array();
    for (const store::SpeakerSummary& sp : *list)
      out.push_back({{"id", sp.id}, {"speaker", sp.id}, {"name", "default"}, {"glb", "/api/v1/heads/" + sp.id + ".glb"}});
    respond(json_response(
        200, {{"heads", std::move(out)}, {"note", "one head per speaker: the procedural default head placed on the speaker's rest pose"}}));
  }

  // Binding a speaker's head the first time takes a while (weights): off the network threads.
  enum class HeadAs { description, glb, basis };
  void head(const ApiRequest& req, Respond respond, HeadAs as) {
    const bool taken = s_.work.post([this, id = req.params.at("id"), respond, as] {
      auto h = s_.maker.head(id);
      if (!h && h.error().kind == stream::ClipError::Kind::not_found)
        return respond(http::error_response(404, "not_found", h.error().message));
      if (!h) return respond(http::error_response(500, "head_failed", h.error().message));
      if (as == HeadAs::glb) return respond(bytes_response("model/gltf-binary", *(*h)->glb, "public, max-age=3600"));
      if (as == HeadAs::basis) return respond(bytes_response("application/octet-stream", *(*h)->basis_bin, "public, max-age=3600"));
      respond(json_response(200, head_json(**h)));
    });
    if (!taken) respond(http::error_response(503, "busy", "heads: the work queue is full; try again shortly"));
  }

  void openapi(const ApiRequest&, Respond respond) {
    respond(bytes_response("application/json", std::string(openapi_document()), "no-cache"));
  }

 private:
  Services s_;
};

AuthServices auth_services(const Services& s) { return AuthServices{s.db, s.db_mutex, s.slow_db, s.slow_mutex, s.work, s.failures}; }

}  // namespace

std::string_view openapi_document() {
  for (const EmbeddedFile& f : api_documents())
    if (f.name == "openapi.json") return f.bytes;
  return "{}";
}

void add_routes(http::Router& router, Services services) {
  const AuthServices auth = auth_services(services);
  add_auth_routes(router, auth);
  add_records_routes(router, RecordsServices{auth});
  add_perception_routes(router, PerceptionServices{auth});
  add_room_routes(router, RoomServices{auth, services.rooms});
  const RenderServices render{auth, services.maker, services.cache, services.metrics, services.render};
  add_render_routes(router, render);
  add_report_routes(router, render);
  auto h = std::make_shared<Handlers>(services);
  // Every resource but the API document is for signed-in users of any role (signed_in()); a room's invite
  // session (docs/rooms.md) may use only what the room page needs: the room_page routes.
  const auto any_role = route_adder(router, [auth, h](auto member) { return signed_in(auth, bind_member(h, member)); });
  const auto room_page =
      route_adder(router, [auth, h](auto member) { return signed_in(auth, bind_member(h, member), RoomScope::allowed); });
  const auto head = [h](Handlers::HeadAs as) {
    return [h, as](const ApiRequest& r, Respond respond) { h->head(r, std::move(respond), as); };
  };
  router.add("GET", "/api/v1/openapi.json", "This document", bind_member(h, &Handlers::openapi));
  any_role("GET", "/api/v1/speakers", "List speakers", &Handlers::speakers);
  any_role("GET", "/api/v1/speakers/{id}", "One speaker: provenance and rest pose", &Handlers::speaker_detail);
  any_role("GET", "/api/v1/speakers/{id}/targets", "A speaker's phoneme targets", &Handlers::speaker_targets);
  any_role("GET", "/api/v1/phonemes", "The phoneme inventory and the sensors", &Handlers::phonemes);
  room_page("GET", "/api/v1/library", "The paper's fallible texts and confusable pairs", &Handlers::library);
  any_role("POST", "/api/v1/texts", "Text to syllables and phonemes", &Handlers::texts);
  room_page("POST", "/api/v1/clips", "Synthesize a clip (or find it in the cache)", &Handlers::create_clip);
  room_page("GET", "/api/v1/clips/{id}", "A cached clip's description", &Handlers::clip);
  room_page("GET", "/api/v1/clips/{id}/audio.wav", "A clip's audio", &Handlers::clip_audio);
  room_page("GET", "/api/v1/clips/{id}/trajectories", "A clip's sensor trajectories", &Handlers::clip_trajectories);
  room_page("GET", "/api/v1/clips/{id}/contacts", "A clip's tongue-palate contacts per frame (62-electrode EPG)", &Handlers::clip_contacts);
  room_page("GET", "/api/v1/heads", "List heads", &Handlers::heads);
  router.add("GET", "/api/v1/heads/{id}.glb", "A head's rest mesh as binary glTF",
             signed_in(auth, head(Handlers::HeadAs::glb), RoomScope::allowed));
  router.add("GET", "/api/v1/heads/{id}/basis.bin", "The deformation basis a viewer rebuilds a head's frames in",
             signed_in(auth, head(Handlers::HeadAs::basis), RoomScope::allowed));
  router.add("GET", "/api/v1/heads/{id}", "A head's parts and stream layout",
             signed_in(auth, head(Handlers::HeadAs::description), RoomScope::allowed));
}

}  // namespace fayin::api
