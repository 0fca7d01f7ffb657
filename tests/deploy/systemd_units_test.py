#!/usr/bin/env python3
"""deploy/fayin.service, fayin-backup.service and fayin-backup.timer (docs/operations.md, "Install").

The units, with /opt/fayin put where this checkout and binary are, pass `systemd-analyze verify` without a
single message (it exits 0 even on an unknown key, so any output fails); every option their fayin command
lines use exists in that subcommand's --help; and the service's own ExecStart command line (its store and port
put in a temporary directory) starts a real server that answers /healthz. Skipped (exit 77) where systemd is
not installed.

    systemd_units_test.py build/ci/fayin
"""
import os
import re
import shlex
import shutil
import subprocess
import sys
import tempfile

from fayin_process import Client, Server, check, main, run


def unit_lines(text):
    return re.sub(r"\\\n", " ", text).splitlines()


def value(lines, key):
    return [l.split("=", 1)[1].strip() for l in lines if l.startswith(key + "=")]


def test(fayin, source):
    analyze = shutil.which("systemd-analyze")
    if not analyze:
        print("SKIP: systemd-analyze is not installed")
        sys.exit(77)
    tmp = tempfile.mkdtemp(prefix="fayin-units-test-")
    server = None
    try:
        names = ["fayin.service", "fayin-backup.service", "fayin-backup.timer"]
        texts = {}
        for name in names:
            with open(os.path.join(source, "deploy", name)) as f:
                texts[name] = f.read()
            rendered = texts[name].replace("/opt/fayin/build/release/fayin", fayin).replace("/opt/fayin", source)
            with open(os.path.join(tmp, name), "w") as f:
                f.write(rendered)
        done = subprocess.run([analyze, "verify", *names], cwd=tmp, capture_output=True, text=True, timeout=120)
        messages = (done.stdout + done.stderr).strip()
        check(done.returncode == 0 and not messages, f"systemd-analyze verify: exit {done.returncode}: {messages}")

        service = unit_lines(texts["fayin.service"])
        for key, wanted in [("User", "fayin"), ("StateDirectory", "fayin"), ("WorkingDirectory", "/var/lib/fayin"),
                            ("Restart", "on-failure"), ("NoNewPrivileges", "yes"), ("ProtectSystem", "strict"),
                            ("ProtectHome", "yes"), ("PrivateTmp", "yes"), ("ReadWritePaths", "/var/lib/fayin")]:
            check(any(v.split()[0] == wanted for v in value(service, key)), f"fayin.service: {key}={wanted} expected")

        # Every option of the fayin command lines exists in that subcommand's --help.
        commands = value(service, "ExecStart") + value(service, "ExecStartPre")
        for command in commands:
            words = shlex.split(command)
            check(words[0] == "/opt/fayin/build/release/fayin", f"unexpected binary in {command}")
            subcommand = [w for w in words[1:3] if not w.startswith("-")]
            code, help_text, err = run(fayin, *subcommand, "--help")
            check(code == 0, f"fayin {' '.join(subcommand)} --help: {err}")
            for option in (w for w in words if w.startswith("--")):
                check(re.search(rf"(^|\s){re.escape(option)}[\s=]", help_text, re.M),
                      f"fayin.service: fayin {' '.join(subcommand)} has no option {option}")
        backup = unit_lines(texts["fayin-backup.service"])
        script = shlex.split(value(backup, "ExecStart")[0])[0].replace("/opt/fayin", source)
        check(os.access(script, os.X_OK), f"fayin-backup.service: {script} is not executable")

        # The service's own serve command line, its store and port moved into the temporary directory.
        serve = shlex.split(value(service, "ExecStart")[0])
        extra, skip = [], False
        for i, w in enumerate(serve[2:]):
            if skip:
                skip = False
                continue
            if w in ("--db", "--listen"):
                skip = True
                continue
            extra.append(w.replace("/opt/fayin", source))
        server = Server(fayin, os.path.join(tmp, "fayin.db"), extra)
        status, body, _ = Client(server.port).call("GET", "/healthz")
        check(status == 200, f"the unit's serve command line: /healthz {status} {body}")
        print(f"units verified; serve {' '.join(extra)} answers /healthz")
    finally:
        if server:
            server.stop()
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main(test)
