"""The full camera pipeline in the twin's closed loop (``closed_loop/pipeline.py``): rendered
frames through the tracker feed the monitor; against the error model on the same seed; the
binding's frame function and its errors."""

from __future__ import annotations

import itertools
import json

import pytest

import ozomapf
from ozomapf import _core
from ozomapf.closed_loop.pipeline import simulate_full_pipeline
from ozomapf.twin import closed_loop, resolve_noise
from ozomapf.twin.plans import compile_plan


def ordering_show(semantics: str) -> str:
    inst = ozomapf.load_instance("ordering")
    plan = ozomapf.solve(inst, semantics=semantics).plan
    assert plan is not None and ozomapf.validate(inst, plan, semantics=semantics).ok
    return compile_plan(inst, plan, semantics)


def test_the_full_pipeline_holds_as_the_error_model_does() -> None:
    # Ordering under standard semantics: robots wait for each other (over 3 s of holds in all).
    show = ordering_show("standard")
    noise = resolve_noise("default")
    piped = simulate_full_pipeline(show, noise=noise, seed=0, run_index=0)
    model = closed_loop.simulate_closed_loop(show, noise=noise, seed=0, run_index=0)
    assert piped.failure is None and model.failure is None
    held_p, held_m = piped.raw["closed_loop"]["held_s"], model.raw["closed_loop"]["held_s"]
    assert sum(held_m) > 2.0, held_m
    for p, m in zip(held_p, held_m, strict=True):
        assert abs(p - m) < 0.25, (held_p, held_m)


def test_a_frame_function_sees_true_poses_and_show_times() -> None:
    show = ordering_show("m2u")
    n = len(json.loads(show)["agents"])
    seen: list[tuple[float, int, int]] = []

    def frame(t_s: float, poses: list[tuple[float, float, float]], show_t: list[float]) -> list[tuple]:
        seen.append((t_s, len(poses), len(show_t)))
        return [(i, t_s, x, y, h, True) for i, (x, y, h) in enumerate(poses)]

    text = _core.simulate_show_closed_loop_source(show, frame, 10.0, 0.0, None, None, 0, 0, False)
    out = json.loads(text)
    assert out["outcome"]["status"] == "success"
    assert all(k == n and m == n for _, k, m in seen)
    times = [t for t, _, _ in seen]
    assert abs(times[0]) < 1e-9 and all(0.09 < b - a < 0.11 for a, b in itertools.pairwise(times))  # 10 a second


def test_a_frame_function_that_raises_is_raised_from_the_run() -> None:
    show = ordering_show("m2u")

    def frame(t_s: float, poses: list, show_t: list) -> list:
        if t_s > 1.0:
            raise RuntimeError("camera unplugged")
        return []

    with pytest.raises(RuntimeError, match="camera unplugged"):
        _core.simulate_show_closed_loop_source(show, frame, 10.0, 0.0, None, None, 0, 0, False)
    with pytest.raises(ValueError, match="frame_rate_hz"):
        _core.simulate_show_closed_loop_source(show, frame, 0.0, 0.0, None, None, 0, 0, False)
