"""The display page and the twin, in headless Chromium (Debian's, through Playwright): the replay
drawn over the show (replay.js) at the simulated robots' positions and redrawn on seek, and the
panel that records a physical run (record.js -> POST /api/runs -> the run log)."""

from __future__ import annotations

import dataclasses
import io
import json
import math
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
from PIL import Image

import ozomapf
from ozomapf import render, twin
from ozomapf.runlog import RunLog
from ozomapf.server import start_server
from ozomapf.twin.plans import compile_plan
from ozomapf.twin.replay import show_with_replay

PX_PER_MM = 3.0


@pytest.fixture(scope="module")
def browser() -> Iterator[Any]:
    with render.chromium() as b:
        yield b


def snake_show() -> str:
    inst = ozomapf.load_instance("snake")
    plan = ozomapf.solve(inst, semantics="standard").plan
    assert plan is not None
    return compile_plan(inst, plan, "standard")


def screenshot(page: Any, t_s: float) -> Image.Image:
    page.evaluate("(t) => window.ozomapf.seek(t)", t_s)
    return Image.open(io.BytesIO(page.screenshot(type="png"))).convert("RGB")


def body_points(page: Any, sample: dict[str, Any], radius_mm: float) -> list[tuple[int, int]]:
    """Points inside the body, off its heading line and sensors: left and right of the centre."""
    h = math.radians(sample["heading_deg"])
    out = []
    for side in (-1, 1):
        d = 0.6 * radius_mm * side
        p = [sample["x_mm"] - d * math.sin(h), sample["y_mm"] + d * math.cos(h)]
        x, y = page.evaluate("(p) => window.ozomapf.toScreen(p)", p)
        out.append((round(x), round(y)))
    return out


def sample_at(trace: dict[str, Any], robot: int, t_s: float) -> dict[str, Any]:
    samples: list[dict[str, Any]] = trace["robots"][robot]["samples"]
    best: dict[str, Any] = min(samples, key=lambda s: abs(s["t_s"] - t_s))
    return best


def test_the_page_draws_the_simulated_robots(browser: Any) -> None:
    show = snake_show()
    run = twin.simulate(show, noise="default", seed=4, trace=True)
    assert run.trace is not None
    with_replay = show_with_replay(show, run, noise="default")
    radius = float(run.trace["radius_mm"])
    with (
        render.show_page(browser, with_replay, px_per_mm=PX_PER_MM) as page,
        render.show_page(browser, show, px_per_mm=PX_PER_MM) as plain,
    ):
        assert page.evaluate("!!document.getElementById('replay-layer')")
        assert not plain.evaluate("!!document.getElementById('replay-layer')")
        for t in (2.0, 9.5):
            img, ref = screenshot(page, t), screenshot(plain, t)
            for i in range(len(run.trace["robots"])):
                s = sample_at(run.trace, i, t)
                for x, y in body_points(page, s, radius):
                    a, b = img.getpixel((x, y)), ref.getpixel((x, y))
                    assert isinstance(a, tuple) and isinstance(b, tuple)
                    # The body's translucent grey shows over whatever lies under it (darker over
                    # white and black, greyer over a pure red or blue piece).
                    assert max(abs(p - q) for p, q in zip(a, b, strict=True)) > 20, (t, i, (x, y), a, b)
        # Seeking moves the drawn robots: at t = 9.5 nothing is drawn where robot 0 was at 2.0.
        s0 = sample_at(run.trace, 0, 2.0)
        s1 = sample_at(run.trace, 0, 9.5)
        assert math.dist((s0["x_mm"], s0["y_mm"]), (s1["x_mm"], s1["y_mm"])) > 3 * radius
        img, ref = screenshot(page, 9.5), screenshot(plain, 9.5)
        others = [sample_at(run.trace, i, 9.5) for i in range(len(run.trace["robots"]))]
        for x, y in body_points(page, s0, radius):
            mm = ((x - 0.5) / PX_PER_MM, (y - 0.5) / PX_PER_MM)
            if all(math.dist(mm, (o["x_mm"], o["y_mm"])) > 2 * radius for o in others):
                assert img.getpixel((x, y)) == ref.getpixel((x, y))


def test_the_replay_shows_the_led_colour_the_program_set(browser: Any) -> None:
    show = snake_show()
    run = twin.simulate(show, noise="off", seed=0, trace=True)
    assert run.trace is not None
    # Robot 0's program set its LEDs to green (as an LED block leaves it in the trace samples).
    trace = json.loads(json.dumps(run.trace))
    for sample in trace["robots"][0]["samples"]:
        sample["led"] = "#00ff00"
    lit = dataclasses.replace(run, trace=trace)
    with render.show_page(browser, show_with_replay(show, lit, noise="off"), px_per_mm=PX_PER_MM) as page:
        img = screenshot(page, 2.0)
        for i in range(len(trace["robots"])):
            s = sample_at(trace, i, 2.0)
            x, y = page.evaluate("(p) => window.ozomapf.toScreen(p)", [s["x_mm"], s["y_mm"]])
            # Beside the centre (the heading line starts there): green only where the LED is set.
            h = math.radians(s["heading_deg"])
            px = img.getpixel((round(x - 2 * math.sin(h)), round(y + 2 * math.cos(h))))
            assert isinstance(px, tuple)
            green = px[1] > 180 and px[0] < 90 and px[2] < 90
            assert green == (i == 0), (i, px)


def test_a_physical_run_is_recorded_from_the_page(
    browser: Any, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    log = tmp_path / "runs.sqlite3"
    monkeypatch.setenv("OZOMAPF_RUNLOG", str(log))
    show = snake_show()
    t_end = json.loads(show)["timeline"]["t_end_s"]
    with start_server(show, port=0) as h:
        page = browser.new_page(viewport={"width": 1200, "height": 600})
        try:
            page.goto(f"{h.base_url}/display/?t={t_end}")
            page.wait_for_function("document.body.dataset.ready === '1'")
            page.wait_for_selector("#run-record:not([hidden])", timeout=5000)
            page.click("#run-failure")
            page.select_option("#run-robot", "a4")
            page.select_option("#run-class", "incorrect_detection")
            page.fill("#run-note", "turned twice at the code")
            page.click("#run-save")
            page.wait_for_function(
                "document.getElementById('run-message').textContent.startsWith('recorded run')", timeout=5000
            )
            message = page.text_content("#run-message")
            # Back to the start and to the end again: the panel asks again, for the next run.
            page.evaluate("window.ozomapf.reset()")
            page.wait_for_selector("#run-record", state="hidden", timeout=5000)
            page.evaluate(f"window.ozomapf.seek({t_end})")
            page.wait_for_selector("#run-success", state="visible", timeout=5000)
            page.click("#run-success")
            page.wait_for_function(
                "document.getElementById('run-message').textContent.includes('1/2 successful')", timeout=5000
            )
        finally:
            page.close()
    assert message is not None and "snake: 0/1 successful" in message
    with RunLog(log) as rl:
        recs = rl.records()
    assert [(r.plan, r.kind, r.outcome, r.failure_class, r.robot, r.note) for r in recs] == [
        ("snake", "physical", "failure", "incorrect_detection", "a4", "turned twice at the code"),
        ("snake", "physical", "success", None, None, None),
    ]
    assert recs[0].plan_digest == json.loads(show)["plan"]["digest"]


def test_no_record_panel_without_a_server(browser: Any) -> None:
    show = snake_show()
    with render.show_page(browser, show, px_per_mm=PX_PER_MM) as page:
        page.evaluate("(t) => window.ozomapf.seek(t)", json.loads(show)["timeline"]["t_end_s"])
        assert not page.evaluate("!!document.getElementById('run-record')")


def test_simulate_films_the_replay(tmp_path: Path) -> None:
    """`ozomapf simulate --video` films the page with the replay: its frames differ from the
    plain show's (`ozomapf render`) where the simulated robots are. Real processes (each drives
    its own Chromium)."""
    out, plain = tmp_path / "run.gif", tmp_path / "plain.gif"
    video = ["--fps", "2", "--px-per-mm", "1"]
    for args in (
        ["simulate", "rotation", "--noise", "off", "--video", str(out)],
        ["render", "rotation", "-o", str(plain)],
    ):
        p = subprocess.run([sys.executable, "-m", "ozomapf.cli", *args, *video], capture_output=True, text=True)
        assert p.returncode == 0, p.stderr
    with Image.open(out) as a, Image.open(plain) as b:
        frames = int(getattr(a, "n_frames", 1))
        assert frames > 5
        a.seek(frames // 2)
        b.seek(min(frames, int(getattr(b, "n_frames", 1))) // 2)
        assert a.convert("RGB").tobytes() != b.convert("RGB").tobytes()
