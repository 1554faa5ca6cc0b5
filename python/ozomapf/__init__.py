"""ozomapf: multi-agent pathfinding (MAPF) plans turned into the motion of Ozobot Evo robots.

The public API. Instances and plans are the Rust core's values (:class:`Instance`,
:class:`Plan`); input that cannot be read raises :class:`InputError` (a ``ValueError``) naming
the file, the line where there is one, and the problem.

>>> import ozomapf
>>> inst = ozomapf.load_instance("snake")
>>> result = ozomapf.solve(inst, semantics="m2u")
>>> ozomapf.validate(inst, result.plan, semantics="m2u").ok
True
"""

from __future__ import annotations

import os
import queue
import threading
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal, NamedTuple

from . import _core
from ._core import DEFAULT_MEMORY_LIMIT_MIB, Agent, InputError, Instance, Plan

__version__: str = _core.__version__

__all__ = [
    "DEFAULT_MEMORY_LIMIT_MIB",
    "SEMANTICS",
    "Agent",
    "InputError",
    "Instance",
    "InstanceInfo",
    "NoPlan",
    "Plan",
    "PlanFile",
    "SolveResult",
    "Validation",
    "Violation",
    "__version__",
    "builtin_names",
    "info",
    "instance_format_names",
    "load_instance",
    "parse_size",
    "plan_format_names",
    "read_plan",
    "run_solver",
    "solve",
    "validate",
    "write_instance",
    "write_plan",
    "write_scen",
]

Semantics = Literal["standard", "m2u"]
SEMANTICS: tuple[str, ...] = ("standard", "m2u")

SizeSpec = tuple[int, int] | str


def instance_format_names() -> list[str]:
    """The instance formats: ``native`` (TOML), ``ozomap`` (boOX ``.mpf``), ``movingai``."""
    return _core.format_names()[0]


def plan_format_names() -> list[str]:
    """The plan formats: ``json`` (ozomapf's own, embeds the instance), ``lacam``, ``cbsh``, ``boox``."""
    return _core.format_names()[1]


def builtin_names() -> list[str]:
    """The names of the built-in instances (``snake``, ``rotation``, ``swap``, ``ordering``, ...)."""
    return _core.builtin_names()


#: The longest side of a grid :func:`parse_size` takes (the core takes at most 2^24 tiles).
MAX_SIDE = 2**24


def parse_size(size: SizeSpec) -> tuple[int, int]:
    """``"10x2"`` or ``(10, 2)`` → ``(10, 2)``; raises ``ValueError`` otherwise."""
    if isinstance(size, str):
        parts = size.lower().split("x")
        if len(parts) != 2 or not all(p.strip().isdigit() for p in parts):
            raise ValueError(f"size must be WxH (e.g. 10x2), not {size!r}")
        w, h = int(parts[0]), int(parts[1])
    else:
        w, h = size
    if w <= 0 or h <= 0:
        raise ValueError(f"size must be at least 1x1, not {w}x{h}")
    if w > MAX_SIDE or h > MAX_SIDE:
        raise ValueError(f"size must be at most {MAX_SIDE} tiles a side, not {size}")
    return (w, h)


def _read_text(path: str | os.PathLike[str]) -> str:
    """A file's text; a file that is not UTF-8 text is an InputError, not a traceback."""
    p = Path(path)
    data = p.read_bytes()
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as e:
        raise _input_error(str(p), None, f"not a text file (not UTF-8 at byte {e.start})") from None


def _input_error(source: str, line: int | None, message: str) -> InputError:
    err = InputError(f"{source}:{line}: {message}" if line else f"{source}: {message}")
    err.source, err.line, err.message = source, line, message
    return err


def load_instance(
    spec: str | os.PathLike[str],
    *,
    scen: str | os.PathLike[str] | None = None,
    agents: int | None = None,
    size: SizeSpec | None = None,
) -> Instance:
    """Loads an instance: a built-in name (see :func:`builtin_names`) or a file of any instance
    format (native ``.toml``, ``.ozomap``/``.mpf``, MovingAI ``.map``).

    ``scen``: a MovingAI scenario file for a ``.map``; ``agents``: take its first K agents;
    ``size``: ``"WxH"`` for an ``.ozomap`` whose file name does not carry its size.
    Raises :class:`InputError` for input that cannot be read, ``OSError`` for a missing file.
    """
    scen_arg = None
    if scen is not None:
        scen_arg = (_read_text(scen), os.fspath(scen))
    if agents is not None and agents < 1:
        raise ValueError(f"agents must be at least 1, not {agents}")
    size_arg = parse_size(size) if size is not None else None
    return _core.load_instance(os.fspath(spec), size=size_arg, scen=scen_arg, agents=agents)


class PlanFile(NamedTuple):
    """A plan as read from a file: the plan, its format, and the instance it embeds (ozomapf
    JSON plans embed one; foreign formats do not)."""

    plan: Plan
    format: str
    instance: Instance | None


def read_plan(path: str | os.PathLike[str], instance: Instance | None = None) -> PlanFile:
    """Reads a plan file of any plan format (detected from its content). Foreign formats
    (lacam, cbsh, boox) bind their paths to ``instance``'s agents by position."""
    return PlanFile(*_core.read_plan(_read_text(path), os.fspath(path), instance))


def write_plan(plan: Plan, instance: Instance, format: str = "json") -> str:
    """A plan as the text of a plan format (``json`` embeds the instance)."""
    return _core.write_plan(plan, instance, format)


def write_instance(instance: Instance, format: str = "native") -> str:
    """An instance as the text of an instance format. ``movingai`` gives the map only: the
    agents go to a scenario, see :func:`write_scen`."""
    return _core.write_instance(instance, format)


def write_scen(instance: Instance, map_file_name: str) -> str:
    """The MovingAI scenario (``.scen``) of an instance's agents, for the map ``map_file_name``."""
    return _core.write_scen(instance, map_file_name)


@dataclass(frozen=True)
class NoPlan:
    """Why no plan was found: ``infeasible`` (``agent`` cannot reach its goal), ``time_limit``
    or ``memory_limit`` (``lower_bound`` is the best lower bound on the optimal cost proven by
    then)."""

    kind: Literal["infeasible", "time_limit", "memory_limit"]
    message: str
    agent: int | None = None
    agent_name: str | None = None
    lower_bound: int = 0


@dataclass(frozen=True)
class SolveResult:
    """What :func:`solve` answers: a ``plan`` (with its ``cost``), or ``no_plan`` with the reason."""

    plan: Plan | None
    cost: int | None
    no_plan: NoPlan | None
    semantics: str
    stats: dict[str, Any] = field(default_factory=dict)

    @property
    def solved(self) -> bool:
        return self.plan is not None

    @property
    def lower_bound(self) -> int:
        return int(self.stats.get("lower_bound", 0))


def solve(
    instance: Instance,
    semantics: str = "standard",
    time_limit: float | None = None,
    seed: int = 0,
    *,
    suboptimality: float = 1.0,
    objective: str = "soc",
    k_robust: int = 0,
    memory_limit_mib: int = DEFAULT_MEMORY_LIMIT_MIB,
) -> SolveResult:
    """Solves ``instance`` optimally (minimum sum of costs) under ``semantics`` (``standard``:
    following and rotations allowed, swaps not; ``m2u``: move only into tiles that were empty at
    the previous step), within ``time_limit`` seconds (``None``: none).

    Options (docs/solvers.md): ``suboptimality`` W > 1 gives a bounded-suboptimal plan (cost at
    most W times the lower bound in ``stats["lower_bound"]``); ``objective`` ``"makespan"``
    minimises the makespan instead; ``k_robust`` K > 0 keeps every vertex free for K steps after
    an agent left it (Atzmon et al. 2018; check with ``validate(..., k_robust=K)``);
    ``memory_limit_mib`` is the solver's memory budget (its search tree and per-agent distance
    tables, MiB): spent, the result is ``no_plan`` of kind ``memory_limit``.

    The solver runs in a worker thread so that Ctrl-C interrupts a long solve.
    """
    if semantics not in SEMANTICS:
        raise ValueError(f"unknown semantics {semantics!r} (expected standard or m2u)")

    def call() -> _core.SolveOutcome:
        return _core.solve(
            instance,
            semantics,
            time_limit,
            seed,
            suboptimality=suboptimality,
            objective=objective,
            k_robust=k_robust,
            memory_limit_mib=memory_limit_mib,
        )

    named = "makespan" if objective == "makespan" else "sum-of-costs"
    return run_solver(call, instance, semantics, time_limit, named)


class _SolveWorker:
    """A daemon thread that runs solver calls one at a time and stays for the next: a new thread
    per call costs the solve itself some 40 % on easy instances (a fresh stack and allocator
    cache to fault in). A call its caller stopped waiting for (Ctrl-C) keeps its worker until it
    ends; a call meanwhile gets a worker of its own. One idle worker is kept; a worker that
    finds another already idle when its call ends stops."""

    _idle: _SolveWorker | None = None
    _lock = threading.Lock()

    def __init__(self) -> None:
        self._jobs: queue.SimpleQueue[Callable[[], bool]] = queue.SimpleQueue()
        self.thread = threading.Thread(target=self._serve, name="ozomapf-solve", daemon=True)
        self.thread.start()

    def _serve(self) -> None:
        while self._jobs.get()():  # a job answers whether this worker stays
            pass

    @classmethod
    def run(cls, call: Callable[[], _core.SolveOutcome]) -> _core.SolveOutcome:
        with cls._lock:
            worker, cls._idle = cls._idle or cls(), None
        box: list[_core.SolveOutcome | BaseException] = []
        done = threading.Event()

        def job() -> bool:
            try:
                box.append(call())
            except BaseException as e:  # handed to the caller below
                box.append(e)
            with cls._lock:
                stays = cls._idle is None
                if stays:
                    cls._idle = worker
            done.set()
            return stays

        worker._jobs.put(job)
        while not done.wait(0.2):
            pass
        got = box[0]
        if isinstance(got, BaseException):
            raise got
        return got


#: The longest time limit a solver takes, in seconds (about 31 years: a clock's range, not a
#: limit anyone reaches).
MAX_TIME_LIMIT_S = 1e9


def check_time_limit(time_limit: float | None) -> None:
    """Raises ``ValueError`` unless ``time_limit`` is None or a positive number of seconds of at
    most :data:`MAX_TIME_LIMIT_S` (the core's clock panics on NaN and on huge numbers)."""
    if time_limit is not None and not 0 < time_limit <= MAX_TIME_LIMIT_S:
        raise ValueError(
            f"time_limit must be a positive number of seconds up to {MAX_TIME_LIMIT_S:g}, not {time_limit}"
        )


def run_solver(
    call: Callable[[], _core.SolveOutcome],
    instance: Instance,
    semantics: str,
    time_limit: float | None,
    objective: str = "sum-of-costs",
) -> SolveResult:
    """Runs a solver call of the Rust core in a worker thread (so that Ctrl-C interrupts a long
    solve) and turns its outcome into a :class:`SolveResult`; ``objective`` names the cost that
    a time limit's lower bound bounds."""
    check_time_limit(time_limit)
    got = _SolveWorker.run(call)
    stats = dict(got.stats)
    if got.solved:
        return SolveResult(got.plan, got.cost, None, semantics, stats)
    if got.reason == "infeasible":
        agents = instance.agents
        name = agents[got.agent].name if got.agent is not None and got.agent < len(agents) else None
        message = got.message or f"agent '{name}' cannot reach its goal"
        no_plan = NoPlan("infeasible", message, got.agent, name, got.lower_bound)
    elif got.reason == "memory_limit":
        message = f"no plan within the solver's memory budget; the optimal {objective} is at least {got.lower_bound}"
        no_plan = NoPlan("memory_limit", message, None, None, got.lower_bound)
    else:
        limit = f"{time_limit:g} s" if time_limit is not None else "the time limit"
        message = f"no plan within {limit}; the optimal {objective} is at least {got.lower_bound}"
        no_plan = NoPlan("time_limit", message, None, None, got.lower_bound)
    return SolveResult(None, None, no_plan, semantics, stats)


@dataclass(frozen=True)
class Violation:
    """The first thing wrong with a plan (earliest time first)."""

    kind: str
    agents: list[int]
    agent_names: list[str]
    time: int | None
    cells: list[tuple[int, int]]
    message: str


@dataclass(frozen=True)
class Validation:
    """The validator's verdict: ``ok`` with ``soc``/``makespan`` (and per-agent ``costs``), or
    the ``violation``. ``notes``: where the plan's stated cost differs from what the validator
    finds (the validator's word stands)."""

    ok: bool
    semantics: str
    soc: int | None = None
    makespan: int | None = None
    costs: list[int] = field(default_factory=list)
    violation: Violation | None = None
    notes: list[str] = field(default_factory=list)
    rotations: bool = False
    """Checked with the heading-aware validator (the plan carries headings)."""

    def __bool__(self) -> bool:
        return self.ok

    def to_json(self) -> dict[str, Any]:
        d: dict[str, Any] = {"ok": self.ok, "semantics": self.semantics, "rotations": self.rotations}
        if self.ok:
            d.update(sum_of_costs=self.soc, makespan=self.makespan, costs=self.costs, notes=self.notes)
        elif self.violation is not None:
            v = self.violation
            d["violation"] = {
                "kind": v.kind,
                "agents": v.agents,
                "agent_names": v.agent_names,
                "time": v.time,
                "cells": [list(c) for c in v.cells],
                "message": v.message,
            }
        return d


def validate(instance: Instance, plan: Plan, semantics: str = "standard", k_robust: int = 0) -> Validation:
    """Checks ``plan`` on ``instance`` under ``semantics`` (and ``k_robust``-robustness when
    above 0) with the core's one validator; a plan with headings (``ozomapf.plan/2``) with the
    heading-aware one (one heading per position, each step one action: forward along the
    heading, a 90-degree turn or a wait), ``rotations`` set in the verdict."""
    if semantics not in SEMANTICS:
        raise ValueError(f"unknown semantics {semantics!r} (expected standard or m2u)")
    if k_robust < 0:
        raise ValueError(f"k_robust must be 0 or more, not {k_robust}")
    rotations = _core.plan_headings(plan) is not None
    if rotations:
        got = _core.validate_rotations(instance, plan, semantics)
        if k_robust > 0 and isinstance(got, _core.PlanCosts):
            got = _core.validate(instance, plan, semantics, k_robust)  # robustness: turns hold the tile
    else:
        got = _core.validate(instance, plan, semantics, k_robust)
    if isinstance(got, _core.PlanCosts):
        costs = list(got.costs)
        return Validation(True, semantics, got.sum_of_costs, got.makespan, costs, None, list(got.notes), rotations)
    names = [a.name for a in instance.agents]
    agent_names = [names[i] for i in got.agents if 0 <= i < len(names)] if got.kind != "unknown_agent" else []
    v = Violation(got.kind, list(got.agents), agent_names, got.time, list(got.cells), got.message)
    return Validation(False, semantics, violation=v, notes=[], rotations=rotations)


@dataclass(frozen=True)
class InstanceInfo:
    """What :func:`info` tells about an instance."""

    title: str
    width: int
    height: int
    tiles: int
    free_tiles: int
    blocked_tiles: int
    walls: int
    edges: int
    agents: int
    individual_costs: list[int | None]
    infeasible_agents: list[str]
    soc_lower_bound: int | None
    makespan_lower_bound: int | None

    def to_json(self) -> dict[str, Any]:
        return dict(self.__dict__)


def info(instance: Instance) -> InstanceInfo:
    """Size, free tiles, walls, agents, and the lower bounds from each agent's shortest path
    alone: their sum bounds the sum-of-costs, their maximum the makespan (``None`` when some
    agent cannot reach its goal at all)."""
    costs = instance.individual_costs()
    agents = instance.agents
    infeasible = [agents[i].name for i, c in enumerate(costs) if c is None]
    known = [c for c in costs if c is not None]
    ok = not infeasible
    return InstanceInfo(
        title=instance.title,
        width=instance.width,
        height=instance.height,
        tiles=instance.width * instance.height,
        free_tiles=instance.num_free,
        blocked_tiles=len(instance.blocked),
        walls=len(instance.walls),
        edges=len(instance.edges),
        agents=len(agents),
        individual_costs=costs,
        infeasible_agents=infeasible,
        soc_lower_bound=sum(known) if ok else None,
        makespan_lower_bound=max(known, default=0) if ok else None,
    )
