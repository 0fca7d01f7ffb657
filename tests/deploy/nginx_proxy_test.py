#!/usr/bin/env python3
"""deploy/nginx/fayin.conf in front of a real fayin serve (docs/operations.md, "TLS").

The committed site file is rendered for a temporary prefix (its listen ports, upstream port, certificate and
log paths rewritten; each rewrite must match, so a changed file fails here rather than go untested) and run by
a real nginx with a self-signed certificate for fayin.example.org; fayin runs with --public-host
fayin.example.org. Over TLS, verified against that certificate: /healthz, a static page, sign-in and the forced
password change, a WebSocket upgrade of /api/v1/stream (101, the accept key, a close frame each way) and of
/api/v1/rooms/live reaching fayin, the Host and Origin rules passing through, a body over fayin's limit
refused by the proxy; plain HTTP redirected to HTTPS.

    nginx_proxy_test.py build/ci/fayin
"""
import base64
import hashlib
import http.client
import os
import re
import shutil
import socket
import ssl
import subprocess
import tempfile
import time
import warnings

from fayin_process import PASSWORD, Client, Server, check, main, one_time_password, run

NAME = "fayin.example.org"


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def render(conf, tmp, tls_port, http_port, fayin_port):
    """The committed file with only what a test prefix needs changed; every rewrite must apply."""
    rewrites = [
        (r"listen 443 ssl http2;", f"listen 127.0.0.1:{tls_port} ssl http2;"),
        (r"listen \[::\]:443 ssl http2;", "# [::]:443 left out (loopback test)"),
        (r"listen 80;", f"listen 127.0.0.1:{http_port};"),
        (r"listen \[::\]:80;", "# [::]:80 left out (loopback test)"),
        (r"server 127\.0\.0\.1:8080;", f"server 127.0.0.1:{fayin_port};"),
        (r"/etc/letsencrypt/live/fayin\.example\.org/fullchain\.pem", f"{tmp}/cert.pem"),
        (r"/etc/letsencrypt/live/fayin\.example\.org/privkey\.pem", f"{tmp}/key.pem"),
        (r"/var/log/nginx/", f"{tmp}/"),
        (r"/var/www/letsencrypt", f"{tmp}/acme"),
    ]
    for pattern, replacement in rewrites:
        conf, n = re.subn(pattern, replacement, conf)
        check(n > 0, f"deploy/nginx/fayin.conf: '{pattern}' not found; update the test's rewrites with the file")
    return conf


class TlsConnection(http.client.HTTPSConnection):
    """HTTPS to 127.0.0.1 that verifies the certificate for NAME (as a browser resolving NAME would)."""

    def __init__(self, port, context, source="127.0.0.1"):
        super().__init__(NAME, port, context=context, timeout=60)
        self.source = source  # the client's address: any of 127.0.0.0/8 reaches a listener on 127.0.0.1

    def connect(self):
        sock = socket.create_connection(("127.0.0.1", self.port), self.timeout, source_address=(self.source, 0))
        self.sock = self._context.wrap_socket(sock, server_hostname=self.host)


def read_head(sock):
    data = b""
    while b"\r\n\r\n" not in data:
        chunk = sock.recv(4096)
        if not chunk:
            break
        data += chunk
    head, _, rest = data.partition(b"\r\n\r\n")
    return head.decode("latin-1"), rest


def websocket_handshake(context, port, path, cookie):
    """Opens a TLS connection and asks for a WebSocket on path: (status line, headers, the socket)."""
    sock = context.wrap_socket(socket.create_connection(("127.0.0.1", port), 30), server_hostname=NAME)
    key = base64.b64encode(os.urandom(16)).decode()
    request = (f"GET {path} HTTP/1.1\r\nHost: {NAME}:{port}\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
               f"Sec-WebSocket-Key: {key}\r\nSec-WebSocket-Version: 13\r\nOrigin: https://{NAME}:{port}\r\n"
               + (f"Cookie: {cookie}\r\n" if cookie else "") + "\r\n")
    sock.sendall(request.encode())
    head, rest = read_head(sock)
    lines = head.split("\r\n")
    headers = {k.strip().lower(): v.strip() for k, _, v in (line.partition(":") for line in lines[1:])}
    return lines[0], headers, sock, key, rest


def read_frames(sock, data):
    """Server frames (unmasked) until a close frame or the end of the connection: their opcodes."""
    opcodes = []
    while True:
        while len(data) >= 2:
            length, at = data[1] & 0x7F, 2
            if length == 126:
                length, at = int.from_bytes(data[2:4], "big"), 4
            elif length == 127:
                length, at = int.from_bytes(data[2:10], "big"), 10
            if len(data) < at + length:
                break
            opcodes.append(data[0] & 0x0F)
            data = data[at + length:]
            if opcodes[-1] == 8:
                return opcodes
        chunk = sock.recv(65536)
        if not chunk:
            return opcodes
        data += chunk


def test(fayin, source):
    nginx = shutil.which("nginx") or "/usr/sbin/nginx"
    check(os.path.exists(nginx), "nginx is not installed (deploy/debian-packages.txt lists nginx-light)")
    tmp = tempfile.mkdtemp(prefix="fayin-nginx-test-")
    server = None
    proxy = None
    try:
        os.chmod(tmp, 0o755)  # nginx's workers run as nobody when the master is root
        for d in ("acme", "client_body", "proxy", "fastcgi", "uwsgi", "scgi"):
            os.mkdir(os.path.join(tmp, d))
        made = subprocess.run(["openssl", "req", "-x509", "-newkey", "ec", "-pkeyopt", "ec_paramgen_curve:P-256", "-nodes",
                               "-keyout", f"{tmp}/key.pem", "-out", f"{tmp}/cert.pem", "-days", "2", "-subj", f"/CN={NAME}",
                               "-addext", f"subjectAltName=DNS:{NAME}"], capture_output=True, text=True)
        check(made.returncode == 0, f"openssl req: {made.stderr}")

        db = os.path.join(tmp, "fayin.db")
        code, out, err = run(fayin, "user", "first-admin", "--db", db)
        check(code == 0, f"fayin user first-admin: {code} {err}")
        admin_password = one_time_password(out)
        server = Server(fayin, db, ["--public-host", NAME, "--web", os.path.join(source, "web"), "--trusted-proxy", "127.0.0.1"])

        tls_port, http_port = free_port(), free_port()
        with open(os.path.join(source, "deploy", "nginx", "fayin.conf")) as f:
            site = render(f.read(), tmp, tls_port, http_port, server.port)
        with open(f"{tmp}/fayin.conf", "w") as f:
            f.write(site)
        with open(f"{tmp}/nginx.conf", "w") as f:
            f.write(f"""# The test's main file: a prefix of its own, then the committed site file (rendered) as the http context.
worker_processes 1;
pid {tmp}/nginx.pid;
error_log {tmp}/error.log;
events {{ worker_connections 256; }}
http {{
  client_body_temp_path {tmp}/client_body;
  proxy_temp_path {tmp}/proxy;
  fastcgi_temp_path {tmp}/fastcgi;
  uwsgi_temp_path {tmp}/uwsgi;
  scgi_temp_path {tmp}/scgi;
  include {tmp}/fayin.conf;
}}
""")
        base = [nginx, "-p", tmp, "-e", f"{tmp}/error.log", "-c", f"{tmp}/nginx.conf"]
        tested = subprocess.run(base + ["-t"], capture_output=True, text=True)
        check(tested.returncode == 0, f"nginx -t: {tested.stderr}")
        proxy = subprocess.Popen(base + ["-g", "daemon off;"], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        deadline = time.monotonic() + 30
        while True:
            check(proxy.poll() is None, f"nginx exited: {proxy.stderr.read()}")
            try:
                socket.create_connection(("127.0.0.1", tls_port), 1).close()
                socket.create_connection(("127.0.0.1", http_port), 1).close()
                break
            except OSError:
                check(time.monotonic() < deadline, "nginx did not listen within 30 s")
                time.sleep(0.1)

        context = ssl.create_default_context(cafile=f"{tmp}/cert.pem")
        context.set_alpn_protocols(["http/1.1"])
        browser = Client(tls_port, host=NAME, origin=f"https://{NAME}:{tls_port}", connect=lambda: TlsConnection(tls_port, context))

        status, body, r = browser.call("GET", "/healthz")
        check(status == 200 and body == {"status": "ok"}, f"GET /healthz over TLS: {status} {body}")
        check(r.getheader("X-Request-Id"), "no X-Request-Id: the answer did not come from fayin")
        check((r.getheader("Strict-Transport-Security") or "").startswith("max-age="), "no HSTS header")
        with context.wrap_socket(socket.create_connection(("127.0.0.1", tls_port), 10), server_hostname=NAME) as s:
            check(s.version() in ("TLSv1.2", "TLSv1.3"), f"negotiated {s.version()}")
            print(f"TLS: {s.version()} {s.cipher()[0]}")
        warnings.simplefilter("ignore", DeprecationWarning)  # TLS 1.0/1.1 are deprecated: that is the point
        old = ssl.SSLContext(ssl.PROTOCOL_TLS_CLIENT)
        old.load_verify_locations(f"{tmp}/cert.pem")
        old.set_ciphers("DEFAULT:@SECLEVEL=0")
        old.minimum_version = ssl.TLSVersion.TLSv1
        old.maximum_version = ssl.TLSVersion.TLSv1_1
        try:
            old.wrap_socket(socket.create_connection(("127.0.0.1", tls_port), 10), server_hostname=NAME).close()
            check(False, "a TLS 1.1 handshake succeeded")
        except ssl.SSLError as e:  # the server's alert, not a client that would not offer TLS 1.1
            check(e.reason == "TLSV1_ALERT_PROTOCOL_VERSION", f"TLS 1.1 handshake: {e.reason}, not nginx's protocol_version alert")
            print(f"TLS 1.1 refused by nginx: {e.reason}")

        # /metrics is for the monitoring on the machine (fayin answers it without a session): not through the proxy.
        status, _, _ = browser.call("GET", "/metrics")
        check(status == 403, f"GET /metrics through the proxy: {status}, 403 expected")

        status, body, r = browser.call("GET", "/signin.html")
        check(status == 200 and b"<html" in body.lower(), f"GET /signin.html: {status}")

        # The Host and Origin rules work through the proxy: an unknown name is refused by fayin (421).
        status, body, _ = browser.call("GET", "/api/v1/session", headers={"Host": "evil.example"})
        check(status == 421 and body.get("error") == "misdirected_request", f"Host evil.example: {status} {body}")

        set_cookie = browser.sign_in("admin", admin_password, PASSWORD)
        check("Secure" in set_cookie and "HttpOnly" in set_cookie, f"session cookie: {set_cookie}")
        status, body, _ = browser.call("GET", "/api/v1/session")
        check(status == 200 and body["user"]["name"] == "admin", f"GET /api/v1/session: {status} {body}")
        # The client's address reaches fayin through X-Forwarded-For (--trusted-proxy 127.0.0.1): a client on
        # 127.0.0.2 that sends its own X-Forwarded-For is audited as 127.0.0.2, the address nginx appended.
        other = Client(tls_port, host=NAME, origin=f"https://{NAME}:{tls_port}",
                       connect=lambda: TlsConnection(tls_port, context, source="127.0.0.2"))
        status, body, _ = other.call("POST", "/api/v1/session", {"name": "admin", "password": "not the password"},
                                     headers={"X-Forwarded-For": "203.0.113.9"})
        check(status == 401, f"wrong password from 127.0.0.2: {status} {body}")
        status, body, _ = browser.call("GET", "/api/v1/audit?limit=5")
        failed = [e for e in body.get("entries", []) if e["action"] == "login_failed"]
        check(status == 200 and failed and failed[0]["address"] == "127.0.0.2",
              f"audit of the failed sign-in from 127.0.0.2: {status} {failed[:1]} (its address expected, not 203.0.113.9 or 127.0.0.1)")
        print("client address through the proxy:", failed[0]["address"])
        status, body, _ = browser.call("POST", "/api/v1/texts", {"text": "zhi1"}, headers={"Origin": "https://evil.example"})
        check(status == 403 and body.get("error") == "bad_origin", f"foreign Origin: {status} {body}")
        status, body, _ = browser.call("POST", "/api/v1/texts", {"text": "zhi1"})
        check(status == 200, f"POST /api/v1/texts through the proxy: {status} {body}")
        big = b'{"text":"' + b"a" * (1536 * 1024) + b'"}'
        status, body, r = browser.call("POST", "/api/v1/texts", big)
        check(status == 413 and not r.getheader("X-Request-Id"),
              f"1.5 MiB body: {status}, X-Request-Id {r.getheader('X-Request-Id')}: the proxy's 413 expected, before fayin")

        line, headers, sock, key, rest = websocket_handshake(context, tls_port, "/api/v1/stream", browser.cookie)
        expected = base64.b64encode(hashlib.sha1((key + "258EAFA5-E914-47DA-95CA-C5AB0DC85B11").encode()).digest()).decode()
        check(line.startswith("HTTP/1.1 101"), f"WebSocket /api/v1/stream through TLS: {line} {headers}")
        check(headers.get("sec-websocket-accept") == expected, f"Sec-WebSocket-Accept {headers.get('sec-websocket-accept')}")
        mask = os.urandom(4)
        payload = (1000).to_bytes(2, "big")
        sock.sendall(bytes([0x88, 0x80 | len(payload)]) + mask + bytes(b ^ mask[i % 4] for i, b in enumerate(payload)))
        sock.settimeout(10)
        opcodes = read_frames(sock, rest)
        check(8 in opcodes, f"no close frame back through the tunnel (frames {opcodes})")
        sock.close()
        print(f"WebSocket /api/v1/stream: {line}, close frame echoed")

        line, headers, sock, _, rest = websocket_handshake(context, tls_port, "/api/v1/rooms/live", "")
        sock.close()
        check(line.startswith("HTTP/1.1 401"), f"WebSocket /api/v1/rooms/live without a session: {line} (fayin's 401 expected)")

        plain = http.client.HTTPConnection("127.0.0.1", http_port, timeout=30)
        plain.request("GET", "/api/v1/session?x=1", headers={"Host": NAME})
        r = plain.getresponse()
        r.read()
        check(r.status == 301 and r.getheader("Location") == f"https://{NAME}/api/v1/session?x=1",
              f"plain HTTP: {r.status} Location {r.getheader('Location')}")
        plain.close()
        print("plain HTTP redirected to", r.getheader("Location"))

        with open(f"{tmp}/fayin.access.log") as f:
            log = f.read()
        check("/api/v1/session" in log and "x=1" not in log, f"access log keeps query strings: {log[-300:]!r}")
    finally:
        if proxy and proxy.poll() is None:
            proxy.terminate()
            try:
                proxy.wait(timeout=20)
            except subprocess.TimeoutExpired:
                proxy.kill()
                proxy.wait()
        if server:
            server.stop()
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main(test)
