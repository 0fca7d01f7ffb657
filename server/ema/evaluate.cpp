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

// The fold of each frame for one recording split into alternate label segments.
std::vector<int> segment_folds(const Recording& r, const synth::Timeline& timeline) {
  std::vector<int> fold(r.frame_count(), 0);
  for (std::size_t f = 0; f < fold.size(); ++f) {
    int k = 0;
    for (std::size_t p = 0; p < timeline.phonemes.size(); ++p)
      if (timeline.phonemes[p].start_s <= r.time_s(f)) k = static_cast<int>(p);
    fold[f] = k % 2;
  }
  return fold;
}

UtteranceRms score(const Recording& r, const std::vector<synth::Pose>& predicted, const std::vector<synth::Pose>& recorded) {
  UtteranceRms u;
  u.name = r.name;
  u.present = r.present;
  u.frames = r.frame_count();
  synth::Pose sum = synth::Pose::Zero();
  for (std::size_t f = 0; f < r.frame_count(); ++f) {
    sum += (predicted[f] - recorded[f]).cwiseAbs2();  // eq. 5
    for (int s = 0; s < synth::kSensorCount; ++s)
      for (int a = 0; a < synth::kAxisCount; ++a)
        if (r.present[static_cast<std::size_t>(s)] && r.position_mm[f](s, a) != 0.0) u.axis_present[static_cast<std::size_t>(a)] = true;
  }
  u.rms_mm = (sum / static_cast<double>(std::max<std::size_t>(1, r.frame_count()))).cwiseSqrt();
  double pooled = 0;
  int cells = 0;
  for (int s = 0; s < synth::kSensorCount; ++s) {
    if (!r.present[static_cast<std::size_t>(s)]) continue;
    for (int a : {0, 2}) {
      if (!u.axis_present[static_cast<std::size_t>(a)]) continue;
      pooled += u.rms_mm(s, a) * u.rms_mm(s, a);
      ++cells;
    }
  }
  u.pooled_mm = cells ? std::sqrt(pooled / cells) : 0.0;
  return u;
}

}  // namespace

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
                                                          synth::Model model, const synth::CoarticulationParams& params) {
  Evaluation ev;
  ev.model = model;
  std::vector<synth::Timeline> timelines;
  std::vector<std::vector<synth::Pose>> recorded;
  for (const Recording& r : recordings) {
    timelines.push_back(timeline_of(r));
    recorded.push_back(recorded_displacement(r));
  }
  if (model != synth::Model::fitted) {
    ev.split = "none: paper and cm have no learned parameters (targets come from the same recordings, as in the paper)";
    for (std::size_t i = 0; i < recordings.size(); ++i) {
      auto pred = predict_closed_form(recordings[i], timelines[i], speaker, model, params);
      if (!pred) return std::unexpected(synth::SynthesisError{recordings[i].name + ": " + pred.error().message});
      ev.predicted_mm.push_back(std::move(*pred));
    }
  } else {
    const bool by_recording = recordings.size() >= 2;
    // Only the dominance parameters are fitted per fold; the targets R_p and the key times were taken at
    // import from every segment, the held-out ones included, and the split says so.
    ev.split =
        std::string(by_recording ? "leave-one-recording-out (dominance fitted on the other recordings)"
                                 : "2-fold over alternate label segments (fitted on even-numbered segments, scored on odd, and back)") +
        "; dominance parameters held out; targets and key times from all segments";
    std::vector<std::vector<int>> folds;
    for (std::size_t i = 0; i < recordings.size(); ++i)
      folds.push_back(by_recording ? std::vector<int>(recordings[i].frame_count(), static_cast<int>(i))
                                   : segment_folds(recordings[i], timelines[i]));
    const int fold_count = by_recording ? static_cast<int>(recordings.size()) : 2;
    for (std::size_t i = 0; i < recordings.size(); ++i) ev.predicted_mm.emplace_back(recordings[i].frame_count(), synth::Pose::Zero());
    for (int k = 0; k < fold_count; ++k) {
      std::vector<synth::FitExample> examples;
      for (std::size_t i = 0; i < recordings.size(); ++i) {
        synth::FitExample ex;
        ex.timeline = timelines[i];
        ex.time_s = frame_times(recordings[i]);
        ex.displacement_mm = recorded[i];
        ex.present = recordings[i].present;
        for (int fold : folds[i]) ex.weight.push_back(fold == k ? 0.0 : 1.0);
        examples.push_back(std::move(ex));
      }
      auto fit = synth::fit_dominance(examples, speaker, params);
      if (!fit) return std::unexpected(fit.error());
      ev.fitted.push_back(fit->fitted);
      for (std::size_t i = 0; i < recordings.size(); ++i) {
        auto pred = synth::synthesize_fitted_at(timelines[i], speaker, fit->fitted, params, examples[i].time_s);
        if (!pred) return std::unexpected(pred.error());
        for (std::size_t f = 0; f < recordings[i].frame_count(); ++f)
          if (folds[i][f] == k) ev.predicted_mm[i][f] = (*pred)[f];  // held-out frames only
      }
    }
  }
  ev.cell_min_mm = INFINITY;
  ev.cell_max_mm = 0;
  ev.min_mm = INFINITY;
  for (std::size_t i = 0; i < recordings.size(); ++i) {
    UtteranceRms u = score(recordings[i], ev.predicted_mm[i], recorded[i]);
    ev.mean_mm += u.pooled_mm / static_cast<double>(recordings.size());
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

std::vector<std::vector<double>> dominance_curves(const Recording& r, const synth::Speaker& speaker, synth::Model model,
                                                  const synth::FittedDominance* fitted, const synth::CoarticulationParams& params,
                                                  int sensor) {
  const synth::Timeline timeline = timeline_of(r);
  std::vector<double> norms;
  for (const synth::TimedPhoneme& p : timeline.phonemes) {
    auto it = speaker.targets.find(p.phoneme);
    norms.push_back(it == speaker.targets.end() ? 0.0 : synth::eq1_norm(it->second.displacement_mm, params.eq1_axes));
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
