#!/usr/bin/env bash
# README's test command: installs everything, builds with warnings as errors and runs every test (ctest); then
# the reliability suite's CI part (docs/reliability.md): the same tests built and run again under
# AddressSanitizer + UndefinedBehaviorSanitizer (preset asan; all but the browser tests, which the ci run covers),
# and every libFuzzer harness (but mview: docs/reliability.md) for a bounded time over its committed seed corpus
# (preset fuzz, clang-16; FAYIN_FUZZ_SECONDS per harness, default 15).
# Idempotent: a second run rebuilds only what changed.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"
phase() { echo "test.sh: $1 ($(date -u +%H:%M:%S), ${SECONDS}s since start)"; }

phase "build and test, preset ci"
bash "$root/deploy/build.sh" ci
ctest --preset ci

phase "build and test under ASan + UBSan, preset asan"
cmake --preset asan >/dev/null
cmake --build --preset asan
ctest --preset asan

phase "fuzz every harness for ${FAYIN_FUZZ_SECONDS:-15} s, preset fuzz"
bash "$root/fuzz/run.sh" "${FAYIN_FUZZ_SECONDS:-15}"
phase "all passed"
