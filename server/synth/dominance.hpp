#pragma once
// Cohen–Massaro dominance functions as the paper's §3.2 prints them (eqs. 1–3).
//
// How the paper's text was read (see docs/synthesis.md):
// - eq. 2 with tau = t_pk - t: tau <= 0 is at and after the key time (uses theta_d), tau > 0 before it
//   (uses theta_g).
// - eq. 3 is printed without the exponent c and with theta_d on both lines; fayin solves
//   alpha * exp(-theta * |dt|^c) = epsilon with the same c as eq. 2 (so that the dominance really is
//   epsilon at the segment's start and end), theta_d from the end t_pe and theta_g from the start t_ps.
// - when alpha <= epsilon eq. 3 has no non-negative solution, and just above epsilon its theta is near 0 (a
//   flat dominance). theta is floored at ln(kMinRateRatio)/|dt|^c: eq. 3 holds exactly for
//   alpha >= kMinRateRatio * epsilon, and below that the dominance falls to alpha / kMinRateRatio at the
//   segment's boundary. The floor is continuous in alpha (the earlier clamp jumped from a flat to a sharp
//   dominance at alpha = epsilon).
#include <optional>
#include <span>
#include <string_view>
#include <vector>

namespace fayin::synth {

// Which axes eq. 1's |R_p| is taken over: the paper synthesizes x and z (its §4: "the up-down (Z) and
// front-back (X) movement"), so xz by default; xyz, fayin's first reading, counts the lateral axis too.
enum class NormAxes { xz, xyz };

// What the paper model's eq. 1 amplitude is taken per: one amplitude per phoneme for every sensor (as the
// paper's eq. 1 prints it), or one per phoneme and sensor from that sensor's displacement alone (the paper's
// Fig. 3 plots "lower-lip Z dominance", a per-sensor curve).
enum class Eq1Scope { phoneme, sensor };

struct CoarticulationParams {
  double c = 2.0;         // eq. 2's exponent; the paper uses 2
  double epsilon = 0.22;  // eq. 3's overlap level at a segment's start and end; the paper uses 0.22
  NormAxes eq1_axes = NormAxes::xz;
  Eq1Scope eq1_scope = Eq1Scope::phoneme;
};

// One phoneme's dominance over time (eq. 2).
struct DominanceShape {
  double alpha = 1.0;         // amplitude: the dominance at the key time
  double key_s = 0.0;         // t_pk
  double theta_before = 0.0;  // theta_g, used for t < t_pk (tau > 0)
  double theta_after = 0.0;   // theta_d, used for t >= t_pk (tau <= 0)
  double c = 2.0;
};

// The least alpha / D(boundary) eq. 3 is solved for (see the header comment): 1.5 leaves the cm model's
// non-critical amplitude 0.35 > 1.5 * 0.22 on eq. 3 itself.
inline constexpr double kMinRateRatio = 1.5;

// Eq. 3: the rate theta for which alpha * exp(-theta * |dt_s|^c) = epsilon, floored as described above.
// A zero-length dt_s gives an infinitely sharp (but finite) rate.
double solve_theta(double alpha, double epsilon, double dt_s, double c);

// Eqs. 2–3: the dominance of a segment [start_s, end_s] peaking at key_s with amplitude alpha.
DominanceShape make_dominance(double alpha, double start_s, double key_s, double end_s, const CoarticulationParams& params);

// Eq. 2: D_p(tau), tau = t_pk - t.
double dominance_at(const DominanceShape& d, double t_s);

// The axes named "xz" or "xyz".
std::optional<NormAxes> parse_norm_axes(std::string_view name);
// The scope named "phoneme" or "sensor".
std::optional<Eq1Scope> parse_eq1_scope(std::string_view name);

// Eq. 1: the paper's amplitudes from the displacement norms |R_p| of a text's phonemes:
// (max|R| - |R_p|) / max|R|, and 1.0 for the phoneme(s) whose norm is the maximum (and for all when every
// norm is zero). Output has one amplitude per input norm.
std::vector<double> paper_amplitudes(std::span<const double> norms_mm);

}  // namespace fayin::synth
