"""Remote control over Server-Sent Events: a command posted to /api/remote reaches every page
listening on /api/events; the display's state posted to /api/state reaches the remote page."""

from __future__ import annotations

import asyncio
import time
from collections.abc import Iterator

import pytest
from server_http import EventStream, get, post

from ozomapf.server import start_server
from ozomapf.server.events import KEEP_ALIVE_FRAME, MAX_QUEUED, EventHub


@pytest.fixture
def server() -> Iterator[object]:
    with start_server('{"show": 1}', port=0) as h:
        yield h


def test_remote_commands_reach_a_listening_display(server) -> None:
    display = EventStream.open(server.base_url)
    try:
        for command in ("start", "pause", "start", "reset"):
            answer = post(server.base_url, "/api/remote", {"command": command})
            assert answer.status == 200 and answer.json() == {"ok": True, "listeners": 1}
            assert display.next_event() == ("remote", {"command": command})
    finally:
        display.close()


def test_every_listener_gets_the_command(server) -> None:
    listeners = [EventStream.open(server.base_url) for _ in range(3)]
    try:
        assert post(server.base_url, "/api/remote", {"command": "pause"}).json()["listeners"] == 3
        for listener in listeners:
            assert listener.next_event() == ("remote", {"command": "pause"})
    finally:
        for listener in listeners:
            listener.close()


def test_an_unknown_command_is_refused(server) -> None:
    answer = post(server.base_url, "/api/remote", {"command": "explode"})
    assert answer.status == 400
    assert "start, pause, reset" in answer.json()["error"]["message"]


def test_with_no_display_listening_the_remote_is_told(server) -> None:
    assert post(server.base_url, "/api/remote", {"command": "start"}).json() == {"ok": True, "listeners": 0}


def test_the_display_state_reaches_the_remote(server) -> None:
    assert get(server.base_url, "/api/state").json() == {"display": None, "age_s": None}
    remote = EventStream.open(server.base_url)
    try:
        state = {"phase": "running", "t_s": 3.5, "duration_s": 40.0, "agents": 6, "title": "snake"}
        assert post(server.base_url, "/api/state", state).json() == {"ok": True}
        assert remote.next_event() == ("state", state)
    finally:
        remote.close()
    snapshot = get(server.base_url, "/api/state").json()
    assert snapshot["display"] == state and 0 <= snapshot["age_s"] < 5


def test_an_oversized_state_is_refused(server) -> None:
    answer = post(server.base_url, "/api/state", {"junk": "x" * 20000})
    assert answer.status == 413


def test_stopping_the_server_ends_the_streams() -> None:
    with start_server("{}", port=0) as h:
        listener = EventStream.open(h.base_url)
    try:
        with pytest.raises(EOFError):
            listener.next_event(timeout_s=5)
    finally:
        listener.close()


def test_a_slow_listener_loses_old_events_not_the_server() -> None:
    async def listen() -> None:
        hub = EventHub()
        stream = hub.stream(keep_alive_s=0.05)
        assert (await anext(stream)).startswith(b"retry:")
        for i in range(1000):
            assert hub.publish("remote", {"command": "start", "i": i}) == 1
        kept = [await anext(stream) for _ in range(MAX_QUEUED)]
        assert b'"i":744}' in kept[0] and b'"i":999}' in kept[-1]
        assert await anext(stream) == KEEP_ALIVE_FRAME  # nothing more was queued
        hub.close()
        assert [frame async for frame in stream] == []
        assert hub.count() == 0

    asyncio.run(listen())


def test_remote_pages_watch_but_are_not_counted_as_displays(server) -> None:
    remote = EventStream.open(server.base_url, "/api/events?role=remote")
    try:
        assert post(server.base_url, "/api/remote", {"command": "start"}).json()["listeners"] == 0
        assert remote.next_event() == ("remote", {"command": "start"})
        post(server.base_url, "/api/state", {"phase": "paused"})
        assert remote.next_event() == ("state", {"phase": "paused"})
    finally:
        remote.close()


def test_a_listener_that_goes_away_is_forgotten(server) -> None:
    listener = EventStream.open(server.base_url)
    assert server.app.hub.count("display") == 1
    listener.close()
    deadline = time.monotonic() + 10
    while server.app.hub.count("display") and time.monotonic() < deadline:
        post(server.base_url, "/api/remote", {"command": "pause"})  # the write to the closed socket fails
        time.sleep(0.05)
    assert server.app.hub.count("display") == 0
