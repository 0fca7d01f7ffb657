#include "stream/clip_maker.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstring>
#include <functional>
#include <sstream>

#include "audio/wav.hpp"
#include "deform/weights_cache.hpp"
#include "ema/evaluate.hpp"
#include "mesh/default_head.hpp"
#include "mesh/gltf.hpp"
#include "report/trajectory_format.hpp"
#include "store/default_speaker.hpp"
#include "store/recordings.hpp"
#include "store/speakers.hpp"
#include "stream/basis.hpp"
#include "stream/frame_maker.hpp"

namespace fayin::stream {
namespace {

// Bumped whenever what a clip's bytes are made of changes (head, layout, codec), so old ids are not reused.
constexpr int kClipFormatVersion = 3;
// Frames made before a clip is shared (start): the first frame is all a viewer is sent at once when it plays
// from the start, and the rest are made (about 0.25 ms each) far faster than they are due (16.7 ms apart at 60 fps).
constexpr std::size_t kFramesBeforeShared = 1;
// Recordings kept read between a request's identify() and make() (and for the next requests of the same one).
constexpr std::size_t kCachedRecordings = 8;

struct Fnv1a {
  std::uint64_t h = 1469598103934665603ull;
  void bytes(const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
  }
  void text(std::string_view s) {
    bytes(s.data(), s.size());
    bytes("\x1f", 1);
  }
  void pose(const synth::Pose& p) { bytes(p.data(), sizeof(double) * static_cast<std::size_t>(p.size())); }
};

std::uint64_t speaker_hash(const synth::Speaker& s) {
  Fnv1a f;
  f.text(s.id);
  f.pose(s.rest_mm);
  for (const auto& [id, t] : s.targets) {
    f.text(id);
    f.pose(t.displacement_mm);
    f.bytes(t.dominance.data(), sizeof(double) * static_cast<std::size_t>(t.dominance.size()));
  }
  return f.h;
}

std::uint64_t rest_hash(const synth::Speaker& s) {
  Fnv1a f;
  f.pose(s.rest_mm);
  return f.h;
}

// Everything of a stored recording that its clip is made of: re-importing other data under the same name
// changes it (re-importing the same files gives the same rows, the same hash and the same clip).
std::uint64_t recording_hash(const ema::Recording& r) {
  Fnv1a f;
  f.text(r.name);
  f.bytes(&r.sample_rate_hz, sizeof r.sample_rate_hz);
  f.bytes(&r.t0_s, sizeof r.t0_s);
  for (bool p : r.present) f.bytes(p ? "1" : "0", 1);
  f.pose(r.static_mm);
  for (const synth::Pose& p : r.position_mm) f.pose(p);
  for (const auto* tier : {&r.phones, &r.words}) {
    for (const ema::Segment& s : *tier) {
      f.text(s.label);
      f.bytes(&s.start_s, sizeof s.start_s);
      f.bytes(&s.end_s, sizeof s.end_s);
      f.bytes(&s.key_s, sizeof s.key_s);
    }
    f.text("");
  }
  return f.h;
}

// From a recording's first frame to its last.
double recording_duration_s(const ema::Recording& r) {
  return r.frame_count() > 1 ? static_cast<double>(r.frame_count() - 1) / r.sample_rate_hz : 0.0;
}

ClipError bad(std::string message) { return {ClipError::Kind::bad_request, std::move(message)}; }

// The pose a speaker's head is built on. A sensor that none of an imported speaker's recordings has gets a
// zero rest row (ema::build_speaker), which would pin its landmark on the upper incisor (the origin) and collapse
// the mouth (MOCHA has no lip corners, Haskins only the left one). A missing lip corner is the other corner
// mirrored about the lips' midsagittal plane when that one was recorded; any other missing sensor is the default
// speaker's, moved by the mean offset of the speaker's recorded sensors of its group (lips, tongue) from the
// default's. No clip moves a sensor that was not recorded, so this shapes only the head at rest.
synth::Pose head_rest_pose(const synth::Speaker& speaker) {
  using S = synth::Sensor;
  auto row = [](S s) { return static_cast<int>(s); };
  std::array<bool, synth::kSensorCount> missing{};
  bool any = false;
  for (int s = 0; s < synth::kSensorCount; ++s) {
    missing[static_cast<std::size_t>(s)] = speaker.rest_mm.row(s).isZero(0.0);
    any = any || missing[static_cast<std::size_t>(s)];
  }
  if (!any) return speaker.rest_mm;
  static const synth::Pose fallback = [] {
    auto d = store::default_speaker();
    return d ? d->rest_mm : synth::Pose::Zero();
  }();
  synth::Pose pose = speaker.rest_mm;
  const auto is_missing = [&](S s) { return missing[static_cast<std::size_t>(row(s))]; };
  const std::vector<std::vector<S>> groups = {{S::upper_lip, S::lower_lip, S::right_lip_corner, S::left_lip_corner},
                                              {S::tongue_tip, S::tongue_body, S::tongue_root}};
  for (const std::vector<S>& group : groups) {
    Eigen::RowVector3d offset = Eigen::RowVector3d::Zero();
    int recorded = 0;
    for (S s : group) {
      if (is_missing(s)) continue;
      offset += speaker.rest_mm.row(row(s)) - fallback.row(row(s));
      ++recorded;
    }
    if (recorded > 0) offset /= static_cast<double>(recorded);
    for (S s : group)
      if (is_missing(s)) pose.row(row(s)) = fallback.row(row(s)) + offset;
  }
  for (const auto& [corner, other] :
       {std::pair{S::right_lip_corner, S::left_lip_corner}, std::pair{S::left_lip_corner, S::right_lip_corner}}) {
    if (!is_missing(corner) || is_missing(other)) continue;
    const double mid_y = 0.5 * (pose(row(S::upper_lip), 1) + pose(row(S::lower_lip), 1));
    pose.row(row(corner)) = speaker.rest_mm.row(row(other));
    pose(row(corner), 1) = 2.0 * mid_y - speaker.rest_mm(row(other), 1);
  }
  return pose;
}

std::expected<void, ClipError> check(const ClipRequest& r) {
  if (!r.text.empty() && !r.recording.empty()) return std::unexpected(bad("text, recording: give one of them, not both"));
  if (r.text.empty() && r.recording.empty()) return std::unexpected(bad("text: empty"));
  if (!(r.fps >= kMinClipFps && r.fps <= kMaxClipFps))
    return std::unexpected(bad(fmt::format("fps: {} is not in [{}, {}]", r.fps, kMinClipFps, kMaxClipFps)));
  if (!r.recording.empty()) return {};  // a recording has its own times: rate, model and timing do not apply
  if (!std::isfinite(r.rate)) return std::unexpected(bad("rate: not a finite number"));
  if (r.model == synth::Model::fitted)
    return std::unexpected(bad("model: 'fitted' needs learned parameters and is only evaluated offline (fayin eval); use paper or cm"));
  return {};
}

pipeline::UtteranceRequest utterance_request(const ClipRequest& r) {
  pipeline::UtteranceRequest u;
  u.text = r.text;
  u.timing = r.timing;
  u.rate = r.rate;
  u.synthesis.model = r.model;
  u.synthesis.fps = r.fps;
  return u;
}

ClipError from_pipeline(const pipeline::PipelineError& e) {
  return {e.bad_input ? ClipError::Kind::bad_request : ClipError::Kind::failure, e.message};
}

}  // namespace

std::expected<std::unique_ptr<ClipMaker>, std::string> ClipMaker::open(const std::filesystem::path& db_path, BindProgress progress) {
  auto db = store::open_store(db_path);
  if (!db) return std::unexpected(db.error().message);
  return std::unique_ptr<ClipMaker>(new ClipMaker(std::move(*db), std::move(progress)));
}

std::int64_t ClipMaker::refresh_locked() {
  // PRAGMA data_version changes when another connection (an import) commits: until then the speakers and
  // recordings read before are still what the store holds, and every request need not read them again.
  std::int64_t version = -1;
  if (auto st = db_.prepare("PRAGMA data_version"); st && st->step().value_or(false)) version = st->integer(0);
  if (version != speakers_version_) {
    speakers_.clear();
    recordings_.clear();
    speakers_version_ = version;
  }
  return version;
}

std::expected<synth::Speaker, ClipError> ClipMaker::load_speaker(std::string_view id) {
  std::lock_guard lock(db_mutex_);
  const std::int64_t version = refresh_locked();
  if (auto it = speakers_.find(id); it != speakers_.end() && version >= 0) return it->second;
  auto s = store::load_speaker(db_, id);
  if (!s)
    return std::unexpected(ClipError{s.error().not_found ? ClipError::Kind::not_found : ClipError::Kind::failure,
                                     s.error().not_found ? "speaker: '" + std::string(id) + "' not found" : s.error().message});
  speakers_.emplace(std::string(id), *s);
  return *s;
}

std::expected<std::shared_ptr<const ClipMaker::StoredRecording>, ClipError> ClipMaker::load_recording(std::string_view speaker_id,
                                                                                                      std::string_view name) {
  std::lock_guard lock(db_mutex_);
  const std::int64_t version = refresh_locked();
  const std::string key = fmt::format("{}\x1f{}", speaker_id, name);
  if (auto it = recordings_.find(key); it != recordings_.end() && version >= 0) return it->second;
  auto r = store::load_recording(db_, speaker_id, name);
  if (!r && r.error().not_found)
    return std::unexpected(
        ClipError{ClipError::Kind::not_found, fmt::format("recording: '{}' is not a recording of speaker '{}' (fayin import stores them)",
                                                          name.substr(0, 256), speaker_id.substr(0, 64))});
  if (!r) return std::unexpected(ClipError{ClipError::Kind::failure, r.error().message});
  auto stored = std::make_shared<StoredRecording>();
  stored->hash = recording_hash(*r);
  stored->recording = std::move(*r);
  if (recordings_.size() >= kCachedRecordings) recordings_.clear();
  recordings_.emplace(key, stored);
  return std::shared_ptr<const StoredRecording>(std::move(stored));
}

namespace {

// The canonical key of a request for this speaker (its rest pose and targets hashed) and the id it gives.
ClipMaker::Identity identity_of(const ClipRequest& r, const synth::Speaker& speaker) {
  ClipMaker::Identity id;
  id.key = fmt::format("v{}\x1f{}\x1f{}\x1f{:016x}\x1f{}\x1f{:.17g}\x1f{:.17g}\x1f{}", kClipFormatVersion, r.text, r.speaker,
                       speaker_hash(speaker), synth::to_string(r.model), r.rate, r.fps, pipeline::to_string(r.timing));
  Fnv1a f;
  f.bytes(id.key.data(), id.key.size());
  id.hash = f.h;
  id.id = fmt::format("{:016x}", id.hash);
  return id;
}

// The key of a recording's clip: the recording's name and data, the speaker's rest pose and targets (its head)
// and the fps. "recording" in the second field keeps it apart from every text's key.
ClipMaker::Identity recording_identity(const ClipRequest& r, const synth::Speaker& speaker, std::uint64_t recording) {
  ClipMaker::Identity id;
  id.key = fmt::format("v{}\x1frecording\x1f{}\x1f{}\x1f{:016x}\x1f{:016x}\x1f{:.17g}", kClipFormatVersion, r.recording, r.speaker,
                       speaker_hash(speaker), recording, r.fps);
  Fnv1a f;
  f.bytes(id.key.data(), id.key.size());
  id.hash = f.h;
  id.id = fmt::format("{:016x}", id.hash);
  return id;
}

std::expected<void, ClipError> check_recording(const ema::Recording& r) {
  if (!(r.sample_rate_hz > 0) || r.frame_count() == 0)
    return std::unexpected(ClipError{ClipError::Kind::failure, "recording '" + r.name + "': no frames or no sample rate in the store"});
  if (recording_duration_s(r) > synth::kMaxDuration_s)
    return std::unexpected(bad(
        fmt::format("recording: '{}' lasts {:.1f} s, more than a clip's {} s", r.name, recording_duration_s(r), synth::kMaxDuration_s)));
  return {};
}

// The recording's sensor displacements from its own static frame at the clip's frame times i / fps (frame 0
// of the recording at 0; linear between the two recorded frames around each time), over the speaker's rest
// pose: what a synthesized clip's trajectories are. Sensors the recording lacks stay at rest.
synth::Trajectories recorded_trajectories(const ema::Recording& r, const synth::Speaker& speaker, double fps) {
  synth::Trajectories out;
  out.fps = fps;
  out.rest_mm = speaker.rest_mm;
  const auto frames = static_cast<std::size_t>(std::floor(recording_duration_s(r) * fps + 1e-9)) + 1;
  const std::size_t last = r.frame_count() - 1;
  out.time_s.reserve(frames);
  out.displacement_mm.reserve(frames);
  for (std::size_t i = 0; i < frames; ++i) {
    const double t = static_cast<double>(i) / fps;
    const double u = t * r.sample_rate_hz;
    const auto j = std::min(static_cast<std::size_t>(std::floor(u)), last);
    const double w = j < last ? u - static_cast<double>(j) : 0.0;
    synth::Pose d = (j < last ? (1.0 - w) * r.position_mm[j] + w * r.position_mm[j + 1] : r.position_mm[j]) - r.static_mm;
    for (int s = 0; s < synth::kSensorCount; ++s)
      if (!r.present[static_cast<std::size_t>(s)]) d.row(s).setZero();
    out.time_s.push_back(t);
    out.displacement_mm.push_back(d);
  }
  return out;
}

// The recording's speech segments (ema::timeline_of, on the labels' clock) on the clip's clock, which starts at
// the recording's first frame, cut to the clip.
synth::Timeline recorded_timeline(const ema::Recording& r, double duration_s) {
  synth::Timeline out;
  out.duration_s = duration_s;
  for (synth::TimedPhoneme p : ema::timeline_of(r).phonemes) {
    p.start_s = std::clamp(p.start_s - r.t0_s, 0.0, duration_s);
    p.end_s = std::clamp(p.end_s - r.t0_s, 0.0, duration_s);
    p.key_s = std::clamp(p.key_s - r.t0_s, p.start_s, p.end_s);
    if (!(p.end_s > p.start_s)) continue;
    p.syllable = static_cast<int>(out.phonemes.size());
    out.phonemes.push_back(std::move(p));
  }
  return out;
}

// The recording's word labels as a line of text; silences have no key frame but words carry none either, so
// only labels of blank space and the usual silence names are left out.
std::string recording_text(const ema::Recording& r) {
  std::string out;
  for (const ema::Segment& w : r.words) {
    if (w.label.empty() || w.label == "sil" || w.label == "sp" || w.label == "#" || w.label.find_first_not_of(" \t") == std::string::npos)
      continue;
    if (!out.empty()) out += ' ';
    out += w.label;
  }
  return out;
}

double thousandths(double v) { return std::round(v * 1000.0) / 1000.0; }

// The trajectories link of a recording's clip: the layout of report::write_json (positions are the speaker's
// rest plus the recorded displacement, as they drive the head), with the recording's own static frame, so that
// positions_mm - rest_mm + static_mm are the recorded positions.
std::string recorded_trajectories_json(const ema::Recording& r, const synth::Speaker& speaker, const synth::Trajectories& traj,
                                       const synth::Timeline& timeline, const std::string& text) {
  using nlohmann::json;
  const auto sensors = synth::articulatory_sensors();
  auto pose = [&](const synth::Pose& p, bool only_present) {
    json out = json::object();
    for (int s = 0; s < synth::kSensorCount; ++s)
      if (!only_present || r.present[static_cast<std::size_t>(s)])
        out[std::string(sensors[static_cast<std::size_t>(s)].role)] = {thousandths(p(s, 0)), thousandths(p(s, 1)), thousandths(p(s, 2))};
    return out;
  };
  json doc;
  doc["source"] = {{"kind", "recording"}, {"name", r.name}};
  doc["text"] = text;
  doc["speaker"] = {{"id", speaker.id},
                    {"name", speaker.name},
                    {"provenance", synth::to_string(speaker.provenance)},
                    {"estimated", speaker.provenance == synth::Provenance::estimate},
                    {"note", report::provenance_note(speaker)}};
  doc["fps"] = traj.fps;
  doc["timing"] = "recording";
  doc["duration_s"] = thousandths(timeline.duration_s);
  doc["units"] = "mm, head frame: x anterior, y left, z up";
  json recorded = json::array();
  for (int s = 0; s < synth::kSensorCount; ++s)
    if (r.present[static_cast<std::size_t>(s)]) recorded.push_back(sensors[static_cast<std::size_t>(s)].role);
  doc["recording"] = {{"name", r.name},
                      {"source", r.source},
                      {"sample_rate_hz", r.sample_rate_hz},
                      {"frame_count", r.frame_count()},
                      {"static_interval_s", r.static_interval_s},
                      {"static_mm", pose(r.static_mm, true)},
                      {"recorded_sensors", std::move(recorded)},
                      {"note",
                       "positions_mm are rest_mm plus the recorded displacement from static_mm, linearly resampled to "
                       "fps; sensors not recorded stay at rest"}};
  doc["rest_mm"] = pose(traj.rest_mm, false);
  json phones = json::array();
  for (const synth::TimedPhoneme& p : timeline.phonemes)
    phones.push_back({{"phoneme", p.phoneme},
                      {"start_s", thousandths(p.start_s)},
                      {"end_s", thousandths(p.end_s)},
                      {"key_s", thousandths(p.key_s)},
                      {"syllable", p.syllable}});
  doc["timeline"] = std::move(phones);
  json roles = json::array();
  for (const synth::SensorInfo& s : sensors) roles.push_back({{"role", s.role}, {"label", s.label}});
  doc["sensors"] = std::move(roles);
  doc["warnings"] = json::array();
  // Frames after the header fields, as report::write_json does, so a long clip is never one JSON tree.
  std::string out = doc.dump();
  out.pop_back();  // the closing brace
  out += ",\"frames\":[";
  std::size_t k = 0;
  for (std::size_t i = 0; i < traj.frame_count(); ++i) {
    const double t = traj.time_s[i];
    while (k < timeline.phonemes.size() && timeline.phonemes[k].end_s <= t) ++k;
    const bool inside = k < timeline.phonemes.size() && timeline.phonemes[k].start_s <= t;
    const synth::Pose pos = traj.position_mm(i);
    out += fmt::format(R"({}{{"t":{},"phoneme":{},"positions_mm":[)", i ? "," : "", thousandths(t),
                       json(inside ? timeline.phonemes[k].phoneme : std::string("sil")).dump());
    for (int s = 0; s < synth::kSensorCount; ++s)
      out += fmt::format("{}[{},{},{}]", s ? "," : "", thousandths(pos(s, 0)), thousandths(pos(s, 1)), thousandths(pos(s, 2)));
    out += "]}";
  }
  out += "]}\n";
  return out;
}

}  // namespace

std::expected<ClipMaker::Identity, ClipError> ClipMaker::identify(const ClipRequest& r) {
  if (auto ok = check(r); !ok) return std::unexpected(ok.error());
  auto speaker = load_speaker(r.speaker);
  if (!speaker) return std::unexpected(speaker.error());
  if (r.recording.empty()) return identity_of(r, *speaker);
  auto stored = load_recording(r.speaker, r.recording);
  if (!stored) return std::unexpected(stored.error());
  if (auto ok = check_recording((*stored)->recording); !ok) return std::unexpected(ok.error());
  return recording_identity(r, *speaker, (*stored)->hash);
}

std::expected<std::shared_ptr<const HeadModel>, ClipError> ClipMaker::head(std::string_view speaker_id) {
  auto speaker = load_speaker(speaker_id);
  if (!speaker) return std::unexpected(speaker.error());
  return head_for(*speaker);
}

std::expected<std::shared_ptr<const HeadModel>, ClipError> ClipMaker::head_for(const synth::Speaker& speaker) {
  std::lock_guard lock(heads_mutex_);
  const std::uint64_t hash = rest_hash(speaker);
  if (auto it = heads_.find(speaker.id); it != heads_.end() && it->second->rest_hash == hash) return it->second;
  auto model = std::make_shared<HeadModel>();
  model->id = speaker.id;
  model->rest_hash = hash;
  model->head = mesh::default_head(head_rest_pose(speaker));
  std::expected<deform::HeadBinding, deform::BindError> binding;
  {
    std::lock_guard db_lock(db_mutex_);
    deform::WeightsCache cache(db_);
    deform::BindOptions options;
    options.cache = &cache;
    options.progress = progress_;
    binding = deform::bind_head(model->head, options);
  }
  if (!binding) return std::unexpected(ClipError{ClipError::Kind::failure, "head '" + speaker.id + "': " + binding.error().message});
  model->binding = std::move(*binding);
  model->layout = stream_layout(model->head, model->binding);
  model->glb = std::make_shared<const std::string>(mesh::write_glb(model->head));
  auto basis = std::make_shared<const StreamBasis>(stream_basis(model->head, model->binding, model->layout));
  model->basis_bin = std::make_shared<const std::string>(basis_bytes(*basis));
  Fnv1a basis_hash;
  basis_hash.bytes(model->basis_bin->data(), model->basis_bin->size());
  model->basis_version = fmt::format("{:016x}", basis_hash.h);
  model->basis = std::move(basis);
  heads_[speaker.id] = model;
  return std::shared_ptr<const HeadModel>(model);
}

namespace {

std::size_t keyframe_interval(double fps) {
  return std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(kKeyframeInterval_s * fps)));
}

// Makes the clip's first frames now and gives the making of the rest, which ends when the last frame is published.
ClipMaker::Started first_frames(std::shared_ptr<Clip> clip, std::vector<deform::FrameInput> inputs,
                                std::chrono::steady_clock::time_point start) {
  auto maker = std::make_shared<FrameMaker>(clip, std::move(inputs));
  maker->make_until(kFramesBeforeShared);
  clip->make_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  ClipMaker::Started started{std::move(clip), {}};
  if (maker->made() < maker->frame_count()) started.finish = [maker] { maker->make_all(); };
  return started;
}

}  // namespace

std::expected<ClipMaker::Started, ClipError> ClipMaker::start_recorded(const ClipRequest& r) {
  const auto start = std::chrono::steady_clock::now();
  auto speaker = load_speaker(r.speaker);
  if (!speaker) return std::unexpected(speaker.error());
  auto stored = load_recording(r.speaker, r.recording);
  if (!stored) return std::unexpected(stored.error());
  const ema::Recording& recording = (*stored)->recording;
  if (auto ok = check_recording(recording); !ok) return std::unexpected(ok.error());
  const Identity identity = recording_identity(r, *speaker, (*stored)->hash);
  auto head = head_for(*speaker);
  if (!head) return std::unexpected(head.error());
  const synth::Trajectories trajectories = recorded_trajectories(recording, *speaker, r.fps);
  const synth::Timeline timeline = recorded_timeline(recording, recording_duration_s(recording));

  auto clip = std::make_shared<Clip>();
  clip->id = identity.id;
  clip->key_hash = identity.hash;
  clip->key = identity.key;
  clip->request = r;
  clip->text = recording_text(recording);
  clip->speaker_provenance = speaker->provenance;
  clip->speaker_note = report::provenance_note(*speaker);
  clip->head = *head;
  clip->timeline = timeline;
  clip->keyframe_interval = keyframe_interval(r.fps);
  clip->trajectories_json = recorded_trajectories_json(recording, *speaker, trajectories, timeline, clip->text);
  // The velum has no sensor: it follows the recording's labels by the rule synthesized clips use. The jaw follows
  // the recorded lower lip alone.
  return first_frames(std::move(clip), deform::frame_inputs(trajectories, timeline, deform::JawFloor::off), start);
}

std::expected<ClipMaker::Started, ClipError> ClipMaker::start(const ClipRequest& r) {
  const auto start = std::chrono::steady_clock::now();
  if (auto ok = check(r); !ok) return std::unexpected(ok.error());
  if (!r.recording.empty()) return start_recorded(r);
  auto speaker = load_speaker(r.speaker);
  if (!speaker) return std::unexpected(speaker.error());
  const Identity identity = identity_of(r, *speaker);
  const pipeline::UtteranceRequest request = utterance_request(r);
  auto parsed = pipeline::parse_utterance(request);
  if (!parsed) return std::unexpected(from_pipeline(parsed.error()));
  auto head = head_for(*speaker);
  if (!head) return std::unexpected(head.error());
  auto utterance = pipeline::synthesize_utterance(request, std::move(*parsed), *speaker);
  if (!utterance) return std::unexpected(from_pipeline(utterance.error()));

  auto clip = std::make_shared<Clip>();
  clip->id = identity.id;
  clip->key_hash = identity.hash;
  clip->key = identity.key;
  clip->request = r;
  clip->text = r.text;
  clip->speaker_provenance = speaker->provenance;
  clip->speaker_note = report::provenance_note(*speaker);
  clip->head = *head;
  clip->syllables = utterance->syllables;
  clip->timeline = utterance->timeline;
  clip->timing = utterance->timing;
  clip->warnings = utterance->warnings;
  clip->keyframe_interval = keyframe_interval(r.fps);
  if (utterance->audio) clip->wav = audio::encode_wav(*utterance->audio);
  {
    std::ostringstream json;
    report::write_json(json, report::TrajectoryReport{*utterance, *speaker, r.text, r.model});
    clip->trajectories_json = std::move(json).str();
  }

  return first_frames(std::move(clip),
                      deform::frame_inputs(utterance->trajectories, utterance->timeline, deform::jaw_floor_for(speaker->provenance)),
                      start);
}

std::expected<std::shared_ptr<const Clip>, ClipError> ClipMaker::make(const ClipRequest& r) {
  auto started = start(r);
  if (!started) return std::unexpected(started.error());
  if (started->finish) started->finish();
  return std::move(started->clip);
}

}  // namespace fayin::stream
