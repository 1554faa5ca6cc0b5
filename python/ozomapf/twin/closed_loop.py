"""Closed-loop execution in the twin (docs/closed-loop.md): a simulated camera sees the robots and
the execution monitor holds each robot's segment by the plan's action dependency graph.

The work is the Rust crate ``ozomapf-sim`` (``closed_loop``) behind ``ozomapf._core``
(``simulate_show_closed_loop``, ``run_experiment_closed_loop``, ``Monitor``); this module chooses
the camera model, calls the binding and reads its answers. :class:`Monitor` is the monitor a live
tracker drives (``ozomapf show ... --track CAMERA``).
"""

from __future__ import annotations

import json
import time
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Protocol

from .binding import function
from .experiment import ExperimentResult, PlanResult, default_threads
from .noise import NoiseSpec
from .plans import PlanSpec
from .run import Failure, RunResult, is_python_program, parse_outcome, parse_result, robot_names


@dataclass(frozen=True)
class CameraSpec:
    """The camera the monitor sees through: its label, and the TOML of its error model
    (``None``: the default model; ``"ideal"``: the true poses)."""

    label: str
    toml: str | None
    source: str = "camera"


def resolve_camera(value: str | None) -> CameraSpec:
    """``None`` (the default error model), ``"ideal"`` or the path of a camera TOML file (read
    here, checked by the binding, whose errors name the file and line)."""
    if value is None or value == "default":
        return CameraSpec("error model (default)", None)
    if value == "ideal":
        return CameraSpec("ideal (true poses)", "ideal")
    path = Path(value)
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as e:
        raise ValueError(f"{value}: cannot read the camera file: {getattr(e, 'strerror', None) or e}") from None
    function("camera_model")("default")  # the binding is there (a clear error otherwise)
    return CameraSpec(f"error model {value}", text, value)


def _no_python(program: str | None) -> None:
    if program is not None and is_python_program(program):
        raise ValueError("--closed-loop runs .ozocode programs only (a Python program runs open loop)")


def simulate_closed_loop(
    show_json: str,
    *,
    program: str | None = None,
    noise: NoiseSpec,
    seed: int = 0,
    run_index: int = 0,
    trace: bool = False,
    camera: CameraSpec | None = None,
) -> RunResult:
    """One closed-loop run; ``result.raw["closed_loop"]`` holds each robot's time map
    (``time_maps``: ``[[wall_t_s, show_t_s], ...]``), ``held_s`` and ``timed_out``; a trace also
    carries ``time_maps`` (the replay applies them)."""
    _no_python(program)
    cam = camera or resolve_camera(None)
    text: str = function("simulate_show_closed_loop")(
        show_json, program, noise.toml, seed, run_index, trace, cam.toml, cam.source
    )
    return parse_result(text, robot_names(json.loads(show_json)))


@dataclass
class ClosedLoopPlan:
    """One plan's closed-loop runs: failures in run order, per run the wall time robots were
    held (summed over robots) and whether it timed out."""

    result: PlanResult
    held_s: list[float]
    timed_out: list[bool]


def run_plan_closed_loop(
    plan: PlanSpec,
    *,
    runs: int,
    seed: int,
    noise: NoiseSpec,
    program_ozocode: str | None,
    threads: int,
    camera: CameraSpec,
) -> ClosedLoopPlan:
    """``runs`` closed-loop runs of one plan (run ``i`` seeded by ``(seed, i)`` as in the open
    loop, so the two compare run by run)."""
    t0 = time.monotonic()
    if plan.no_plan is not None or runs == 0:
        return ClosedLoopPlan(PlanResult(plan, [], 0.0), [], [])
    text: str = function("run_experiment_closed_loop")(
        plan.show_json, program_ozocode, noise.toml, seed, runs, threads, camera.toml, camera.source
    )
    outcomes: list[dict[str, Any]] = json.loads(text)
    failures: list[Failure | None] = [parse_outcome(o, plan.robot_names) for o in outcomes]
    return ClosedLoopPlan(
        PlanResult(plan, failures, time.monotonic() - t0),
        [float(sum(o.get("held_s", []))) for o in outcomes],
        [bool(o.get("timed_out", False)) for o in outcomes],
    )


def run_experiment_closed_loop(
    plans: Sequence[PlanSpec],
    *,
    runs: int,
    seed: int,
    noise: NoiseSpec,
    program_ozocode: str | None = None,
    program_label: str | None = None,
    threads: int | None = None,
    camera: CameraSpec | None = None,
) -> tuple[ExperimentResult, list[ClosedLoopPlan]]:
    """Every plan ``runs`` times in closed loop."""
    if runs < 1:
        raise ValueError(f"runs must be at least 1, not {runs}")
    _no_python(program_ozocode)
    n_threads = threads or default_threads()
    cam = camera or resolve_camera(None)
    per_plan = [
        run_plan_closed_loop(
            p, runs=runs, seed=seed, noise=noise, program_ozocode=program_ozocode, threads=n_threads, camera=cam
        )
        for p in plans
    ]
    result = ExperimentResult([c.result for c in per_plan], runs, seed, noise, program_label, n_threads)
    return result, per_plan


@dataclass(frozen=True)
class Observation:
    """One robot seen in one frame, in display mm (docs/show.md's coordinates); ``t_s`` the
    time the frame was taken (the show's clock)."""

    agent: int
    t_s: float
    x_mm: float
    y_mm: float
    heading_deg: float
    visible: bool = True


class ObservationLike(Protocol):
    """What the monitor reads of an observation (:class:`Observation`, or the tracker's
    ``PoseObservation``)."""

    @property
    def agent(self) -> int: ...
    @property
    def t_s(self) -> float: ...
    @property
    def x_mm(self) -> float: ...
    @property
    def y_mm(self) -> float: ...
    @property
    def heading_deg(self) -> float: ...
    @property
    def visible(self) -> bool: ...


def observation_rows(
    observations: Iterable[ObservationLike],
) -> list[tuple[int, float, float | None, float | None, float | None, bool]]:
    """Observations as the binding takes them: ``(agent, t_s, x_mm, y_mm, heading_deg, visible)``."""
    return [(o.agent, o.t_s, o.x_mm, o.y_mm, o.heading_deg, o.visible) for o in observations]


class Monitor:
    """The execution monitor of one show, for a live tracker: ``observe(t_s, observations)``
    after each frame returns every robot's hold (``agent``, ``show_t_s``, ``cap_s``, ``held``,
    ``reason``, ``s_mm``); ``show_time(agent, t_s)`` is the show time to draw that robot's
    segment at; ``time_maps()`` the maps so far (the run's record)."""

    def __init__(self, show_json: str) -> None:
        self._inner = function("Monitor")(show_json)

    def observe(self, t_s: float, observations: Iterable[ObservationLike]) -> list[dict[str, Any]]:
        holds: list[dict[str, Any]] = json.loads(self._inner.observe(t_s, observation_rows(observations)))
        return holds

    def show_time(self, agent: int, t_s: float) -> float:
        return float(self._inner.show_time(agent, t_s))

    def time_maps(self) -> list[list[list[float]]]:
        maps: list[list[list[float]]] = json.loads(self._inner.time_maps())
        return maps

    def all_ended(self) -> bool:
        return bool(self._inner.all_ended())


def describe_run(raw: dict[str, Any], camera: CameraSpec) -> str:
    """One line on a closed-loop run: the camera, how long the robots were held, a timeout."""
    cl = raw.get("closed_loop", {})
    held = [float(h) for h in cl.get("held_s", [])]
    most = max(range(len(held)), key=lambda i: held[i]) if held else None
    text = f"closed loop, camera {camera.label}: robots held {sum(held):.1f} s in all"
    if most is not None and held[most] > 0:
        text += f" (most: robot {most}, {held[most]:.1f} s)"
    if cl.get("timed_out"):
        text += "; stopped at the timeout"
    return text
