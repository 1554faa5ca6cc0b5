"""HTTP helpers for the server tests: real requests to a real server on 127.0.0.x, with
timeouts, and a small Server-Sent Events reader."""

from __future__ import annotations

import http.client
import json
import os
import signal
import socket
import subprocess
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any
from urllib.parse import urlsplit

TIMEOUT_S = 10.0


@dataclass
class Answer:
    status: int
    headers: dict[str, str]
    body: bytes

    def json(self) -> Any:
        return json.loads(self.body)


def request(
    base_url: str,
    method: str,
    path: str,
    body: Any = None,
    *,
    headers: dict[str, str] | None = None,
    raw: bytes | None = None,
    content_type: str = "application/json",
    timeout_s: float = TIMEOUT_S,
) -> Answer:
    """One request; `body` is sent as JSON (or `raw` as is); `timeout_s` bounds each wait."""
    u = urlsplit(base_url)
    conn = http.client.HTTPConnection(u.hostname or "127.0.0.1", u.port, timeout=timeout_s)
    try:
        hdrs = dict(headers or {})
        data = raw if raw is not None else (json.dumps(body).encode() if body is not None else None)
        if data is not None:
            hdrs.setdefault("Content-Type", content_type)
        conn.request(method, path, body=data, headers=hdrs)
        r = conn.getresponse()
        return Answer(r.status, {k.lower(): v for k, v in r.getheaders()}, r.read())
    finally:
        conn.close()


def get(base_url: str, path: str, **kw: Any) -> Answer:
    return request(base_url, "GET", path, **kw)


def post(base_url: str, path: str, body: Any = None, **kw: Any) -> Answer:
    return request(base_url, "POST", path, body, **kw)


@dataclass
class EventStream:
    """A listener on /api/events: `next_event()` returns (event, data) or raises TimeoutError."""

    conn: http.client.HTTPConnection
    response: http.client.HTTPResponse
    pending: list[str] = field(default_factory=list)

    @staticmethod
    def open(base_url: str, path: str = "/api/events", headers: dict[str, str] | None = None) -> EventStream:
        u = urlsplit(base_url)
        conn = http.client.HTTPConnection(u.hostname or "127.0.0.1", u.port, timeout=TIMEOUT_S)
        conn.request("GET", path, headers=headers or {})
        response = conn.getresponse()
        if response.status != 200:
            raise AssertionError(f"events answered {response.status}: {response.read()!r}")
        stream = EventStream(conn, response)
        stream._read_frame()  # the retry hint: the listener is registered once it is read
        return stream

    def _read_frame(self) -> list[str]:
        lines: list[str] = []
        while True:
            line = self.response.readline()
            if not line:
                raise EOFError("the event stream ended")
            text = line.decode().rstrip("\n")
            if text == "":
                if lines:
                    return lines
                continue
            lines.append(text)

    def next_event(self, timeout_s: float = TIMEOUT_S) -> tuple[str, Any]:
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            frame = self._read_frame()
            if frame[0].startswith(":"):
                continue
            fields = dict(line.split(": ", 1) for line in frame if ": " in line)
            if "event" in fields:
                return fields["event"], json.loads(fields.get("data", "null"))
        raise TimeoutError("no event in time")

    def close(self) -> None:
        self.response.close()
        self.conn.close()


class ServerProcess:
    """`ozomapf edit INSTANCE --port 0 --no-browser` as a real process, its stdout and stderr
    in files: its base URL, its memory (from /proc), what it printed."""

    def __init__(self, instance: str, folder: Path) -> None:
        self.out = folder / "server.out"
        self.err = folder / "server.err"
        with self.out.open("w") as out, self.err.open("w") as err:
            self.proc = subprocess.Popen(
                [sys.executable, "-m", "ozomapf.cli", "edit", instance, "--port", "0", "--no-browser"],
                stdout=out,
                stderr=err,
                stdin=subprocess.DEVNULL,
                env={**os.environ, "PYTHONUNBUFFERED": "1"},
            )
        deadline = time.monotonic() + 30
        self.base_url = ""
        while time.monotonic() < deadline and not self.base_url:
            for line in self.out.read_text().splitlines():
                parts = line.split()
                if len(parts) == 2 and parts[0] == "editor:":
                    self.base_url = parts[1].split("/editor/")[0]
            if self.proc.poll() is not None:
                break
            time.sleep(0.05)
        if not self.base_url:
            self.proc.kill()
            raise AssertionError(f"the server printed no URL: {self.err.read_text()}")
        u = urlsplit(self.base_url)
        self.address = (u.hostname or "127.0.0.1", u.port or 0)

    def status(self, field_name: str) -> int:
        """A field of /proc/PID/status in bytes (VmRSS, VmHWM)."""
        for line in Path(f"/proc/{self.proc.pid}/status").read_text().splitlines():
            if line.startswith(f"{field_name}:"):
                return int(line.split()[1]) * 1024
        raise AssertionError(f"no {field_name} in /proc/{self.proc.pid}/status")

    def stderr(self) -> str:
        return self.err.read_text()

    def stop(self) -> int:
        self.proc.send_signal(signal.SIGINT)
        try:
            return self.proc.wait(timeout=15)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            raise


def raw_connection(address: tuple[str, int], data: bytes = b"", timeout_s: float = TIMEOUT_S) -> socket.socket:
    """A TCP connection that sends `data` (a part of a request, or nothing) and no more."""
    sock = socket.create_connection(address, timeout=timeout_s)
    if data:
        sock.sendall(data)
    return sock


def read_until_closed(sock: socket.socket, timeout_s: float) -> bytes:
    """What the server sends until it closes the connection; TimeoutError if it keeps it open."""
    sock.settimeout(timeout_s)
    got = b""
    deadline = time.monotonic() + timeout_s
    try:
        while time.monotonic() < deadline:
            chunk = sock.recv(65536)
            if not chunk:
                return got
            got += chunk
    except ConnectionResetError:
        return got
    except TimeoutError:
        pass
    raise TimeoutError(f"the connection is still open after {timeout_s} s (got {got[:80]!r})")
