#!/usr/bin/env python3
"""Online backup and restore of a live store (fayin backup/restore, deploy/backup.sh; docs/operations.md).

A real fayin serve on a fresh store: the first admin adds a teacher, the teacher a child, and a writer thread
keeps posting error records through the API while deploy/backup.sh runs three times (keeping the newest two).
The last backup is restored into a new store and a second server started on it: every record acknowledged
before that backup began is there, and the copy passes integrity_check. Then the refusals (an existing --out, a
store a running server holds, a backup of a newer schema, a damaged backup, a file that is not SQLite) exit 2
with one line and change nothing; restoring over the first store after a crash (SIGKILL, its WAL left behind)
keeps every acknowledged record in the store moved aside; a version-0 store is migrated forward.

    backup_restore_test.py build/ci/fayin
"""
import glob
import os
import shutil
import signal
import sqlite3
import subprocess
import tempfile
import threading
import time

from fayin_process import PASSWORD, Client, Server, check, fail, main, one_time_password, run


class Writer(threading.Thread):
    """Posts error records one after another; remembers each acknowledged one with when its 201 arrived."""

    def __init__(self, client, child):
        super().__init__(daemon=True)
        self.client, self.child = client, child
        self.acked = []  # (monotonic time of the 201, record id, note)
        self.errors = []
        self.halt = threading.Event()

    def run(self):
        n = 0
        while not self.halt.is_set():
            n += 1
            note = f"attempt {n}"
            try:
                status, body, _ = self.client.call("POST", f"/api/v1/children/{self.child}/records",
                                                   {"target": "zhi1 chi1", "produced": "zi1 ci1", "note": note})
            except OSError as e:  # the server was stopped under us (the crash step): the writer is done
                self.errors.append(str(e))
                return
            if status != 201:
                self.errors.append(f"{status} {body}")
                return
            self.acked.append((time.monotonic(), body["record"]["id"], note))

    def stop(self):
        self.halt.set()
        self.join(timeout=60)


def record_ids(db):
    with sqlite3.connect(f"file:{db}?mode=ro", uri=True) as c:
        return {row[0] for row in c.execute("SELECT id FROM error_records")}


def integrity(db):
    with sqlite3.connect(f"file:{db}?mode=ro", uri=True) as c:
        return [row[0] for row in c.execute("PRAGMA integrity_check")]


def expect_refusal(fayin, args, words, what):
    code, out, err = run(fayin, *args)
    check(code == 2, f"{what}: exit {code}, expected 2 (stdout {out!r}, stderr {err!r})")
    lines = err.strip().splitlines()
    check(len(lines) == 1, f"{what}: stderr is not one line: {err!r}")
    for w in words:
        check(w in lines[0], f"{what}: {lines[0]!r} does not say {w!r}")
    print(f"refused as expected ({what}): {lines[0]}")


def test(fayin, source):
    tmp = tempfile.mkdtemp(prefix="fayin-backup-test-")
    servers = []
    writer = None
    try:
        live_dir, backups, restored_dir = (os.path.join(tmp, d) for d in ("live", "backups", "restored"))
        for d in (live_dir, restored_dir):
            os.mkdir(d)
        live = os.path.join(live_dir, "fayin.db")

        code, out, err = run(fayin, "user", "first-admin", "--db", live)
        check(code == 0, f"fayin user first-admin: {code} {err}")
        admin_password = one_time_password(out)
        server = Server(fayin, live)
        servers.append(server)
        admin = Client(server.port)
        admin.sign_in("admin", admin_password, PASSWORD)
        status, body, _ = admin.call("POST", "/api/v1/users", {"name": "ms.li", "role": "teacher"})
        check(status == 201, f"POST /api/v1/users: {status} {body}")
        teacher = Client(server.port)
        teacher.sign_in("ms.li", body["one_time_password"], PASSWORD)
        status, body, _ = teacher.call("POST", "/api/v1/children", {
            "pseudonym": "小明", "birth_year": 2018, "hearing": "cochlear_implant",
            "consent": {"given_by": "parent", "date": "2024-01-15"}})
        check(status == 201, f"POST /api/v1/children: {status} {body}")
        child = body["child"]["id"]

        writer = Writer(teacher, child)
        writer.start()
        while len(writer.acked) < 20 and writer.is_alive():
            time.sleep(0.05)
        check(not writer.errors, f"writer: {writer.errors}")

        env = dict(os.environ, FAYIN_BIN=fayin)
        began = None
        for i in range(3):
            if i:
                time.sleep(1.1)  # backup files are named by the second
            before = len(writer.acked)
            began = time.monotonic()
            done = subprocess.run(["bash", os.path.join(source, "deploy", "backup.sh"), "--db", live, "--dir", backups, "--keep", "2"],
                                  capture_output=True, text=True, env=env, timeout=300)
            check(done.returncode == 0, f"deploy/backup.sh: exit {done.returncode}: {done.stdout} {done.stderr}")
            print(f"backup {i + 1}: {len(writer.acked) - before} records acknowledged while it ran\n{done.stdout.strip()}")
            for field in ("bytes: ", "schema version: ", "integrity_check: ok", "rows: users 3, children 1, error_records "):
                check(field in done.stdout, f"backup output lacks {field!r}: {done.stdout!r}")
        time.sleep(0.5)  # records written after the last backup: the first store has them, the backup need not
        check(writer.is_alive() and not writer.errors, f"writer stopped: {writer.errors}")
        acked_before = {rid for t, rid, _ in writer.acked if t < began}
        kept = sorted(glob.glob(os.path.join(backups, "fayin-*.db")))
        check(len(kept) == 2, f"--keep 2 kept {kept}")
        check(not glob.glob(os.path.join(backups, "*partial*")), f"partial files left: {os.listdir(backups)}")
        check(oct(os.stat(kept[-1]).st_mode & 0o777) == "0o600", f"{kept[-1]} mode {oct(os.stat(kept[-1]).st_mode)}")
        backup = kept[-1]

        # Refusals while the first server runs and writes.
        expect_refusal(fayin, ["backup", "--db", live, "--out", backup], ["--out", "exists"], "existing --out")
        expect_refusal(fayin, ["restore", "--from", backup, "--db", live], ["open in another process"], "store of a running server")
        check(not glob.glob(live + ".before-restore-*"), "a refused restore moved the live store")
        newer = os.path.join(tmp, "newer.db")
        shutil.copy(backup, newer)
        with sqlite3.connect(newer) as c:
            c.execute("INSERT INTO schema_migrations (version, name) VALUES (999, '999_future.sql')")
        target = os.path.join(tmp, "refused", "fayin.db")
        os.mkdir(os.path.dirname(target))
        expect_refusal(fayin, ["restore", "--from", newer, "--db", target], ["schema version 999", "newer"], "newer schema")
        damaged = os.path.join(tmp, "damaged.db")
        shutil.copy(backup, damaged)
        size = os.path.getsize(damaged)
        check(size > 64 * 4096, f"backup of {size} bytes is too small to damage its middle")
        with open(damaged, "r+b") as f:  # garbage over pages in the middle of the file, the header intact
            f.seek(size // 2 // 4096 * 4096)
            f.write(os.urandom(8 * 4096))
        expect_refusal(fayin, ["restore", "--from", damaged, "--db", target], ["--from", damaged], "damaged backup")
        not_sqlite = os.path.join(tmp, "notes.txt")
        with open(not_sqlite, "w") as f:
            f.write("not a database\n" * 200)
        expect_refusal(fayin, ["restore", "--from", not_sqlite, "--db", target], ["--from", "not a database"], "not SQLite")
        check(os.listdir(os.path.dirname(target)) == [], f"refused restores left {os.listdir(os.path.dirname(target))}")

        # Restore into a new store and serve it.
        restored = os.path.join(restored_dir, "fayin.db")
        code, out, err = run(fayin, "restore", "--from", backup, "--db", restored)
        check(code == 0, f"fayin restore: {code} {err}")
        print(out.strip())
        check("previous store: none" in out and "integrity_check: ok" in out, f"restore output: {out!r}")
        check(integrity(restored) == ["ok"], f"restored store: integrity_check {integrity(restored)}")
        second = Server(fayin, restored)
        servers.append(second)
        reader = Client(second.port)
        reader.sign_in("ms.li", PASSWORD)
        # Every page of the list (newest first, 200 at a time, docs/records.md "Paging the records list").
        served, before = set(), ""
        while True:
            status, body, _ = reader.call("GET", f"/api/v1/children/{child}/records?limit=200{before}")
            check(status == 200, f"GET records from the restored store: {status} {body}")
            served |= {r["id"] for r in body["records"]}
            if not body["more"]:
                break
            before = "&before=" + body["next"]
        missing = acked_before - served
        check(not missing, f"{len(missing)} records acknowledged before the backup began are missing: {sorted(missing)[:10]}")
        print(f"restored store serves {len(served)} records; all {len(acked_before)} acknowledged before the backup began")
        check(second.stop() == 0, "second server did not stop cleanly")

        # A crash: the first server killed while the writer writes, its WAL left; then a restore over its store.
        writer.stop()
        writer_acked = {rid for _, rid, _ in writer.acked}
        server.stop(signal.SIGKILL)
        check(os.path.exists(live + "-wal"), "no WAL beside the store after SIGKILL (nothing to test)")
        code, out, err = run(fayin, "restore", "--from", backup, "--db", live)
        check(code == 0, f"restore over the crashed store: {code} {err}")
        aside = glob.glob(live + ".before-restore-*")
        check(len(aside) == 1 and f"previous store: {aside[0]}" in out, f"kept store {aside}, output {out!r}")
        check(not os.path.exists(aside[0] + "-wal") and not os.path.exists(live + "-wal") and not os.path.exists(live + "-shm"),
              f"WAL files left: {os.listdir(live_dir)}")
        lost = writer_acked - record_ids(aside[0])
        check(not lost, f"the store moved aside lost {len(lost)} acknowledged records (its WAL was not folded in)")
        check(record_ids(live) >= acked_before and integrity(live) == ["ok"], "restored store over the old one")
        print(f"crashed store kept as {os.path.basename(aside[0])} with all {len(writer_acked)} acknowledged records")

        # A fayin store of version 0 (schema_migrations only) is migrated forward to this binary's version.
        empty = os.path.join(tmp, "v0.db")
        with sqlite3.connect(empty) as c:
            c.execute("CREATE TABLE schema_migrations (version INTEGER PRIMARY KEY, name TEXT NOT NULL,"
                      " applied_at TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now'))) STRICT")
        migrated = os.path.join(tmp, "migrated.db")
        code, out, err = run(fayin, "restore", "--from", empty, "--db", migrated)
        check(code == 0, f"restore of a version-0 store: {code} {err}")
        with sqlite3.connect(migrated) as c:
            newest = c.execute("SELECT max(version) FROM schema_migrations").fetchone()[0]
            tables = {r[0] for r in c.execute("SELECT name FROM sqlite_master WHERE type = 'table'")}
        check(f"schema version: 0 (now {newest})" in out and {"users", "children", "error_records"} <= tables,
              f"version-0 store not migrated: {out!r}, tables {sorted(tables)}")
        print(f"version-0 store migrated to {newest}")
    finally:
        if writer:
            writer.halt.set()
        for s in servers:
            s.stop()
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main(test)
