#include "stream/clip_maker.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <functional>
#include <sstream>
#include <thread>

#include "deform/weights_cache.hpp"
#include "mesh/default_head.hpp"
#include "mesh/gltf.hpp"
#include "report/trajectory_format.hpp"
#include "store/default_speaker.hpp"
#include "store/speakers.hpp"
#include "stream/frame_codec.hpp"
#include "stream/wire.hpp"

namespace fayin::stream {
namespace {

// Bumped whenever what a clip's bytes are made of changes (head, layout, codec), so old ids are not reused.
constexpr int kClipFormatVersion = 1;
// Threads that deform and encode one clip's frames; this machine has 2 cores.
constexpr std::size_t kMakeThreads = 2;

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

ClipError bad(std::string message) { return {ClipError::Kind::bad_request, std::move(message)}; }

std::expected<void, ClipError> check(const ClipRequest& r) {
  if (r.text.empty()) return std::unexpected(bad("text: empty"));
  if (!(r.fps >= kMinClipFps && r.fps <= kMaxClipFps))
    return std::unexpected(bad(fmt::format("fps: {} is not in [{}, {}]", r.fps, kMinClipFps, kMaxClipFps)));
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

std::expected<std::unique_ptr<ClipMaker>, std::string> ClipMaker::open(const std::filesystem::path& db_path,
                                                                      BindProgress progress) {
  auto db = store::open_store(db_path);
  if (!db) return std::unexpected(db.error().message);
  return std::unique_ptr<ClipMaker>(new ClipMaker(std::move(*db), std::move(progress)));
}

std::expected<synth::Speaker, ClipError> ClipMaker::load_speaker(std::string_view id) {
  std::lock_guard lock(db_mutex_);
  // PRAGMA data_version changes when another connection (an import) commits: until then the speakers read
  // before are still what the store holds, and every request need not read its targets again.
  std::int64_t version = -1;
  if (auto st = db_.prepare("PRAGMA data_version"); st && st->step().value_or(false)) version = st->integer(0);
  if (version != speakers_version_) {
    speakers_.clear();
    speakers_version_ = version;
  }
  if (auto it = speakers_.find(id); it != speakers_.end() && version >= 0) return it->second;
  auto s = store::load_speaker(db_, id);
  if (!s) return std::unexpected(ClipError{s.error().not_found ? ClipError::Kind::not_found : ClipError::Kind::failure,
                                           s.error().not_found ? "speaker: '" + std::string(id) + "' not found" : s.error().message});
  speakers_.emplace(std::string(id), *s);
  return *s;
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

}  // namespace

std::expected<ClipMaker::Identity, ClipError> ClipMaker::identify(const ClipRequest& r) {
  if (auto ok = check(r); !ok) return std::unexpected(ok.error());
  auto speaker = load_speaker(r.speaker);
  if (!speaker) return std::unexpected(speaker.error());
  return identity_of(r, *speaker);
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
  model->head = mesh::default_head(speaker.rest_mm);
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
  heads_[speaker.id] = model;
  return std::shared_ptr<const HeadModel>(model);
}

std::expected<std::shared_ptr<const Clip>, ClipError> ClipMaker::make(const ClipRequest& r) {
  const auto start = std::chrono::steady_clock::now();
  if (auto ok = check(r); !ok) return std::unexpected(ok.error());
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
  clip->speaker_provenance = speaker->provenance;
  clip->speaker_note = report::provenance_note(*speaker);
  clip->head = *head;
  clip->syllables = utterance->syllables;
  clip->timeline = utterance->timeline;
  clip->timing = utterance->timing;
  clip->warnings = utterance->warnings;
  clip->keyframe_interval = std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(kKeyframeInterval_s * r.fps)));
  if (utterance->audio) clip->wav = speech::encode_wav(*utterance->audio);
  {
    std::ostringstream json;
    report::write_json(json, report::TrajectoryReport{*utterance, *speaker, r.text, r.model});
    clip->trajectories_json = std::move(json).str();
  }

  const HeadModel& model = **head;
  const std::vector<deform::FrameInput> inputs = deform::frame_inputs(utterance->trajectories, utterance->timeline);
  clip->frame_count = inputs.size();
  clip->frames.resize(inputs.size());
  std::vector<float> jaw_angle_rad(inputs.size());  // from the deform pass to the encode pass
  // Two passes over the frames, each split across kMakeThreads threads (interleaved, so they stay balanced):
  // deform and quantize every frame, then encode each as a keyframe or as a delta from the codes before it.
  const std::size_t count = inputs.size();
  std::vector<std::vector<std::uint16_t>> codes(count);
  // step(frame, thread): thread indexes per-thread scratch.
  auto in_parallel = [count](const std::function<void(std::size_t, std::size_t)>& step) {
    const std::size_t threads = std::min<std::size_t>(kMakeThreads, std::max<std::size_t>(count, 1));
    auto run = [&step, count, threads](std::size_t first) {
      for (std::size_t i = first; i < count; i += threads) step(i, first);
    };
    std::vector<std::thread> helpers;
    for (std::size_t t = 1; t < threads; ++t) helpers.emplace_back(run, t);
    run(0);
    for (std::thread& h : helpers) h.join();
  };
  std::vector<deform::HeadFrame> scratch(kMakeThreads);
  in_parallel([&](std::size_t i, std::size_t thread) {
    deform::HeadFrame& frame = scratch[thread];
    deform::deform_head(model.head, model.binding, inputs[i], frame);
    quantize_frame(frame, model.layout, codes[i]);
    jaw_angle_rad[i] = static_cast<float>(frame.jaw_angle_rad);
  });
  in_parallel([&](std::size_t i, std::size_t) {
    FrameHeader header;
    header.flags = static_cast<std::uint8_t>((clip->is_keyframe(i) ? kFlagKeyframe : 0) | (i + 1 == count ? kFlagLastFrame : 0));
    header.clip_key = clip->key_hash;
    header.frame_index = static_cast<std::uint32_t>(i);
    header.time_us = clip->time_us(i);
    header.jaw_angle_rad = jaw_angle_rad[i];
    header.vertex_count = model.layout.vertex_count;
    const std::string payload = clip->is_keyframe(i) ? encode_keyframe(codes[i]) : encode_delta(codes[i], codes[i - 1]);
    clip->frames[i] = std::make_shared<const std::string>(frame_message(header, payload));
  });
  clip->make_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return std::shared_ptr<const Clip>(std::move(clip));
}

}  // namespace fayin::stream
