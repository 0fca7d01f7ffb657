#!/usr/bin/env bash
# Prints the Debian package names of the given sections of deploy/debian-packages.txt (build, run, test), one a
# line; no section names all three. Exits 2 on a section the file does not have.
set -euo pipefail
list="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/debian-packages.txt"
[ $# -gt 0 ] || set -- build run test
for section in "$@"; do
  grep -qx "\[$section\]" "$list" || { echo "packages.sh: no section [$section] in $list" >&2; exit 2; }
  # the lines after [section] up to the next [...], without comments and blank lines
  sed -n "/^\[$section\]\$/,/^\[/p" "$list" | grep -v '^\s*\(#\|\[\|$\)'
done
