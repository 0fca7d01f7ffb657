// The fitted model (synth/fitted.hpp) on synthetic recordings, without ../shared: what it learns when the truth
// is known.
#include "synth/fitted.hpp"

#include <gtest/gtest.h>

#include <iostream>
#include <span>

namespace fayin::synth {
namespace {

// The fitted model learns the targets with the dominance: trajectories made from true targets T* under the
// defaults, and a speaker whose R_p are undershot key frames (0.6 T*, as where a neighbour's dominance reaches
// the key frame), fit back to targets much nearer T* than R_p, and to a lower training error.
TEST(Fitted, LearnsTheTargetsAKeyFrameUndershoots) {
  const int tip = static_cast<int>(Sensor::tongue_tip);
  Speaker truth;
  truth.targets["a"].displacement_mm(tip, 2) = 8.0;
  truth.targets["a"].displacement_mm(tip, 0) = -3.0;
  truth.targets["b"].displacement_mm(tip, 2) = -5.0;
  Timeline t;
  t.phonemes = {{"a", 0.1, 0.2, 0.15, 0}, {"b", 0.2, 0.3, 0.25, 1}, {"a", 0.3, 0.4, 0.35, 2}, {"b", 0.4, 0.5, 0.45, 3}};
  t.duration_s = 0.6;
  FitExample ex;
  ex.timeline = t;
  for (int f = 0; f < 120; ++f) ex.time_s.push_back(f / 200.0);
  auto recorded = synthesize_fitted_at(t, truth, {}, {}, ex.time_s);
  ASSERT_TRUE(recorded);
  ex.displacement_mm = *recorded;
  ex.weight.assign(ex.time_s.size(), 1.0);
  ex.present.fill(false);
  ex.present[static_cast<std::size_t>(tip)] = true;
  Speaker undershot = truth;
  for (auto& [phone, target] : undershot.targets) target.displacement_mm *= 0.6;
  auto fit = fit_dominance(std::span(&ex, 1), undershot, {});
  ASSERT_TRUE(fit) << fit.error().message;
  ASSERT_EQ(fit->fitted.target_mm.size(), 2u);
  for (const auto& [phone, target] : truth.targets) {
    const double before = (undershot.targets.at(phone).displacement_mm.row(tip) - target.displacement_mm.row(tip)).norm();
    const double after = (fit->fitted.target_mm.at(phone).row(tip) - target.displacement_mm.row(tip)).norm();
    std::cout << "[ info ] " << phone << ": target error " << before << " mm as R_p, " << after << " mm fitted\n";
    EXPECT_LT(after, 0.35 * before) << phone;
  }
  EXPECT_LT(fit->training_rms_after_mm, 0.35 * fit->training_rms_before_mm);
}

}  // namespace
}  // namespace fayin::synth
