"""uvicorn's HTTP/1.1 protocol (h11) with the deadlines and the connection cap it lacks
(docs/server.md "Limits"):

- a request deadline: a connection's request (headers and body) must be fully received within
  REQUEST_TIMEOUT_S of its first byte (or of the connection's opening); a half-sent request is
  answered 408 and closed. uvicorn's keep-alive timeout alone covers only the time after an
  answer, and is cancelled by the first byte of the next request (measured: a connection that
  sends its headers one byte at a time, or nothing at all, stays open for good);
- a write stall deadline: a client that takes no data of an answer for WRITE_STALL_TIMEOUT_S is
  cut off (its answer, or its event stream, ends);
- a cap of MAX_CONNECTIONS: one more closes the oldest connection that is still sending its
  request or idle between requests (so a flood of half-sent requests cannot lock out a real
  one); when every connection is answering, the new one is answered 503 and closed.
"""

from __future__ import annotations

import asyncio
from typing import Any

import h11
from uvicorn.protocols.http.h11_impl import H11Protocol

from . import limits

_408 = b"HTTP/1.1 408 Request Timeout\r\ncontent-type: application/json\r\nconnection: close\r\ncontent-length: "
_503 = b"HTTP/1.1 503 Service Unavailable\r\ncontent-type: application/json\r\nconnection: close\r\ncontent-length: "


def _raw_answer(head: bytes, kind: str, message: str) -> bytes:
    body = f'{{"error": {{"kind": "{kind}", "message": "{message}"}}}}'.encode()
    return head + str(len(body)).encode() + b"\r\n\r\n" + body


TIMEOUT_ANSWER = _raw_answer(
    _408, "timeout", f"the request was not sent within {limits.REQUEST_TIMEOUT_S:g} s: the connection is closed"
)
BUSY_ANSWER = _raw_answer(_503, "busy", f"the server has {limits.MAX_CONNECTIONS} connections open: try again")


class GuardedH11Protocol(H11Protocol):
    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self._request_deadline: asyncio.TimerHandle | None = None
        self._write_deadline: asyncio.TimerHandle | None = None
        # The connections of this server that are sending a request or idle, oldest first (a
        # dict keeps insertion order): the ones that may be closed to make room.
        waiting = getattr(self.server_state, "ozomapf_waiting", None)
        if waiting is None:
            waiting = {}
            self.server_state.ozomapf_waiting = waiting  # type: ignore[attr-defined]
        self._waiting: dict[GuardedH11Protocol, None] = waiting

    # -- the connection cap -------------------------------------------------------------------

    def connection_made(self, transport: asyncio.Transport) -> None:  # type: ignore[override]
        super().connection_made(transport)
        self._arm_request_deadline()
        if len(self.connections) > limits.MAX_CONNECTIONS:
            victim = next(iter(self._waiting), None)
            if victim is None:
                self._close_with(BUSY_ANSWER)
                return
            self._waiting.pop(victim)
            victim._close_with(TIMEOUT_ANSWER if victim._half_sent() else b"")
        self._set_waiting(True)

    def _set_waiting(self, waiting: bool) -> None:
        """Waiting: sending a request or idle (to the end of the order); else its whole request is
        being answered."""
        self._waiting.pop(self, None)
        if waiting:
            self._waiting[self] = None

    def _half_sent(self) -> bool:
        return self.conn.their_state is h11.SEND_BODY or (
            self.conn.their_state is h11.IDLE and bool(self.conn.trailing_data[0])
        )

    def _closing(self) -> bool:
        return self.transport is None or self.transport.is_closing()

    def _close_with(self, answer: bytes) -> None:
        if self._closing():
            return
        if answer and (self.cycle is None or not self.cycle.response_started):
            self.transport.write(answer)
        self.transport.close()

    # -- the request deadline -----------------------------------------------------------------

    def _arm_request_deadline(self) -> None:
        if self._request_deadline is None:
            self._request_deadline = self.loop.call_later(limits.REQUEST_TIMEOUT_S, self._request_timed_out)

    def _disarm_request_deadline(self) -> None:
        if self._request_deadline is not None:
            self._request_deadline.cancel()
            self._request_deadline = None

    def _request_timed_out(self) -> None:
        self._request_deadline = None
        if self.cycle is not None and self.cycle.response_started:
            return  # being answered (the application has what it needs)
        self._close_with(TIMEOUT_ANSWER)

    def data_received(self, data: bytes) -> None:
        if self.conn.their_state is h11.IDLE or self.conn.their_state is h11.SEND_BODY:
            self._arm_request_deadline()
        super().data_received(data)
        if self.conn.their_state is h11.DONE or self.conn.their_state is h11.MUST_CLOSE:
            self._disarm_request_deadline()
            if self.cycle is not None and not self.cycle.response_complete:
                self._set_waiting(False)  # the whole request is with the application

    def on_response_complete(self) -> None:
        super().on_response_complete()
        if self._half_sent():
            self._arm_request_deadline()
        if not self._closing():
            self._set_waiting(True)

    def connection_lost(self, exc: Exception | None) -> None:
        self._set_waiting(False)
        self._disarm_request_deadline()
        self._disarm_write_deadline()
        super().connection_lost(exc)

    # -- the write stall deadline -------------------------------------------------------------

    def pause_writing(self) -> None:
        super().pause_writing()
        if self._write_deadline is None:
            self._write_deadline = self.loop.call_later(limits.WRITE_STALL_TIMEOUT_S, self._write_stalled)

    def resume_writing(self) -> None:
        self._disarm_write_deadline()
        super().resume_writing()

    def _disarm_write_deadline(self) -> None:
        if self._write_deadline is not None:
            self._write_deadline.cancel()
            self._write_deadline = None

    def _write_stalled(self) -> None:
        self._write_deadline = None
        if not self._closing():
            self.transport.abort()
