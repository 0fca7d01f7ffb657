#!/usr/bin/env bash
# Installs the Debian packages (deploy/install.sh) and builds fayin with a CMake preset (default: release).
# Idempotent: a second run rebuilds only what changed.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
preset=${1:-release}
bash "$root/deploy/install.sh"
cd "$root"
cmake --preset "$preset" >/dev/null
cmake --build --preset "$preset"
