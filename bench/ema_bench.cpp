// EMA import throughput on the long AG501 sweep (../shared/ema/ag501-greek/0021.pos, 5,021 frames x 16
// channels): the .pos reader alone; loading one file (read, map, labels, static and key frames, no store);
// the whole import path of `fayin import` (load, build the speaker, the SQLite transaction into an
// in-memory store); and head correction of every frame with three references.
// Run: build/release/bench/fayin_ema_bench
#include <benchmark/benchmark.h>

#include <filesystem>

#include "ema/carstens_pos.hpp"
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

ema::Manifest manifest() {
  auto bytes = ema::read_file_bytes(kManifest);
  return *ema::parse_manifest(std::string_view(reinterpret_cast<const char*>(bytes->data()), bytes->size()), "ag501-greek.json");
}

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

}  // namespace

BENCHMARK_MAIN();
