"""The display page applies a closed-loop run's time maps (time-map.js, in headless Chromium):
each robot's segment is drawn at its own show time, which is where the Rust sample puts it, a held
robot carries the held mark, and the page's clock runs to the end of the maps."""

from __future__ import annotations

import itertools
import json
from collections.abc import Iterator
from typing import Any

import pytest

import ozomapf
from ozomapf import _core, render
from ozomapf.twin import closed_loop, resolve_noise
from ozomapf.twin.plans import compile_plan
from ozomapf.twin.replay import show_with_replay


@pytest.fixture(scope="module")
def browser() -> Iterator[Any]:
    with render.chromium() as b:
        yield b


def apply(tm: list[list[float]], t: float) -> float:
    if t < 0:
        return t
    for (t0, s0), (t1, s1) in itertools.pairwise(tm):
        if t0 <= t <= t1:
            return s0 + (s1 - s0) * (t - t0) / (t1 - t0) if t1 > t0 else s1
    return tm[-1][1]


def is_held(tm: list[list[float]], t: float, t_end: float) -> bool:
    return any(t0 < t < t1 and s1 == s0 and s0 < t_end for (t0, s0), (t1, s1) in itertools.pairwise(tm))


def held_time(maps: list[list[list[float]]], t_end: float) -> float:
    """The middle of the earliest hold of at least 0.2 s before a map's end."""
    holds = [
        (t0 + t1) / 2
        for tm in maps
        for (t0, s0), (t1, s1) in itertools.pairwise(tm)
        if s1 == s0 and s0 < t_end and t1 - t0 >= 0.2
    ]
    assert holds, "no robot is held"
    return min(holds)


def test_the_page_draws_each_robot_at_its_held_time(browser: Any) -> None:
    inst = ozomapf.load_instance("snake")
    plan = ozomapf.solve(inst, semantics="standard").plan
    assert plan is not None and ozomapf.validate(inst, plan, semantics="standard").ok
    show = compile_plan(inst, plan, "standard")
    run = closed_loop.simulate_closed_loop(
        show, noise=resolve_noise("off"), trace=True, camera=closed_loop.resolve_camera("ideal")
    )
    assert run.success and run.trace is not None
    maps: list[list[list[float]]] = run.trace["time_maps"]
    with_replay = show_with_replay(show, run, noise="off")
    t_end = float(json.loads(show)["timeline"]["t_end_s"])
    last = max(m[-1][0] for m in maps)
    assert last > t_end + 1  # the followers wait: the closed loop lasts longer than the show
    with render.show_page(browser, with_replay, px_per_mm=2.0) as page:
        assert page.evaluate("window.ozomapf.state().duration_s") == pytest.approx(last)
        # At the middle of the first hold (a flat piece of a map before its end) the page marks
        # the robots whose maps stand still there, and only those.
        t = held_time(maps, t_end)
        page.evaluate("(t) => window.ozomapf.seek(t)", t)
        frame = page.evaluate("window.ozomapf.frame()")
        held = [a.get("held", False) for a in frame["agents"]]
        assert held == [is_held(m, t, t_end) for m in maps]
        assert any(held) and not all(held)
        for t in (1.0, 6.0, t_end + 0.5):
            page.evaluate("(t) => window.ozomapf.seek(t)", t)
            frame = page.evaluate("window.ozomapf.frame()")
            for i, a in enumerate(frame["agents"]):
                tau = min(max(apply(maps[i], t), 0.0), t_end)
                ref = json.loads(_core.sample_show(show, tau))["agents"][i]
                assert a["p"] == pytest.approx(ref["p"], abs=1e-6), (t, i)
                assert a["ends"]["tail"] == pytest.approx(ref["ends"]["tail"], abs=1e-6)
