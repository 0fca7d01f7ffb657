#!/usr/bin/env bash
# Restores a backup in place of the store (docs/operations.md), around the systemd service when there is one.
#
#   deploy/restore.sh BACKUP [--db PATH] [--unit NAME] [--force]
#
# --db defaults to $FAYIN_DB (fayin.db); --unit to $FAYIN_UNIT (fayin.service). When systemctl exists and the unit
# is active, it is stopped first (fayin restore refuses a store another process holds open) and started again
# at the end, whether the restore succeeded (it then serves the restored store) or was refused (then nothing
# changed and it serves the old one). Run as root, `fayin restore` runs as the owner of the store's directory
# (the `fayin` user of deploy/fayin.service), so the restored store is theirs. The replaced store stays beside
# it as PATH.before-restore-<UTC time>. --force is fayin restore's: replace a store SQLite cannot open.
# The binary is $FAYIN_BIN, else build/release/fayin of this checkout, else `fayin` on PATH.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
db=${FAYIN_DB:-fayin.db}
unit=${FAYIN_UNIT:-fayin.service}
backup=""
extra=()
while [ $# -gt 0 ]; do
  case "$1" in
    --db) db=${2:?--db needs a path}; shift 2 ;;
    --unit) unit=${2:?--unit needs a unit name}; shift 2 ;;
    --force) extra+=(--force); shift ;;
    -*) echo "restore.sh: unknown option '$1' (use BACKUP [--db PATH] [--unit NAME] [--force])" >&2; exit 2 ;;
    *)
      if [ -n "$backup" ]; then echo "restore.sh: one backup file, not '$backup' and '$1'" >&2; exit 2; fi
      backup=$1; shift ;;
  esac
done
if [ -z "$backup" ]; then
  echo "restore.sh: which backup? (restore.sh BACKUP [--db PATH])" >&2
  exit 2
fi
fayin=${FAYIN_BIN:-}
if [ -z "$fayin" ]; then
  if [ -x "$root/build/release/fayin" ]; then fayin=$root/build/release/fayin; else fayin=$(command -v fayin || true); fi
fi
if [ -z "$fayin" ] || [ ! -x "$fayin" ]; then
  echo "restore.sh: no fayin binary (set FAYIN_BIN, or build with deploy/build.sh)" >&2
  exit 2
fi

stopped=""
if command -v systemctl >/dev/null && systemctl is-active --quiet "$unit" 2>/dev/null; then
  echo "restore.sh: stopping $unit"
  systemctl stop "$unit"
  stopped=$unit
fi
restart() {
  if [ -n "$stopped" ]; then
    echo "restore.sh: starting $stopped"
    systemctl start "$stopped"
  fi
}
trap restart EXIT

as=()
owner=$(stat -c %U "$(dirname "$db")")
if [ "$(id -u)" -eq 0 ] && [ "$owner" != root ] && [ "$owner" != UNKNOWN ]; then
  as=(runuser -u "$owner" --)
fi
umask 077
"${as[@]}" "$fayin" restore --from "$backup" --db "$db" "${extra[@]}"
