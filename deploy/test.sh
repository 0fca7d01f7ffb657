#!/usr/bin/env bash
# README's test command: installs everything, builds with warnings as errors and runs every test (ctest); then the
# CI part of the reliability suite (docs/reliability.md): every libFuzzer harness but mview for a bounded time over
# its committed seed corpus (preset fuzz, clang-16; FAYIN_FUZZ_SECONDS per harness, default 15), and the test
# suite built with AddressSanitizer + UndefinedBehaviorSanitizer (preset asan: all tests but the browser, deploy
# and fitted-evaluation ones, with LeakSanitizer on). Each phase prints its start time.
# Idempotent: a second run rebuilds only what changed.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"
phase() { echo "test.sh: $1 ($(date -u +%H:%M:%S), ${SECONDS}s since start)"; }

phase "build and test, preset ci"
bash "$root/deploy/build.sh" ci
ctest --preset ci

phase "fuzz every harness for ${FAYIN_FUZZ_SECONDS:-15} s, preset fuzz"
bash "$root/fuzz/run.sh" "${FAYIN_FUZZ_SECONDS:-15}"

phase "build and test, preset asan (ASan + UBSan + LSan)"
cmake --preset asan >/dev/null
cmake --build --preset asan
ctest --preset asan
phase "all passed"
