"""What the deployment tests share: a real `fayin serve` on 127.0.0.1 (port chosen by the kernel), the fayin
command line, and a small JSON client with the session cookie and Origin a browser would send. Python's
standard library only (no pip on the machines)."""
import http.client
import json
import os
import re
import select
import signal
import subprocess
import sys
import threading
import time

PASSWORD = "correct horse battery staple"


def fail(message):
    """Stops the test with one line naming what went wrong; cleanup runs in the callers' finally blocks."""
    raise AssertionError(message)


def check(condition, message):
    if not condition:
        fail(message)


def stop_on_sigterm():
    """ctest's timeout sends SIGTERM: turn it into an exception so that every finally block stops its processes."""
    def handler(signum, _frame):
        raise SystemExit(f"stopped by signal {signum}")
    signal.signal(signal.SIGTERM, handler)


def run(fayin, *args, stdin=None, env=None):
    """Runs the fayin command line: (exit status, stdout, stderr)."""
    done = subprocess.run([fayin, *args], input=stdin, capture_output=True, text=True, env=env, timeout=300)
    return done.returncode, done.stdout, done.stderr


class Server:
    """fayin serve --listen 127.0.0.1:0 on the given store, until stop()."""

    def __init__(self, fayin, db, extra=()):
        self.db = db
        self.output = ""
        self.process = subprocess.Popen([fayin, "serve", "--listen", "127.0.0.1:0", "--db", db, *extra],
                                        stdout=subprocess.PIPE, stderr=subprocess.DEVNULL)
        self.port = 0
        # Raw reads of the pipe: a buffered reader could hold the "listening on" line while select() waits.
        fd = self.process.stdout.fileno()
        deadline = time.monotonic() + 120  # the first start binds the head (seconds on a loaded machine)
        while time.monotonic() < deadline and self.process.poll() is None:
            ready, _, _ = select.select([fd], [], [], 1.0)
            if not ready:
                continue
            chunk = os.read(fd, 65536)
            if not chunk:
                break
            self.output += chunk.decode(errors="replace")
            m = re.search(r"listening on https?://127\.0\.0\.1:(\d+)", self.output)
            if m:
                self.port = int(m.group(1))
                # Keep draining what it prints, so that a full pipe never blocks the server.
                threading.Thread(target=self._drain, args=(fd,), daemon=True).start()
                return
        self.stop()
        fail(f"fayin serve --db {db} did not start: {self.output!r}")

    def _drain(self, fd):
        try:
            while chunk := os.read(fd, 65536):
                self.output += chunk.decode(errors="replace")
        except OSError:
            pass

    def stop(self, sig=signal.SIGTERM):
        """Stops the server (SIGTERM: graceful; SIGKILL: a crash) and returns its exit status."""
        if self.process.poll() is None:
            self.process.send_signal(sig)
            try:
                self.process.wait(timeout=30)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait()
        return self.process.returncode


class Client:
    """JSON over one HTTP connection per request, with the cookie and Origin of a page of this server."""

    def __init__(self, port, host="127.0.0.1", origin=None, connect=None):
        self.port = port
        self.host = host
        self.origin = origin or f"http://{host}:{port}"
        self.cookie = ""
        self.connect = connect or (lambda: http.client.HTTPConnection("127.0.0.1", port, timeout=60))

    def call(self, method, path, body=None, headers=None):
        conn = self.connect()
        try:
            h = {"Origin": self.origin}
            if self.cookie:
                h["Cookie"] = self.cookie
            data = None
            if body is not None:
                data = body if isinstance(body, bytes) else json.dumps(body).encode()
                h["Content-Type"] = "application/json"
            h.update(headers or {})
            conn.request(method, path, body=data, headers=h)
            r = conn.getresponse()
            raw = r.read()
            try:
                payload = json.loads(raw) if raw and "json" in (r.getheader("Content-Type") or "") else raw
            except ValueError:
                payload = raw
            return r.status, payload, r
        finally:
            conn.close()

    def sign_in(self, name, password, new_password=None):
        """Signs in; with new_password, replaces a one-time password as a first sign-in must."""
        status, body, r = self.call("POST", "/api/v1/session", {"name": name, "password": password})
        check(status == 201, f"sign-in of {name}: {status} {body}")
        set_cookie = r.getheader("Set-Cookie") or ""
        check(set_cookie.startswith("__Host-fayin_session="), f"sign-in of {name}: Set-Cookie {set_cookie!r}")
        self.cookie = set_cookie.split(";", 1)[0]
        if new_password:
            status, body, _ = self.call("PUT", "/api/v1/session/password", {"password": password, "new_password": new_password})
            check(status == 200, f"password change of {name}: {status} {body}")
        return set_cookie


def one_time_password(text):
    m = re.search(r"one-time password: (\S+)", text)
    check(m is not None, f"no one-time password in {text!r}")
    return m.group(1)


def source_dir():
    return os.environ.get("FAYIN_SOURCE_DIR") or os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def main(test):
    """Runs test(fayin, source) with the binary named by argv[1]; prints a failure as one line, exit 1."""
    stop_on_sigterm()
    fayin = os.path.abspath(sys.argv[1])
    try:
        test(fayin, source_dir())
    except AssertionError as e:
        print(f"FAIL: {e}", file=sys.stderr)
        sys.exit(1)
    print("PASS")
