// Synthesis time per syllable (both models, default timing, default speaker at 100 fps), the front end's
// parse, and espeak-ng's speech for the same text. Run: build/release/bench/fayin_bench
#include <benchmark/benchmark.h>

#include "pipeline/utterance.hpp"
#include "store/default_speaker.hpp"
#include "synth/default_timing.hpp"
#include "synth/synthesize.hpp"
#include "text/front_end.hpp"
#include "text/hanzi.hpp"

namespace {

using namespace fayin;

// N syllables cycling through the paper's Table 1 texts.
std::string paper_text(int n) {
  static const char* const kTexts[] = {"ge1", "ne1", "le1", "ri1", "de1", "qi1", "zi1", "zhi1", "he1", "xi1", "ci1", "chi1", "si1", "shi1"};
  std::string s;
  for (int i = 0; i < n; ++i) s += std::string(i ? " " : "") + kTexts[i % 14];
  return s;
}

void BM_Synthesize(benchmark::State& state, synth::Model model) {
  const synth::Speaker speaker = *store::default_speaker();
  const int syllables = static_cast<int>(state.range(0));
  const auto parsed = text::parse_text(paper_text(syllables));
  const synth::Timeline timeline = synth::default_timeline(*parsed);
  const synth::SynthesisOptions options{model, 100.0, {}};
  for (auto _ : state) {
    auto traj = synth::synthesize(timeline, speaker, options);
    benchmark::DoNotOptimize(traj);
  }
  state.counters["syllables"] = syllables;
  state.counters["per_syllable"] =
      benchmark::Counter(syllables, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK_CAPTURE(BM_Synthesize, cm, synth::Model::cm)->Arg(1)->Arg(4)->Arg(16)->Arg(64)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Synthesize, paper, synth::Model::paper)->Arg(1)->Arg(4)->Arg(16)->Arg(64)->Unit(benchmark::kMicrosecond);

void BM_ParsePinyin(benchmark::State& state) {
  const std::string text = paper_text(64);
  for (auto _ : state) benchmark::DoNotOptimize(text::parse_text(text));
  state.counters["per_syllable"] = benchmark::Counter(64, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_ParsePinyin)->Unit(benchmark::kMicrosecond);

// Reading Unihan's kMandarin (41,419 characters) from Debian's bzip2 file: paid once, on the first Hanzi.
void BM_LoadUnihan(benchmark::State& state) {
  for (auto _ : state) {
    auto dict = text::HanziDictionary::load_unihan();
    if (!dict) state.SkipWithError(dict.error().c_str());
    benchmark::DoNotOptimize(dict);
  }
}
BENCHMARK(BM_LoadUnihan)->Unit(benchmark::kMillisecond)->Iterations(5);

// The whole path `fayin synth` takes: parse, espeak-ng speech + alignment, cm synthesis.
void BM_UtteranceWithEspeak(benchmark::State& state) {
  const synth::Speaker speaker = *store::default_speaker();
  const int syllables = static_cast<int>(state.range(0));
  pipeline::UtteranceRequest request;
  request.text = paper_text(syllables);
  for (auto _ : state) {
    auto u = pipeline::synthesize_utterance(request, speaker);
    if (!u)
      state.SkipWithError(u.error().message.c_str());
    else if (u->timing != pipeline::TimingSource::espeak)
      state.SkipWithError("espeak timing fell back to the table");
    benchmark::DoNotOptimize(u);
  }
  state.counters["per_syllable"] =
      benchmark::Counter(syllables, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_UtteranceWithEspeak)->Arg(2)->Arg(16)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
