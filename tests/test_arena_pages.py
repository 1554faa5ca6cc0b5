"""The display page as one screen of an arena, in headless Chromium (docs/arena.md): where screen
k puts the map (a straight and a quarter-turned screen), the arrangement dragged on one page and
followed by the others, the pages' start through the server, and the shared clock's estimator on
exchanges with a known offset and drift."""

from __future__ import annotations

import json
import time
from collections.abc import Iterator
from typing import Any

import pytest
from playwright.sync_api import Browser, Page
from server_http import get, post

import ozomapf
from ozomapf import _core, render
from ozomapf.server import start_server
from ozomapf.server.layout import parse_layout

PX_PER_MM = 3.0
LAYOUT = """\
[map]
x_mm = 10
y_mm = 20

[[screen]]
name = "tablet"
device = "tablet-10"
x_mm = 0
y_mm = 0

[[screen]]
name = "turned"
width_mm = 140
height_mm = 65
x_mm = 230
y_mm = 0
rotation_deg = 90
"""


@pytest.fixture(scope="module")
def browser() -> Iterator[Browser]:
    assert render.find_chromium() is not None, render.CHROMIUM_HELP
    with render.chromium() as b:
        yield b


@pytest.fixture(scope="module")
def server() -> Iterator[Any]:
    inst = ozomapf.load_instance("snake")
    result = ozomapf.solve(inst, semantics="standard")
    assert result.plan is not None
    assert ozomapf.validate(inst, result.plan, semantics="standard").ok
    show = _core.compile_show(inst, result.plan)
    d = json.loads(show)["display"]
    with start_server(show, port=0, layout=parse_layout(LAYOUT, "arena.toml", d["width_mm"], d["height_mm"])) as h:
        yield h


def open_screen(browser: Browser, server: Any, k: int, extra: str = "") -> Page:
    s = get(server.base_url, "/api/arena").json()["layout"]["screens"][k]
    viewport = {"width": round(s["width_mm"] * PX_PER_MM), "height": round(s["height_mm"] * PX_PER_MM)}
    page = browser.new_page(viewport=viewport)
    page.set_default_timeout(20_000)
    errors: list[str] = []
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.goto(f"{server.base_url}/display/?screen={k}&px_per_mm={PX_PER_MM}{extra}")
    page.wait_for_function("document.body.dataset.ready === '1'")
    assert not errors, errors
    return page


def expected_css(layout: dict[str, Any], k: int, p: tuple[float, float]) -> tuple[float, float]:
    """Where map point p lies on screen k: the arena point in the screen's own picture, in px."""
    s = layout["screens"][k]
    ax, ay = p[0] + layout["map"]["x_mm"], p[1] + layout["map"]["y_mm"]
    fw, fh = (s["height_mm"], s["width_mm"]) if s["rotation_deg"] in (90, 270) else (s["width_mm"], s["height_mm"])
    dx, dy = ax - s["x_mm"], ay - s["y_mm"]
    u, v = {0: (dx, dy), 90: (dy, fw - dx), 180: (fw - dx, fh - dy), 270: (fh - dy, dx)}[s["rotation_deg"]]
    return u * PX_PER_MM, v * PX_PER_MM


POINTS = [(0.0, 0.0), (52.0, 26.0), (300.0, 100.0), (500.0, 10.0)]


def test_each_screen_draws_its_part_of_the_arena(browser: Browser, server: Any) -> None:
    layout = get(server.base_url, "/api/arena").json()["layout"]
    for k in (0, 1):
        page = open_screen(browser, server, k)
        try:
            for p in POINTS:
                got = page.evaluate("(p) => ozomapf.toScreen(p)", list(p))
                want = expected_css(layout, k, p)
                assert got == pytest.approx(want, abs=1e-6), (k, p)
            assert page.evaluate("ozomapf.state().screen") == k
        finally:
            page.close()


def test_the_arrangement_is_dragged_on_one_page_and_followed_by_the_others(browser: Browser, server: Any) -> None:
    before = get(server.base_url, "/api/arena").json()["layout"]
    arranging = open_screen(browser, server, 0, "&arrange=1")
    other = open_screen(browser, server, 1)
    try:
        box = arranging.locator('.arena-screen[data-screen="1"]').bounding_box()
        assert box is not None
        x, y = box["x"] + box["width"] / 2, box["y"] + box["height"] / 2
        arranging.mouse.move(x, y)
        arranging.mouse.down()
        arranging.mouse.move(x + 40, y + 10, steps=4)
        arranging.mouse.up()
        after = _wait_layout(server, before["version"] + 1)
        moved, was = after["screens"][1], before["screens"][1]
        assert moved["x_mm"] > was["x_mm"] and moved["y_mm"] > was["y_mm"]
        assert after["screens"][0] == before["screens"][0]
        # The other page places the map by the new arrangement.
        other.wait_for_function(
            "(want) => Math.abs(ozomapf.toScreen([52, 26])[1] - want) < 1e-6",
            arg=expected_css(after, 1, (52.0, 26.0))[1],
        )
    finally:
        arranging.close()
        other.close()


def _wait_layout(server: Any, version: int) -> dict[str, Any]:
    deadline = time.monotonic() + 10
    while time.monotonic() < deadline:
        layout: dict[str, Any] = get(server.base_url, "/api/arena").json()["layout"]
        if layout["version"] >= version:
            return layout
        time.sleep(0.05)
    raise AssertionError("the arrangement did not reach the server")


def test_start_on_one_page_starts_every_page(browser: Browser, server: Any) -> None:
    post(server.base_url, "/api/readiness", {"all": True})  # every robot checked: the pages may start
    pages = [open_screen(browser, server, k) for k in (0, 1)]
    try:
        pages[0].evaluate("ozomapf.start()")
        for p in pages:
            p.wait_for_function("ozomapf.state().running && ozomapf.state().t_s > -2.5")
        pages[1].evaluate("ozomapf.pause()")
        for p in pages:
            p.wait_for_function("!ozomapf.state().running")
        t = [p.evaluate("ozomapf.state().t_s") for p in pages]
        assert t[0] == pytest.approx(t[1], abs=1e-9)  # one paused timeline
        pages[0].evaluate("ozomapf.reset()")
        for p in pages:
            p.wait_for_function("ozomapf.state().phase === 'ready'")
    finally:
        for p in pages:
            p.close()


def test_the_clock_estimate_recovers_a_known_offset_and_drift(browser: Browser, server: Any) -> None:
    """Exchanges every 0.5 s over 40 s with offset 1234.5 ms and drift -300 ppm; each way takes
    5..25 ms (seeded), and every fifth answer is held up 60 ms on its way back."""
    page = open_screen(browser, server, 0)
    try:
        got = page.evaluate(
            """async () => {
              const { estimateOffset } = await import("./shared-clock.js");
              let seed = 7;
              const rand = () => ((seed = (seed * 16807) % 2147483647) / 2147483647);
              const samples = [];
              for (let i = 0; i < 80; i++) {
                const t0 = 1000 + i * 500;
                const up = 5 + 20 * rand();
                const down = 5 + 20 * rand() + (i % 5 === 0 ? 60 : 0);
                const server = t0 + up + 1234.5 - 300e-6 * (t0 + up);
                const t3 = t0 + up + down;
                samples.push({ local: (t0 + t3) / 2, offset: server - (t0 + t3) / 2, delay: t3 - t0 });
              }
              const e = estimateOffset(samples.slice(-64));
              const at = 40000;
              return { offset: e.a + e.b * (at - e.ref), truth: 1234.5 - 300e-6 * at, drift_ppm: e.b * 1e6 };
            }"""
        )
        assert got["offset"] == pytest.approx(got["truth"], abs=3.0)
        assert got["drift_ppm"] == pytest.approx(-300, abs=150)
    finally:
        page.close()


def test_the_readiness_marks_follow_a_new_arrangement(browser: Browser, server: Any) -> None:
    """A new arrangement moves the map on a screen whose window keeps its size: the checklist's marks
    at the start tiles must move with it (they once waited for a change of the window's size)."""
    before = get(server.base_url, "/api/arena").json()["layout"]
    page = open_screen(browser, server, 0)
    mark_at_start = """() => {
        const a = window.ozomapf.show().agents[0];
        const t = window.ozomapf.show().display.tile_mm;
        const [x, y] = window.ozomapf.toScreen([a.start[0] * t, a.start[1] * t]);
        const m = document.querySelector(`.ready-mark[data-robot="${a.name}"]`);
        if (!m) return false;
        const r = m.getBoundingClientRect();
        return Math.abs(r.left - x) < 1 && Math.abs(r.top - y) < 1;
    }"""
    try:
        page.wait_for_function(mark_at_start)
        screens = [{k: s[k] for k in ("x_mm", "y_mm", "rotation_deg")} for s in before["screens"]]
        screens[0]["x_mm"] += 12
        screens[0]["y_mm"] += 7
        r = post(server.base_url, "/api/arena/layout", {"screens": screens})
        assert r.status == 200
        want = expected_css(_wait_layout(server, before["version"] + 1), 0, (0.0, 0.0))
        page.wait_for_function("(want) => Math.abs(ozomapf.toScreen([0, 0])[0] - want) < 1e-6", arg=want[0])
        page.wait_for_function(mark_at_start, timeout=5_000)
    finally:
        page.close()
        back = [{k: s[k] for k in ("x_mm", "y_mm", "rotation_deg")} for s in before["screens"]]
        post(server.base_url, "/api/arena/layout", {"screens": back})
