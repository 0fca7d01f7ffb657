#!/usr/bin/env bash
# An online backup of the store into a directory of timestamped files, keeping the newest N (docs/operations.md).
# A running server goes on serving and writing: `fayin backup` copies one consistent snapshot (VACUUM INTO),
# checks it (integrity_check, schema version) and only then gives it its name. deploy/fayin-backup.timer runs
# this nightly.
#
#   deploy/backup.sh [--db PATH] [--dir DIR] [--keep N]
#
# Defaults (or the environment): --db $FAYIN_DB (fayin.db), --dir $FAYIN_BACKUP_DIR (backups), --keep
# $FAYIN_BACKUP_KEEP (14). The binary is $FAYIN_BIN, else build/release/fayin of this checkout, else `fayin` on
# PATH. Files are DIR/fayin-YYYYMMDDTHHMMSSZ.db (UTC), readable by their owner only; older ones beyond the newest N
# are deleted only after the new backup succeeded. Exit status: fayin backup's (2 bad input, 1 failure).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
db=${FAYIN_DB:-fayin.db}
dir=${FAYIN_BACKUP_DIR:-backups}
keep=${FAYIN_BACKUP_KEEP:-14}
while [ $# -gt 0 ]; do
  case "$1" in
    --db) db=${2:?--db needs a path}; shift 2 ;;
    --dir) dir=${2:?--dir needs a directory}; shift 2 ;;
    --keep) keep=${2:?--keep needs a number}; shift 2 ;;
    *) echo "backup.sh: unknown argument '$1' (use --db PATH --dir DIR --keep N)" >&2; exit 2 ;;
  esac
done
if ! [[ "$keep" =~ ^[0-9]+$ ]] || [ "$keep" -lt 1 ]; then
  echo "backup.sh: --keep '$keep' is not a whole number of at least 1" >&2
  exit 2
fi
fayin=${FAYIN_BIN:-}
if [ -z "$fayin" ]; then
  if [ -x "$root/build/release/fayin" ]; then fayin=$root/build/release/fayin; else fayin=$(command -v fayin || true); fi
fi
if [ -z "$fayin" ] || [ ! -x "$fayin" ]; then
  echo "backup.sh: no fayin binary (set FAYIN_BIN, or build with deploy/build.sh)" >&2
  exit 2
fi

# Health records of minors: backups are for their owner's eyes only.
umask 077
mkdir -p "$dir"
out="$dir/fayin-$(date -u +%Y%m%dT%H%M%SZ).db"
"$fayin" backup --db "$db" --out "$out"

# Names sort by time; only complete backups match (a copy in progress is named *.partial-PID).
mapfile -t all < <(find "$dir" -maxdepth 1 -type f -name 'fayin-????????T??????Z.db' -printf '%f\n' | sort)
excess=$(( ${#all[@]} - keep ))
for (( i = 0; i < excess; i++ )); do
  rm -f -- "$dir/${all[$i]}"
  echo "backup.sh: removed $dir/${all[$i]} (keeping the newest $keep)"
done
