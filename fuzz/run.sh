#!/usr/bin/env bash
# Builds the fuzz preset (clang, libFuzzer, ASan + UBSan) when needed and runs every harness for a bounded time
# over a copy of its seed corpus (fuzz/corpus/<name>; the committed corpus never grows here):
#   fuzz/run.sh [SECONDS_PER_HARNESS [HARNESS...]]      (default 20 s, every harness)
# FAYIN_FUZZ_JOBS harnesses run at once (default: one per core).
# Prints per harness the executions, exec/s, coverage (cov: edges, ft: features) and the result; exits non-zero
# when any harness found a crash, leak, timeout or out-of-memory, whose input is left in
# build/fuzz/crashes/<name>/ (replay: build/fuzz/fuzz/<name>_fuzz <that file>).
set -euo pipefail

seconds=${1:-20}
shift || true
root=$(cd "$(dirname "$0")/.." && pwd)
build=$root/build/fuzz
cd "$root"

# mview is fuzzed with the others since the MAT walk before libmatio (server/ema/mat_check.hpp) bounds what
# libmatio allocates by the bytes a file really holds (docs/reliability.md, Fuzzing).
all=(pos est mview labels ema_manifest obj glb head_manifest text cedict phrases json_body http_request room_message frame wav)
harnesses=("${@:-${all[@]}}")
declare -A dict=([pos]=pos [est]=est [labels]=labels [ema_manifest]=json [obj]=obj [glb]=glb [head_manifest]=json
                 [text]=text [cedict]=json [phrases]=json [json_body]=json [http_request]=http [room_message]=json [frame]=frame [wav]=wav)

[[ -f $build/build.ninja ]] || nice -n 5 cmake --preset fuzz >/dev/null
nice -n 5 cmake --build --preset fuzz

run_dir=$build/run
rm -rf "$run_dir"
mkdir -p "$run_dir" "$build/crashes"
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:strict_string_checks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
# Symbolized stacks: the sanitizers look for llvm-symbolizer, which Debian installs as llvm-symbolizer-NN.
for symbolizer in llvm-symbolizer-16 llvm-symbolizer llvm-symbolizer-14; do
  if command -v "$symbolizer" >/dev/null; then
    export ASAN_SYMBOLIZER_PATH=${ASAN_SYMBOLIZER_PATH:-$(command -v "$symbolizer")}
    break
  fi
done

# One harness: runs it, then writes its table row to $run_dir/<name>/row and its status to $run_dir/<name>/status.
run_one() {
  local name=$1
  local bin=$build/fuzz/${name}_fuzz work=$run_dir/$name crashes=$build/crashes/$name
  mkdir -p "$work/corpus" "$crashes"
  cp -r "fuzz/corpus/$name/." "$work/corpus/" 2>/dev/null || true
  local options=(-max_total_time="$seconds" -rss_limit_mb=2048 -malloc_limit_mb=2048 -timeout=10
                 -print_final_stats=1 -artifact_prefix="$crashes/")
  if [[ -n ${dict[$name]:-} ]]; then options+=(-dict="fuzz/dict/${dict[$name]}.dict"); fi
  local status=0
  nice -n 5 "$bin" "${options[@]}" "$work/corpus" >"$work/log" 2>&1 || status=$?
  local execs rate cov ft result
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$work/log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$work/log" | tail -1)
  cov=$( (grep -o 'cov: [0-9]*' "$work/log" || true) | tail -1 | cut -d' ' -f2)
  ft=$( (grep -o 'ft: [0-9]*' "$work/log" || true) | tail -1 | cut -d' ' -f2)
  if ((status == 0)); then
    result=ok
  else
    local artifact
    artifact=$(sed -n 's/.*Test unit written to //p' "$work/log" | tail -1)
    result="FAILED (exit $status): ${artifact:-no input written}; log $work/log"
  fi
  printf '%-14s %10s %8s %7s %7s  %s\n' "$name" "${execs:-?}" "${rate:-?}" "${cov:-?}" "${ft:-?}" "$result" >"$work/row"
  echo "$status" >"$work/status"
}

# The harnesses run FAYIN_FUZZ_JOBS at a time (default: one per core); each is single-threaded.
jobs=${FAYIN_FUZZ_JOBS:-$(nproc)}
running=0
for name in "${harnesses[@]}"; do
  if ((running >= jobs)); then
    wait -n || true
    running=$((running - 1))
  fi
  run_one "$name" &
  running=$((running + 1))
done
wait

failed=()
printf '%-14s %10s %8s %7s %7s  %s\n' harness execs exec/s cov ft result
for name in "${harnesses[@]}"; do
  cat "$run_dir/$name/row" 2>/dev/null || echo "$name: no result"
  [[ $(cat "$run_dir/$name/status" 2>/dev/null) == 0 ]] || failed+=("$name")
done

if ((${#failed[@]} > 0)); then
  echo "fuzz: ${#failed[@]} harness(es) failed: ${failed[*]}" >&2
  for name in "${failed[@]}"; do
    echo "---- $name ($run_dir/$name/log, last lines)" >&2
    tail -40 "$run_dir/$name/log" >&2
  done
  exit 1
fi
echo "fuzz: ${#harnesses[@]} harnesses ran ${seconds} s each without a finding"
