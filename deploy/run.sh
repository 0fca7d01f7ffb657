#!/usr/bin/env bash
# README's run command: installs the Debian packages the server needs (deploy/debian-packages.txt's build and run
# sections), builds the fayin target alone (release: NDEBUG, as clients face it; no tests, no benchmarks) and
# runs the therapy server on the embedded default: the store fayin.db in the project root (created and
# migrated with the default speaker when new, reused when present), the default speaker's head bound and
# cached there, the web client from web/. A store without an admin gets the user 'admin' with a one-time
# password, printed here once (fayin user first-admin); later runs print nothing for it. Listens on
# 127.0.0.1:8080 (FAYIN_LISTEN overrides; FAYIN_PUBLIC_HOST names a DNS name browsers use, see
# docs/accounts.md); Ctrl-C or SIGTERM stops it gracefully. Idempotent: a second run reuses the build and the store.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bash "$root/deploy/build.sh" release --target fayin
cd "$root"
echo "fayin: the default speaker's targets are ENGINEERING ESTIMATES, not measurements (docs/synthesis.md)"
build/release/fayin user first-admin --db fayin.db
exec build/release/fayin serve --listen "${FAYIN_LISTEN:-127.0.0.1:8080}" --db fayin.db --web web \
  ${FAYIN_PUBLIC_HOST:+--public-host "$FAYIN_PUBLIC_HOST"}
