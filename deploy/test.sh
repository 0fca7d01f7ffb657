#!/usr/bin/env bash
# README's test command: installs everything, builds with warnings as errors and runs every test (ctest).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bash "$root/deploy/build.sh" ci
cd "$root"
ctest --preset ci
