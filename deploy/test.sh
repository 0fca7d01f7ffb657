#!/usr/bin/env bash
# README's test command (what .ci/run calls): installs everything (deploy/install.sh, all three sections), then
#   1. preset ci (GCC -O3, warnings are errors): the server, and the tests the sanitizer run leaves out: the
#      browser tests, the deploy tests, the soak's short run and the fitted-model evaluations;
#   2. preset asan (GCC -Og, ASan + UBSan + LSan, warnings are errors): every other test, built and run once;
#   3. preset fuzz (clang-16): every libFuzzer harness for FAYIN_FUZZ_SECONDS (default 15) over its
#      committed seeds, two at a time (fuzz/run.sh).
# Compiles go through ccache when it is installed (cmake/ccache.cmake; cache in ~/.cache/fayin-ccache). Each
# phase prints its start; the end (pass or fail) prints every phase's seconds. Idempotent: a second run rebuilds
# only what changed.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"

# The cache cmake/ccache.cmake compiles into (the same rule), for this run's statistics.
ccache_dir=${FAYIN_CCACHE_DIR:-${XDG_CACHE_HOME:-$HOME/.cache}/fayin-ccache}
phases=()
phase_name="" phase_start=$SECONDS
phase() {
  [ -z "$phase_name" ] || phases+=("$(printf '%6d s  %s' $((SECONDS - phase_start)) "$phase_name")")
  phase_name=$1 phase_start=$SECONDS
  [ -z "$phase_name" ] || echo "test.sh: $phase_name ($(date -u +%H:%M:%S), ${SECONDS} s since start)"
}
summary() {
  local status=$?
  phase ""
  echo "test.sh: phase times"
  printf '  %s\n' "${phases[@]}"
  printf '%8d s  in all, %s\n' "$SECONDS" "$([ "$status" -eq 0 ] && echo "all passed" || echo "FAILED (exit $status)")"
  if command -v ccache >/dev/null && [ -d "$ccache_dir" ]; then
    CCACHE_DIR=$ccache_dir ccache --show-stats 2>/dev/null |
      grep -E '^\s*(Hits|Misses|Cache size)' | sed 's/^/  ccache: /' || true
  fi
}
trap summary EXIT
# The statistics printed at the end are this run's.
if command -v ccache >/dev/null; then CCACHE_DIR=$ccache_dir ccache --zero-stats >/dev/null 2>&1 || true; fi

phase "install"
bash "$root/deploy/install.sh"

phase "build, preset ci"
cmake --preset ci >/dev/null
cmake --build --preset ci
phase "test, preset ci (browser, deploy, soak, fitted)"
ctest --preset ci

phase "build, preset asan (ASan + UBSan + LSan)"
cmake --preset asan >/dev/null
cmake --build --preset asan
phase "test, preset asan (every other test)"
ctest --preset asan

phase "fuzz every harness for ${FAYIN_FUZZ_SECONDS:-15} s, preset fuzz"
bash "$root/fuzz/run.sh" "${FAYIN_FUZZ_SECONDS:-15}"
