"""The Server-Sent Events hub: each listener of ``GET /api/events`` has a bounded queue of frames;
publishing (from any thread) puts one frame on every queue and wakes the listeners' streams on
the server's event loop. Closing the hub ends every stream."""

from __future__ import annotations

import asyncio
import collections
import contextlib
import json
import threading
from collections.abc import AsyncGenerator
from typing import Any

KEEP_ALIVE_S = 15.0
MAX_QUEUED = 256

KEEP_ALIVE_FRAME = b": keep-alive\n\n"
RETRY_FRAME = b"retry: 1000\n\n"
_CLOSED = b""  # the end of the stream (no real frame is empty)


def sse_frame(event: str, data: Any) -> bytes:
    """One event as the text/event-stream wire format."""
    return f"event: {event}\ndata: {json.dumps(data, separators=(',', ':'))}\n\n".encode()


class _Listener:
    """One stream's queue: the oldest frames go when it is full (a slow listener loses old
    events rather than holding the server up)."""

    def __init__(self, role: str, loop: asyncio.AbstractEventLoop) -> None:
        self.role = role
        self.loop = loop
        self.frames: collections.deque[bytes] = collections.deque(maxlen=MAX_QUEUED)
        self.wake = asyncio.Event()

    def put(self, frame: bytes) -> None:
        self.frames.append(frame)
        with contextlib.suppress(RuntimeError):  # the loop has closed: nobody is listening
            self.loop.call_soon_threadsafe(self.wake.set)


class EventHub:
    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._listeners: list[_Listener] = []
        self._closed = False

    def count(self, role: str | None = None) -> int:
        """How many listeners there are (of one role: `display`, `remote`)."""
        with self._lock:
            return sum(1 for li in self._listeners if role is None or li.role == role)

    def publish(self, event: str, data: Any) -> int:
        """Sends an event to every listener; returns how many display pages listen."""
        frame = sse_frame(event, data)
        with self._lock:
            targets = list(self._listeners)
        for li in targets:
            li.put(frame)
        return sum(1 for li in targets if li.role == "display")

    async def stream(self, role: str = "display", keep_alive_s: float = KEEP_ALIVE_S) -> AsyncGenerator[bytes, None]:
        """The frames for one listener (a `display` page, or a `remote` page that only watches),
        a keep-alive comment when idle, until the hub closes. The listener is registered before
        the first frame (a retry hint) is yielded, and forgotten when the stream ends or is
        cancelled (the client went away)."""
        listener = _Listener(role, asyncio.get_running_loop())
        with self._lock:
            if self._closed:
                return
            self._listeners.append(listener)
        try:
            yield RETRY_FRAME
            while True:
                if not listener.frames:
                    try:
                        await asyncio.wait_for(listener.wake.wait(), keep_alive_s)
                    except TimeoutError:
                        yield KEEP_ALIVE_FRAME
                        continue
                listener.wake.clear()
                while listener.frames:
                    frame = listener.frames.popleft()
                    if frame == _CLOSED:
                        return
                    yield frame
        finally:
            with self._lock:
                if listener in self._listeners:
                    self._listeners.remove(listener)

    def close(self) -> None:
        with self._lock:
            self._closed = True
            targets = list(self._listeners)
        for li in targets:
            li.put(_CLOSED)
