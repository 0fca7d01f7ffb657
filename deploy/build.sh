#!/usr/bin/env bash
# build.sh [PRESET [cmake --build options...]]: installs the Debian packages that preset needs (deploy/install.sh;
# release: build and run, every other preset: all three sections) and builds it (default: release), e.g.
# `build.sh release --target fayin` builds the server alone. Idempotent: a second run rebuilds only what changed.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
preset=${1:-release}
shift || true
if [ "$preset" = release ]; then
  bash "$root/deploy/install.sh" build run
else
  bash "$root/deploy/install.sh"
fi
cd "$root"
cmake --preset "$preset" >/dev/null
cmake --build --preset "$preset" "$@"
