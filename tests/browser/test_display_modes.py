"""The page's other drawing modes and its wake lock: "full" draws every agent's whole path (the
paper's Fig. 8; each agent in its own color and lane), "sharp" draws the animated segment with
sharp turns (through the tile centre where "robot" draws the arc); where the Wake Lock API is
missing the page keeps the screen awake with a muted looping video."""

from __future__ import annotations

import json
import math
from typing import Any

from display_helpers import (
    reference_frame,
    screenshot,
    show_of,
)
from playwright.sync_api import Browser

from ozomapf import render

PX_PER_MM = 2.5


def px(img: Any, pt: tuple[float, float]) -> tuple[int, int, int]:
    rgb: tuple[int, int, int] = img.getpixel((math.floor(pt[0] * PX_PER_MM), math.floor(pt[1] * PX_PER_MM)))
    return rgb


# Each agent's full-plan color (as the canvas stores it) and lane offset, from the page.
LANES = """() => window.ozomapf.fullPlanLanes().map((lane) => {
    const ctx = document.createElement("canvas").getContext("2d");
    ctx.fillStyle = lane.color;
    ctx.fillRect(0, 0, 1, 1);
    return { offset_mm: lane.offset_mm, rgb: [...ctx.getImageData(0, 0, 1, 1).data.slice(0, 3)] };
})"""


def test_full_mode_draws_every_whole_path(chromium_browser: Browser) -> None:
    show_json = show_of("rotation")
    show = json.loads(show_json)
    with render.show_page(chromium_browser, show_json, px_per_mm=PX_PER_MM, mode="full") as page:
        page.evaluate("() => window.ozomapf.seek(0)")
        img = screenshot(page)
        lanes = page.evaluate(LANES)
    for agent, lane in zip(show["agents"], lanes, strict=True):
        lines = [p for p in agent["path"] if p["kind"] == "line" and p["s1_mm"] - p["s0_mm"] > 10]
        d = lane["offset_mm"]
        hits = 0
        for p in lines:
            # Points along the piece (another agent's path may cross it at one of them).
            along = [[a + (b - a) * f + d for a, b in zip(p["from"], p["to"], strict=True)] for f in (0.3, 0.5, 0.7)]
            hits += any(px(img, (x, y)) == tuple(lane["rgb"]) for x, y in along)
        # Every straight piece of the path is there, in the agent's color and lane.
        assert hits == len(lines), (agent["name"], hits, len(lines))


def test_sharp_mode_turns_through_the_tile_centre(chromium_browser: Browser) -> None:
    show_json = show_of("rotation")
    show = json.loads(show_json)
    tile = show["display"]["tile_mm"]
    # An agent in the middle of a turn: the planned position at the middle of an arc.
    found = None
    for agent in show["agents"]:
        for arc in (p for p in agent["path"] if p["kind"] == "arc"):
            for (t0, v0), (t1, v1) in zip(agent["keyframes"]["p"], agent["keyframes"]["p"][1:], strict=False):
                mid = (arc["s0_mm"] + arc["s1_mm"]) / 2
                if v0 <= mid <= v1 and v1 > v0:
                    found = (agent, arc, t0 + (t1 - t0) * (mid - v0) / (v1 - v0))
                    break
            if found:
                break
        if found:
            break
    assert found is not None
    agent, arc, t = found
    ref = next(x for x in reference_frame(show_json, t)["agents"] if x["name"] == agent["name"])
    assert ref["ends"]["tail"] < (arc["s0_mm"] + arc["s1_mm"]) / 2 < ref["ends"]["head"] + 1e-9
    # The tile centre of the turn: the corner opposite the arc's centre.
    cx, cy = arc["center"]
    r = arc["radius_mm"]
    a0, a1 = math.radians(arc["start_deg"]), math.radians(arc["start_deg"] + arc["sweep_deg"])
    corner = (cx + r * math.cos(a0) + r * math.cos(a1), cy + r * math.sin(a0) + r * math.sin(a1))
    assert math.floor(corner[0] / tile) + 0.5 == corner[0] / tile
    with render.show_page(chromium_browser, show_json, px_per_mm=PX_PER_MM, mode="sharp") as page:
        page.evaluate("(t) => window.ozomapf.seek(t)", t)
        sharp = screenshot(page)
        page.evaluate("() => window.ozomapf.setMode('robot')")
        robot = screenshot(page)
    assert px(sharp, corner) == tuple(show["colors"]["middle"])
    assert min(px(robot, corner)) > 150  # the arc keeps away from the tile centre
    # A point of the arc a little behind the planned position is on the line in robot mode only.
    a_behind = a0 + (a1 - a0) * 0.3
    on_arc = (cx + r * math.cos(a_behind), cy + r * math.sin(a_behind))
    assert min(px(sharp, on_arc)) > 150
    assert px(robot, on_arc) in {tuple(show["colors"][k]) for k in ("head", "middle", "tail")}


def test_without_the_wake_lock_api_a_muted_video_keeps_the_screen_awake(
    chromium_browser: Browser, tmp_path: Any
) -> None:
    path = tmp_path / "snake.html"
    path.write_text(render.standalone_html(show_of("snake")), encoding="utf-8")
    ctx = chromium_browser.new_context(viewport={"width": 900, "height": 500})
    try:
        page = ctx.new_page()
        page.goto(path.as_uri())
        page.wait_for_function("document.body.dataset.ready === '1'")
        page.keyboard.press(" ")  # a user gesture: the native lock (a file:// page is a secure context)
        page.wait_for_function("() => window.ozomapf.state().wake_lock !== 'off'")
        assert page.evaluate("() => window.ozomapf.state().wake_lock") in ("wake-lock", "video")
        ctx.add_init_script("delete Navigator.prototype.wakeLock;")
        page = ctx.new_page()
        page.goto(path.as_uri())
        page.wait_for_function("document.body.dataset.ready === '1'")
        assert page.evaluate("() => 'wakeLock' in navigator") is False
        page.keyboard.press(" ")
        page.wait_for_function("() => window.ozomapf.state().wake_lock === 'video'")
        assert page.evaluate(
            "() => { const v = document.querySelector('video'); return v.muted && v.loop && !v.paused; }"
        )
        page.keyboard.press("r")
        assert page.evaluate("() => window.ozomapf.state().wake_lock") == "off"
    finally:
        ctx.close()
