#include "ema/evaluate.hpp"

#include <algorithm>
#include <cmath>

#include "synth/dominance.hpp"

namespace fayin::ema {
namespace {

std::vector<double> frame_times(const Recording& r) {
  std::vector<double> t(r.frame_count());
  for (std::size_t f = 0; f < t.size(); ++f) t[f] = r.time_s(f);
  return t;
}

// paper or cm at the recording's frame times: synthesize on a grid at the recording's rate starting at 0,
// then interpolate linearly (exact when frames sit at i / fs).
std::expected<std::vector<synth::Pose>, synth::SynthesisError> predict_closed_form(const Recording& r, const synth::Timeline& timeline,
                                                                                   const synth::Speaker& speaker, synth::Model model,
                                                                                   const synth::CoarticulationParams& params) {
  const double fps = std::min(r.sample_rate_hz, synth::kMaxFps);
  auto traj = synth::synthesize(timeline, speaker, {model, fps, params});
  if (!traj) return std::unexpected(traj.error());
  std::vector<synth::Pose> out;
  for (std::size_t f = 0; f < r.frame_count(); ++f) {
    const double x = std::clamp(r.time_s(f) * fps, 0.0, static_cast<double>(traj->frame_count() - 1));
    const auto i = static_cast<std::size_t>(std::floor(x));
    const std::size_t j = std::min(i + 1, traj->frame_count() - 1);
    const double w = x - static_cast<double>(i);
    out.push_back((1.0 - w) * traj->displacement_mm[i] + w * traj->displacement_mm[j]);
  }
  return out;
}

// The fold of each speech segment of one recording (SegmentSplit).
std::vector<int> segment_folds(const synth::Timeline& timeline, SegmentSplit how) {
  std::vector<int> fold;
  std::map<std::string_view, int> first_fold, tokens;
  for (std::size_t p = 0; p < timeline.phonemes.size(); ++p) {
    if (how == SegmentSplit::alternate) {
      fold.push_back(static_cast<int>(p % 2));
      continue;
    }
    const std::string_view phone = timeline.phonemes[p].phoneme;
    const int first = first_fold.try_emplace(phone, static_cast<int>(first_fold.size() % 2)).first->second;
    fold.push_back((first + tokens[phone]++) % 2);
  }
  return fold;
}

// The fold of each frame: that of the segment it is in or, in a silence, the segment before it (the first
// segment's before any).
std::vector<int> frame_folds(const Recording& r, const synth::Timeline& timeline, const std::vector<int>& segment_fold) {
  std::vector<int> fold(r.frame_count(), 0);
  for (std::size_t f = 0; f < fold.size(); ++f) {
    std::size_t k = 0;
    for (std::size_t p = 0; p < timeline.phonemes.size(); ++p)
      if (timeline.phonemes[p].start_s <= r.time_s(f)) k = p;
    if (!segment_fold.empty()) fold[f] = segment_fold[k];
  }
  return fold;
}

// Whether frame f is inside one of the timeline's speech segments.
bool in_speech(const Recording& r, const synth::Timeline& timeline, std::size_t f) {
  const double t = r.time_s(f);
  return std::ranges::any_of(timeline.phonemes, [t](const synth::TimedPhoneme& p) { return t >= p.start_s && t < p.end_s; });
}

// The RMS over the present sensors' x and z cells of rms (the paper's axes).
double pooled_rms(const synth::Pose& rms, const UtteranceRms& u) {
  double pooled = 0;
  int cells = 0;
  for (int s = 0; s < synth::kSensorCount; ++s) {
    if (!u.present[static_cast<std::size_t>(s)]) continue;
    for (int a : {0, 2}) {
      if (!u.axis_present[static_cast<std::size_t>(a)]) continue;
      pooled += rms(s, a) * rms(s, a);
      ++cells;
    }
  }
  return cells ? std::sqrt(pooled / cells) : 0.0;
}

// eq. 5 over the frames `scored` marks, and over those of them inside a speech segment.
UtteranceRms score(const Recording& r, const synth::Timeline& timeline, const std::vector<synth::Pose>& predicted,
                   const std::vector<synth::Pose>& recorded, const std::vector<bool>& scored) {
  UtteranceRms u;
  u.name = r.name;
  u.present = r.present;
  u.frames = static_cast<std::size_t>(std::ranges::count(scored, true));
  synth::Pose sum = synth::Pose::Zero();
  synth::Pose speech_sum = synth::Pose::Zero();
  for (std::size_t f = 0; f < r.frame_count(); ++f) {
    if (scored[f]) {
      const synth::Pose e = (predicted[f] - recorded[f]).cwiseAbs2();  // eq. 5
      sum += e;
      if (in_speech(r, timeline, f)) {
        speech_sum += e;
        ++u.speech_frames;
      }
    }
    for (int s = 0; s < synth::kSensorCount; ++s)
      for (int a = 0; a < synth::kAxisCount; ++a)
        if (r.present[static_cast<std::size_t>(s)] && r.position_mm[f](s, a) != 0.0) u.axis_present[static_cast<std::size_t>(a)] = true;
  }
  u.rms_mm = (sum / static_cast<double>(std::max<std::size_t>(1, u.frames))).cwiseSqrt();
  u.pooled_mm = pooled_rms(u.rms_mm, u);
  u.speech_pooled_mm = pooled_rms((speech_sum / static_cast<double>(std::max<std::size_t>(1, u.speech_frames))).cwiseSqrt(), u);
  return u;
}

// Which fold each frame and each speech segment of every recording belongs to.
struct Split {
  int fold_count = 0;
  bool by_recording = false;
  std::vector<std::vector<int>> frame_fold;    // per recording, per frame
  std::vector<std::vector<int>> segment_fold;  // per recording, per timeline segment
};

Split split_of(const std::vector<Recording>& recordings, const std::vector<synth::Timeline>& timelines, SegmentSplit how) {
  Split split;
  split.by_recording = recordings.size() >= 2;
  split.fold_count = split.by_recording ? static_cast<int>(recordings.size()) : 2;
  for (std::size_t i = 0; i < recordings.size(); ++i) {
    const int own = static_cast<int>(i);
    if (split.by_recording) {
      split.frame_fold.emplace_back(recordings[i].frame_count(), own);
      split.segment_fold.emplace_back(timelines[i].phonemes.size(), own);
    } else {
      split.segment_fold.push_back(segment_folds(timelines[i], how));
      split.frame_fold.push_back(frame_folds(recordings[i], timelines[i], split.segment_fold.back()));
    }
  }
  return split;
}

// Fold k's speaker and key fractions, from the segments (and, recordings held out, the static frames) of the
// other folds only.
Fold build_fold(const std::vector<Recording>& recordings, const std::vector<synth::Timeline>& timelines, const Split& split, int k,
                const synth::Speaker& speaker) {
  Fold fold;
  fold.speaker = speaker;
  fold.speaker.targets.clear();
  std::map<std::string, std::vector<synth::Pose>, std::less<>> tokens;
  std::map<std::string, std::vector<double>, std::less<>> fractions;
  synth::Pose rest = synth::Pose::Zero();
  std::array<int, synth::kSensorCount> rest_count{};
  for (std::size_t i = 0; i < recordings.size(); ++i) {
    const Recording& r = recordings[i];
    if (split.by_recording && static_cast<int>(i) == k) continue;
    for (int s = 0; s < synth::kSensorCount; ++s) {
      if (!r.present[static_cast<std::size_t>(s)]) continue;
      rest.row(s) += r.static_mm.row(s);
      ++rest_count[static_cast<std::size_t>(s)];
    }
    for (std::size_t p = 0; p < timelines[i].phonemes.size(); ++p) {
      if (split.segment_fold[i][p] == k) continue;
      const synth::TimedPhoneme& seg = timelines[i].phonemes[p];
      tokens[seg.phoneme].push_back(key_displacement(r, seg.key_s));
      fractions[seg.phoneme].push_back((seg.key_s - seg.start_s) / (seg.end_s - seg.start_s));
    }
  }
  if (split.by_recording) {
    for (int s = 0; s < synth::kSensorCount; ++s)
      if (rest_count[static_cast<std::size_t>(s)] > 0) fold.speaker.rest_mm.row(s) = rest.row(s) / rest_count[static_cast<std::size_t>(s)];
  }
  for (const auto& [phone, list] : tokens) {
    const auto known = speaker.targets.find(phone);
    synth::PhonemeTarget t = known == speaker.targets.end() ? synth::PhonemeTarget{} : known->second;
    average_tokens(list, t);
    fold.speaker.targets.emplace(phone, t);
  }
  for (auto& [phone, list] : fractions) fold.key_fraction.emplace(phone, median_key_fraction(std::move(list)));
  return fold;
}

// Recording i's timeline as fold k predicts it: its held-out segments' key times from the fold's key fractions.
synth::Timeline fold_timeline(const synth::Timeline& timeline, const std::vector<int>& segment_fold, int k, const Fold& fold) {
  synth::Timeline out = timeline;
  for (std::size_t p = 0; p < out.phonemes.size(); ++p) {
    if (segment_fold[p] != k) continue;
    synth::TimedPhoneme& seg = out.phonemes[p];
    const auto found = fold.key_fraction.find(seg.phoneme);
    const double fraction = found == fold.key_fraction.end() ? 0.5 : found->second;
    seg.key_s = seg.start_s + fraction * (seg.end_s - seg.start_s);
  }
  return out;
}

// The frames of recording i that belong to segment p: from its start to the next segment's start.
bool in_segment(const Recording& r, const synth::Timeline& timeline, std::size_t p, std::size_t f) {
  const double t = r.time_s(f);
  const double next = p + 1 < timeline.phonemes.size() ? timeline.phonemes[p + 1].start_s : INFINITY;
  return t >= timeline.phonemes[p].start_s && t < std::max(next, timeline.phonemes[p].end_s);
}

// Fold k's timeline and speaker given every segment's own recorded key pose and key time
// (Reference::own_key_poses): each segment is renamed "phone#index" so that its target is its own.
// The dominance is the speaker's (its phone set's critical sensors), also for a phone the fold has no token of.
void use_own_key_poses(const Recording& r, const synth::Timeline& recorded, bool by_recording, const synth::Speaker& speaker,
                       synth::Timeline& timeline, Fold& fold) {
  for (std::size_t p = 0; p < timeline.phonemes.size(); ++p) {
    synth::TimedPhoneme& seg = timeline.phonemes[p];
    const auto known = speaker.targets.find(seg.phoneme);
    synth::PhonemeTarget t = known == speaker.targets.end() ? synth::PhonemeTarget{} : known->second;
    seg.key_s = recorded.phonemes[p].key_s;
    t.displacement_mm = key_displacement(r, seg.key_s);
    if (by_recording) t.displacement_mm += r.static_mm - fold.speaker.rest_mm;  // measured from the fold's rest frame
    for (int s = 0; s < synth::kSensorCount; ++s)
      if (!r.present[static_cast<std::size_t>(s)]) t.displacement_mm.row(s).setZero();
    t.tokens = 1;
    seg.phoneme += "#" + std::to_string(p);
    fold.speaker.targets.insert_or_assign(seg.phoneme, t);
  }
}

}  // namespace

std::string_view to_string(Protocol p) { return p == Protocol::in_sample ? "in-sample" : "held-out"; }

std::string_view to_string(SegmentSplit s) { return s == SegmentSplit::by_phone ? "by-phone" : "alternate"; }

std::string_view to_string(Reference r) {
  switch (r) {
    case Reference::rest: return "rest";
    case Reference::own_key_poses: return "own-key-poses";
    case Reference::none: break;
  }
  return "none";
}

synth::Timeline timeline_of(const Recording& r) {
  synth::Timeline t;
  for (const Segment& s : r.phones) {
    if (std::isnan(s.key_s) || !(s.end_s > s.start_s)) continue;
    synth::TimedPhoneme p;
    p.phoneme = s.label;
    p.start_s = s.start_s;
    p.end_s = s.end_s;
    p.key_s = std::clamp(s.key_s, s.start_s, s.end_s);
    p.syllable = static_cast<int>(t.phonemes.size());
    t.phonemes.push_back(p);
  }
  const double last_frame = r.frame_count() ? r.time_s(r.frame_count() - 1) : 0.0;
  t.duration_s = std::max(last_frame, t.phonemes.empty() ? 0.0 : t.phonemes.back().end_s);
  return t;
}

std::vector<synth::Pose> recorded_displacement(const Recording& r) {
  std::vector<synth::Pose> out;
  out.reserve(r.frame_count());
  for (const synth::Pose& p : r.position_mm) {
    synth::Pose d = p - r.static_mm;
    for (int s = 0; s < synth::kSensorCount; ++s)
      if (!r.present[static_cast<std::size_t>(s)]) d.row(s).setZero();
    out.push_back(d);
  }
  return out;
}

std::expected<Evaluation, synth::SynthesisError> evaluate(const std::vector<Recording>& recordings, const synth::Speaker& speaker,
                                                          synth::Model model, const synth::CoarticulationParams& params, Protocol protocol,
                                                          Reference reference, SegmentSplit segment_split) {
  if (model == synth::Model::fitted && protocol == Protocol::in_sample)
    return std::unexpected(synth::SynthesisError{"fitted is scored held out only: its parameters are learned from the recordings"});
  if (reference != Reference::none && protocol == Protocol::in_sample)
    return std::unexpected(synth::SynthesisError{"a reference is scored held out only, on the held-out folds' frames"});
  if (reference == Reference::own_key_poses && model == synth::Model::fitted)
    return std::unexpected(synth::SynthesisError{"own-key-poses is a reference for paper and cm: fitted solves its own targets"});
  Evaluation ev;
  ev.model = model;
  ev.protocol = protocol;
  ev.reference = reference;
  ev.segment_split = segment_split;
  std::vector<synth::Timeline> timelines;
  std::vector<std::vector<synth::Pose>> recorded;
  std::vector<std::vector<bool>> scored;
  for (const Recording& r : recordings) {
    timelines.push_back(timeline_of(r));
    recorded.push_back(recorded_displacement(r));
    scored.emplace_back(r.frame_count(), true);
    ev.predicted_mm.emplace_back(r.frame_count(), synth::Pose::Zero());
  }
  if (protocol == Protocol::in_sample) {
    ev.split = "none: targets from every segment and each segment's recorded key time (as the paper)";
    ev.timelines = timelines;
    for (std::size_t i = 0; i < recordings.size(); ++i) {
      auto pred = predict_closed_form(recordings[i], timelines[i], speaker, model, params);
      if (!pred) return std::unexpected(synth::SynthesisError{recordings[i].name + ": " + pred.error().message});
      ev.predicted_mm[i] = std::move(*pred);
    }
  } else {
    const Split split = split_of(recordings, timelines, segment_split);
    ev.segment_fold = split.segment_fold;
    ev.split =
        std::string(split.by_recording                         ? "leave-one-recording-out"
                    : segment_split == SegmentSplit::alternate ? "2-fold over alternate speech segments (even-numbered, then "
                                                                 "odd-numbered, held out)"
                                                               : "2-fold by phone (each phone's tokens alternate between the folds)") +
        "; per fold targets" + (split.by_recording ? ", rest frame" : "") +
        " and key fractions from the training segments only; held-out key times from the phone's key fraction" +
        (model == synth::Model::fitted && reference == Reference::none ? "; dominance and targets fitted on the training frames only"
                                                                       : "") +
        (reference == Reference::rest ? "; reference rest: every held-out frame predicted at rest (no movement)" : "") +
        (reference == Reference::own_key_poses
             ? "; reference own-key-poses: in place of these, every segment's target is its own recorded key pose at its own "
               "recorded key time (reads the held-out data on purpose)"
             : "");
    ev.timelines = timelines;
    std::map<std::string, int, std::less<>> unscored_segments;
    for (int k = 0; k < split.fold_count; ++k) {
      Fold fold = build_fold(recordings, timelines, split, k, speaker);
      std::vector<synth::Timeline> fold_timelines;
      for (std::size_t i = 0; i < recordings.size(); ++i) {
        fold_timelines.push_back(fold_timeline(timelines[i], split.segment_fold[i], k, fold));
        for (std::size_t p = 0; p < timelines[i].phonemes.size(); ++p) {
          if (split.segment_fold[i][p] != k) continue;
          // Own key poses keep each segment's recorded key time, the one timelines holds.
          if (reference != Reference::own_key_poses) ev.timelines[i].phonemes[p].key_s = fold_timelines[i].phonemes[p].key_s;
          const std::string& phone = timelines[i].phonemes[p].phoneme;
          if (fold.speaker.targets.contains(phone)) continue;
          ++unscored_segments[phone];
          for (std::size_t f = 0; f < recordings[i].frame_count(); ++f)
            if (in_segment(recordings[i], timelines[i], p, f)) scored[i][f] = false;
        }
      }
      // A held-out phone without a training token has no target: it is left out of the blend (dominance 0, so that
      // its segment follows its neighbours and its neighbours are not pulled towards a made-up target) and not scored.
      for (const auto& [phone, count] : unscored_segments) {
        auto [it, added] = fold.speaker.targets.try_emplace(phone);
        if (added) it->second.dominance.setZero();
      }
      if (reference == Reference::own_key_poses) {
        for (std::size_t i = 0; i < recordings.size(); ++i)
          if (!split.by_recording || static_cast<int>(i) == k)
            use_own_key_poses(recordings[i], timelines[i], split.by_recording, speaker, fold_timelines[i], fold);
      }
      if (model == synth::Model::fitted && reference != Reference::rest) {
        std::vector<synth::FitExample> examples;
        for (std::size_t i = 0; i < recordings.size(); ++i) {
          synth::FitExample ex;
          ex.timeline = fold_timelines[i];
          ex.time_s = frame_times(recordings[i]);
          ex.displacement_mm = recorded[i];
          ex.present = recordings[i].present;
          for (int f : split.frame_fold[i]) ex.weight.push_back(f == k ? 0.0 : 1.0);
          examples.push_back(std::move(ex));
        }
        auto fit = synth::fit_dominance(examples, fold.speaker, params);
        if (!fit) return std::unexpected(fit.error());
        fold.fitted = fit->fitted;
      }
      for (std::size_t i = 0; i < recordings.size(); ++i) {
        if (split.by_recording && static_cast<int>(i) != k) continue;
        std::expected<std::vector<synth::Pose>, synth::SynthesisError> pred =
            std::vector<synth::Pose>(recordings[i].frame_count(), synth::Pose::Zero());  // Reference::rest: the rest frame
        if (reference != Reference::rest)
          pred = model == synth::Model::fitted
                     ? synth::synthesize_fitted_at(fold_timelines[i], fold.speaker, fold.fitted, params, frame_times(recordings[i]))
                     : predict_closed_form(recordings[i], fold_timelines[i], fold.speaker, model, params);
        if (!pred) return std::unexpected(synth::SynthesisError{recordings[i].name + ": " + pred.error().message});
        for (std::size_t f = 0; f < recordings[i].frame_count(); ++f) {
          if (split.frame_fold[i][f] != k) continue;  // held-out frames only
          ev.predicted_mm[i][f] = (*pred)[f];
          // With the recording held out, its displacement is measured from the fold's rest frame.
          if (split.by_recording) recorded[i][f] = recordings[i].position_mm[f] - fold.speaker.rest_mm;
        }
      }
      ev.folds.push_back(std::move(fold));
    }
    for (std::size_t i = 0; i < recordings.size(); ++i) {
      for (std::size_t f = 0; f < recordings[i].frame_count(); ++f) {
        for (int s = 0; s < synth::kSensorCount; ++s)
          if (!recordings[i].present[static_cast<std::size_t>(s)]) recorded[i][f].row(s).setZero();
        if (!scored[i][f]) ++ev.unscored_frames;
      }
    }
    for (const auto& [phone, count] : unscored_segments)
      ev.unscored.push_back(phone + " (" + std::to_string(count) + (count == 1 ? " segment)" : " segments)"));
  }
  ev.cell_min_mm = INFINITY;
  ev.cell_max_mm = 0;
  ev.min_mm = INFINITY;
  for (std::size_t i = 0; i < recordings.size(); ++i) {
    UtteranceRms u = score(recordings[i], timelines[i], ev.predicted_mm[i], recorded[i], scored[i]);
    ev.mean_mm += u.pooled_mm / static_cast<double>(recordings.size());
    ev.speech_mean_mm += u.speech_pooled_mm / static_cast<double>(recordings.size());
    ev.min_mm = std::min(ev.min_mm, u.pooled_mm);
    ev.max_mm = std::max(ev.max_mm, u.pooled_mm);
    for (int s = 0; s < synth::kSensorCount; ++s) {
      if (!u.present[static_cast<std::size_t>(s)]) continue;
      for (int a = 0; a < synth::kAxisCount; ++a) {
        if (!u.axis_present[static_cast<std::size_t>(a)]) continue;
        ev.cell_min_mm = std::min(ev.cell_min_mm, u.rms_mm(s, a));
        ev.cell_max_mm = std::max(ev.cell_max_mm, u.rms_mm(s, a));
      }
    }
    ev.utterances.push_back(u);
  }
  if (recordings.empty()) ev.min_mm = ev.cell_min_mm = 0;
  return ev;
}

std::vector<std::vector<double>> dominance_curves(const Recording& r, const synth::Timeline& timeline, const synth::Speaker& speaker,
                                                  synth::Model model, const synth::FittedDominance* fitted,
                                                  const synth::CoarticulationParams& params, int sensor) {
  std::vector<double> norms;
  for (const synth::TimedPhoneme& p : timeline.phonemes) {
    auto it = speaker.targets.find(p.phoneme);
    const bool per_sensor = params.eq1_scope == synth::Eq1Scope::sensor;
    norms.push_back(it == speaker.targets.end() ? 0.0
                    : per_sensor                ? synth::eq1_sensor_norm(it->second.displacement_mm, sensor, params.eq1_axes)
                                                : synth::eq1_norm(it->second.displacement_mm, params.eq1_axes));
  }
  const std::vector<double> paper_alpha = synth::paper_amplitudes(norms);  // eq. 1
  std::vector<std::vector<double>> out;
  for (std::size_t p = 0; p < timeline.phonemes.size(); ++p) {
    const synth::TimedPhoneme& seg = timeline.phonemes[p];
    auto it = speaker.targets.find(seg.phoneme);
    double alpha = paper_alpha[p];
    double k_before = 1, k_after = 1;
    if (model != synth::Model::paper && it != speaker.targets.end()) alpha = it->second.dominance(sensor);
    if (model == synth::Model::fitted && fitted) {
      if (auto a = fitted->alpha.find(seg.phoneme); a != fitted->alpha.end()) alpha = a->second(sensor);
      k_before = std::exp(fitted->log_rate_before(sensor));
      k_after = std::exp(fitted->log_rate_after(sensor));
    }
    synth::DominanceShape d = synth::make_dominance(alpha, seg.start_s, seg.key_s, seg.end_s, params);  // eqs. 2–3
    d.theta_before *= k_before;
    d.theta_after *= k_after;
    std::vector<double> curve;
    for (std::size_t f = 0; f < r.frame_count(); ++f) curve.push_back(synth::dominance_at(d, r.time_s(f)));
    out.push_back(std::move(curve));
  }
  return out;
}

}  // namespace fayin::ema
