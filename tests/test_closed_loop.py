"""Closed-loop execution (docs/closed-loop.md): the monitor driven from Python lets robots that
keep to the plan run without a hold and holds one it does not see; in the twin, a robot the camera
loses for 1 s is held, then resumed, and the run succeeds; ``--closed-loop`` on the command line."""

from __future__ import annotations

import itertools
import json
import math
from collections.abc import Callable
from pathlib import Path
from typing import Any

from conftest import Result

import ozomapf
from ozomapf import _core
from ozomapf.strategy.profile_file import split
from ozomapf.twin import closed_loop, resolve_noise
from ozomapf.twin.closed_loop import Monitor, Observation
from ozomapf.twin.plans import compile_plan

Cli = Callable[..., Result]


def show_of(name: str, semantics: str) -> str:
    inst = ozomapf.load_instance(name)
    plan = ozomapf.solve(inst, semantics=semantics).plan
    assert plan is not None
    assert ozomapf.validate(inst, plan, semantics=semantics).ok
    return compile_plan(inst, plan, semantics)


def planned_pose(show_json: str, agent: int, show_t_s: float) -> tuple[float, float, float]:
    a = json.loads(_core.sample_show(show_json, show_t_s))["agents"][agent]
    return float(a["p"][0]), float(a["p"][1]), float(a["heading_deg"])


def drive(monitor: Monitor, show_json: str, until_s: float, hidden: int | None = None, start_s: float = 0.0) -> None:
    """Every robot seen at its own planned position (its held show time) at 30 Hz from
    ``start_s``, ``hidden`` never seen."""
    n = len(json.loads(show_json)["agents"])
    t = start_s
    while t < until_s:
        frame = []
        for i in range(n):
            x, y, h = planned_pose(show_json, i, monitor.show_time(i, t))
            frame.append(Observation(i, t, x, y, h, visible=i != hidden))
        monitor.observe(t, frame)
        t += 1 / 30


def test_robots_on_plan_are_never_held() -> None:
    # m2u: no robot follows another into the tile it leaves in the same step (under standard
    # semantics the dependency graph makes the follower wait until the leader has left).
    show_json = show_of("ordering", "m2u")
    t_end = float(json.loads(show_json)["timeline"]["t_end_s"])
    m = Monitor(show_json)
    drive(m, show_json, t_end + 1.0)
    assert m.all_ended()
    for tm in m.time_maps():
        # Slope 1 or 0 pieces; the flat ones before the end (holds) short: a robot is only held
        # while one it waits for has not come within arrive_mm of its next tile's point.
        held = sum(t1 - t0 for (t0, s0), (t1, s1) in itertools.pairwise(tm) if s1 == s0 and s1 < t_end)
        assert held < 0.5, tm


def test_robots_seen_a_little_off_their_planned_point_are_not_held() -> None:
    # Robots seen on plan, each 0.5 mm ahead of or behind its planned point (as robots placed by
    # hand stand), with the strategy profile. A robot seen just past its start, where its plan
    # waits, once counted as being at the end of that wait; and a hold point was moved back past
    # the join of two straight pieces to the run's start. Together they held robot 4 of snake
    # under m2u for 6 s while it waited at its start, and the run failed.
    root = Path(__file__).resolve().parent.parent
    strategy = split((root / "examples" / "strategy.toml").read_text(), "strategy.toml")
    for name, semantics in [("snake", "m2u"), ("ordering", "m2u"), ("swap", "m2u")]:
        inst = ozomapf.load_instance(name)
        plan = ozomapf.solve(inst, semantics=semantics).plan
        assert plan is not None
        show_json = compile_plan(inst, plan, semantics, profile_toml=strategy.display_toml)
        t_end = float(json.loads(show_json)["timeline"]["t_end_s"])
        n = len(json.loads(show_json)["agents"])
        m = Monitor(show_json)
        t = 0.0
        while t < t_end + 1.0:
            frame = []
            for i in range(n):
                x, y, h = planned_pose(show_json, i, m.show_time(i, t))
                off = 0.5 if i % 2 == 0 else -0.5
                rad = math.radians(h)
                frame.append(Observation(i, t, x + off * math.cos(rad), y + off * math.sin(rad), h))
            m.observe(t, frame)
            t += 1 / 30
        assert m.all_ended(), name
        for i, tm in enumerate(m.time_maps()):
            held = sum(t1 - t0 for (t0, s0), (t1, s1) in itertools.pairwise(tm) if s1 == s0 and s1 < t_end)
            assert held < 0.5, (name, i, tm)


def held_s(tm: list[list[float]], until_s: float) -> float:
    return sum(t1 - t0 for (t0, s0), (t1, s1) in itertools.pairwise(tm) if s1 == s0 and t1 <= until_s)


def test_the_follow_slack_comes_from_the_show_profile() -> None:
    # Snake: robot 1 follows robot 0 a tile behind. Robot 0 is seen 0.35 s behind its plan: with
    # the default follow slack (0.2 s) robot 1 waits for it longer than with the profile's 0.5 s.
    inst = ozomapf.load_instance("snake")
    plan = ozomapf.solve(inst, semantics="standard").plan
    assert plan is not None
    held = []
    for profile in [None, "[closed_loop]\nfollow_slack_s = 0.5\n"]:
        show_json = compile_plan(inst, plan, "standard", profile_toml=profile)
        assert json.loads(show_json)["profile"]["closed_loop"]["follow_slack_s"] == (0.5 if profile else 0.2)
        m = Monitor(show_json)
        t = 0.0
        while t < 8.0:
            frame = []
            for i in range(2):
                lag = 0.35 if i == 0 else 0.0
                x, y, h = planned_pose(show_json, i, max(0.0, m.show_time(i, t) - lag))
                frame.append(Observation(i, t, x, y, h))
            m.observe(t, frame)
            t += 1 / 30
        held.append(held_s(m.time_maps()[1], 8.0))
    assert held[0] > held[1] + 0.1, held


def test_an_unseen_robot_is_held_and_whoever_waits_for_it() -> None:
    show_json = show_of("ordering", "standard")
    t_end = float(json.loads(show_json)["timeline"]["t_end_s"])
    m = Monitor(show_json)
    drive(m, show_json, 1.5, hidden=0)
    assert m.show_time(0, 1.5) == 0.0
    # The tracker's form of a robot never seen: no pose at all.
    holds = json.loads(_core.Monitor.observe(m._inner, 1.5, [(0, 1.5, None, None, None, False)]))
    assert holds[0]["reason"]["kind"] == "unseen" and holds[0]["held"]
    # After 2 s unseen (unseen_hold_max_s) it runs on its segment: a robot the camera cannot find
    # where it stands would otherwise never move; whoever waits for it still waits to see it leave.
    drive(m, show_json, t_end + 0.5, hidden=0, start_s=1.5 + 1 / 30)
    assert m.show_time(0, t_end + 0.5) > 0.0
    assert not m.all_ended()
    holds = json.loads(_core.Monitor.observe(m._inner, t_end + 0.5, [(0, t_end + 0.5, None, None, None, False)]))
    assert holds[0]["reason"]["kind"] != "unseen"
    waiting = [h for h in holds if h["reason"]["kind"] == "dependency"]
    assert waiting and all(h["reason"]["on"] == 0 and h["held"] for h in waiting)


def test_a_robot_lost_by_the_tracker_for_1_s_is_held_then_resumed(tmp_path: Path) -> None:
    show_json = show_of("snake", "standard")
    cam = tmp_path / "cam.toml"
    # Ideal poses, but robot 0 (the leader, which waits for nobody) hidden from 2 s to 3 s.
    cam.write_text(_core.camera_model("ideal").replace("blackouts = []", "blackouts = [[0, 2.0, 3.0]]"))
    spec = closed_loop.resolve_camera(str(cam))
    off = resolve_noise("off")
    seen = closed_loop.simulate_closed_loop(show_json, noise=off, camera=closed_loop.resolve_camera("ideal"))
    lost = closed_loop.simulate_closed_loop(show_json, noise=off, camera=spec)
    assert seen.success and lost.success, lost.failure
    tm: list[list[float]] = lost.raw["closed_loop"]["time_maps"][0]

    def at(t: float) -> float:
        for (t0, s0), (t1, s1) in itertools.pairwise(tm):
            if t0 <= t <= t1:
                return s0 + (s1 - s0) * (t - t0) / (t1 - t0)
        return tm[-1][1]

    # Held from 0.2 s (the monitor's stale_s) after the robot vanished until it is seen again.
    assert at(3.0) - at(2.25) < 1e-6
    # ... and resumed afterwards.
    assert at(4.0) - at(3.1) > 0.5
    held_lost = lost.raw["closed_loop"]["held_s"][0]
    held_seen = seen.raw["closed_loop"]["held_s"][0]
    assert held_lost > held_seen


def test_cli_simulate_and_experiment_closed_loop(cli: Cli, tmp_path: Path) -> None:
    out = tmp_path / "run.json"
    r = cli("simulate", "snake", "--closed-loop", "--camera", "ideal", "--noise", "off", "--json", out)
    assert r.code == 0, r.err
    doc: dict[str, Any] = json.loads(out.read_text())
    maps = doc["result"]["closed_loop"]["time_maps"]
    assert len(maps) == len(doc["result"]["final_poses"]) and doc["result"]["trace"]["time_maps"] == maps
    r = cli("experiment", "ordering", "--semantics", "m2u", "--runs", "2", "--closed-loop", "--no-plot")
    assert r.code == 0, r.err
    assert "open loop" in r.out and "closed loop" in r.out and "ordering_m2u" in r.out


def test_cli_bad_camera_file(cli: Cli, tmp_path: Path) -> None:
    bad = tmp_path / "cam.toml"
    bad.write_text("pos_sigma_mm = 1.0\nframe_rate_hz = 0\n")
    r = cli("simulate", "snake", "--closed-loop", "--camera", bad)
    assert r.code == 2
    assert f"{bad}:2: frame_rate_hz must be from 0.5 to 1000, not 0" in r.err
    assert "Traceback" not in r.err
    r = cli("simulate", "snake", "--camera", "ideal")
    assert r.code == 2 and "--camera needs --closed-loop" in r.err
    for argv in (["simulate", "snake"], ["experiment", "snake", "--runs", "1", "--no-plot"]):
        r = cli(*argv, "--screens", "3x1", "--closed-loop")
        assert r.code == 2 and "--closed-loop runs on one screen" in r.err, r.err
