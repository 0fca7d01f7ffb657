// EMA import throughput on the long AG501 sweep (../shared/ema/ag501-greek/0021.pos, 5,021 frames x 16
// channels): the .pos reader alone; loading one file (read, map, labels, static and key frames, no store);
// the whole import path of `fayin import` (load, build the speaker, the SQLite transaction into an
// in-memory store); and head correction of every frame with three references.
// BM_Evaluate/<data set>/<model>: `fayin eval`'s held-out evaluation of each shared data set (0 MOCHA fsew0_001, 1
// Haskins F01, 2 the two AG501 sweeps) by each model (0 paper, 1 cm, 2 fitted), loaded once outside the timing;
// s/recording is the time per recording.
// Run: build/release/bench/fayin_ema_bench
#include <benchmark/benchmark.h>

#include <filesystem>

#include "ema/carstens_pos.hpp"
#include "ema/evaluate.hpp"
#include "ema/head_correction.hpp"
#include "ema/manifest.hpp"
#include "ema/recording.hpp"
#include "store/default_speaker.hpp"
#include "store/recordings.hpp"

namespace {

using namespace fayin;

const std::string kSweep = std::string(FAYIN_SHARED_DIR) + "/ema/ag501-greek/0021.pos";
const std::string kManifest = std::string(FAYIN_SOURCE_DIR) + "/data/manifests/ag501-greek.json";

bool have_sweep(benchmark::State& state) {
  if (std::filesystem::exists(kSweep)) return true;
  state.SkipWithError(("needs " + kSweep).c_str());
  return false;
}

ema::Manifest manifest_at(const std::string& path) {
  auto bytes = ema::read_file_bytes(path);
  return *ema::parse_manifest(std::string_view(reinterpret_cast<const char*>(bytes->data()), bytes->size()), path);
}

ema::Manifest manifest() { return manifest_at(kManifest); }

void BM_ReadAg501(benchmark::State& state) {
  if (!have_sweep(state)) return;
  const auto bytes = *ema::read_file_bytes(kSweep);
  std::size_t frames = 0;
  for (auto _ : state) {
    auto pos = ema::read_ag501_pos(bytes, "0021.pos");
    frames = pos->frame_count();
    benchmark::DoNotOptimize(pos);
  }
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_ReadAg501)->Unit(benchmark::kMillisecond);

void BM_ImportAg501File(benchmark::State& state) {
  if (!have_sweep(state)) return;
  const ema::Manifest m = manifest();
  std::size_t frames = 0;
  for (auto _ : state) {
    auto rec = ema::load_recording(m, kSweep);  // read from disk, map, labels, static + key frames
    if (!rec) {
      state.SkipWithError(rec.error().message.c_str());
      break;
    }
    frames = rec->frame_count();
    benchmark::DoNotOptimize(rec);
  }
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_ImportAg501File)->Unit(benchmark::kMillisecond);

// What `fayin import` does per file, the SQLite write included (an in-memory store, so no fsync).
void BM_ImportAg501IntoStore(benchmark::State& state) {
  if (!have_sweep(state)) return;
  const ema::Manifest m = manifest();
  auto db = fayin::store::open_store(":memory:");
  if (!db) {
    state.SkipWithError(db.error().message.c_str());
    return;
  }
  std::size_t frames = 0;
  for (auto _ : state) {
    auto rec = ema::load_recording(m, kSweep);
    if (!rec) {
      state.SkipWithError(rec.error().message.c_str());
      break;
    }
    frames = rec->frame_count();
    std::vector<ema::Recording> recordings;
    recordings.push_back(std::move(*rec));
    const synth::Speaker speaker = ema::build_speaker("bench", "bench", recordings, m, "bench");
    auto ok = fayin::store::save_imported_speaker(*db, speaker, m.phone_set, recordings, m.description);
    if (!ok) {
      state.SkipWithError(ok.error().message.c_str());
      break;
    }
  }
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_ImportAg501IntoStore)->Unit(benchmark::kMillisecond);

void BM_HeadCorrectAg501(benchmark::State& state) {
  if (!have_sweep(state)) return;
  const ema::Manifest m = manifest();
  auto raw = *ema::read_raw(m, kSweep);
  auto mapped = *ema::map_channels(m, raw, "0021.pos");
  std::vector<ema::ReferencePose> refs(mapped.articulatory.size());
  for (std::size_t f = 0; f < refs.size(); ++f) {
    refs[f].row(0) = raw.find("1")->xyz.row(static_cast<Eigen::Index>(f));
    refs[f].row(1) = raw.find("2")->xyz.row(static_cast<Eigen::Index>(f));
    refs[f].row(2) = 0.5 * (refs[f].row(0) + refs[f].row(1)) + Eigen::RowVector3d(60, 0, 0);
  }
  const ema::ReferencePose target = refs.front();
  for (auto _ : state) {
    auto poses = mapped.articulatory;
    auto r = refs;
    benchmark::DoNotOptimize(ema::head_correct(poses, r, target, "0021.pos"));
  }
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(refs.size()), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_HeadCorrectAg501)->Unit(benchmark::kMillisecond);

struct DataSet {
  const char* manifest;
  std::vector<const char*> files;  // under ../shared/ema
};

const DataSet kDataSets[] = {
    {"mocha-fsew0.json", {"mocha-timit-fsew0/fsew0_001.ema"}},
    {"haskins-f01.json", {"haskins-ieee/F01_B01_S01_R01_N.mat"}},
    {"ag501-greek.json", {"ag501-greek/0021.pos", "ag501-greek/0022.pos"}},
};

void BM_Evaluate(benchmark::State& state) {
  const DataSet& set = kDataSets[state.range(0)];
  const ema::Manifest m = manifest_at(std::string(FAYIN_SOURCE_DIR) + "/data/manifests/" + set.manifest);
  std::vector<ema::Recording> recordings;
  for (const char* file : set.files) {
    const std::string path = std::string(FAYIN_SHARED_DIR) + "/ema/" + file;
    auto rec = ema::load_recording(m, path);
    if (!rec) {
      state.SkipWithError(("needs " + path + ": " + rec.error().message).c_str());
      return;
    }
    recordings.push_back(std::move(*rec));
  }
  const synth::Speaker speaker = ema::build_speaker("bench", "bench", recordings, m, "bench");
  constexpr synth::Model kModels[] = {synth::Model::paper, synth::Model::cm, synth::Model::fitted};
  const synth::Model model = kModels[state.range(1)];
  state.SetLabel(std::string(set.manifest) + " " + std::string(synth::to_string(model)));
  double rms = 0;
  for (auto _ : state) {
    auto ev = ema::evaluate(recordings, speaker, model, {}, ema::Protocol::held_out);
    if (!ev) {
      state.SkipWithError(ev.error().message.c_str());
      break;
    }
    rms = ev->mean_mm;
  }
  state.counters["rms_mm"] = rms;
  state.counters["s/recording"] = benchmark::Counter(static_cast<double>(recordings.size()),
                                                     benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_Evaluate)->ArgsProduct({{0, 1, 2}, {0, 1, 2}})->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
