"""The server's bridge to the ozomapf core: native TOML <-> instance <-> the editor's JSON, and
solve -> validate -> compile a show. The TOML format has one implementation, the core's; the
pages never parse it.

Errors are `ApiError`s carrying what the page shows (a kind, a message, the TOML line).
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from typing import Any

import ozomapf
from ozomapf import _core

from . import limits
from .errors import ApiError

DEFAULT_SEMANTICS = "m2u"


def parse_toml(text: str, source: str = "instance.toml") -> Any:
    """A native TOML text as an instance within the server's limits; a parse error names its line."""
    try:
        return limits.check_instance(_core.read_instance(text, source, "native"), source)
    except _core.InputError as e:
        raise ApiError(400, "parse", str(e), line=e.line) from None
    except ValueError as e:
        raise ApiError(400, "instance", str(e)) from None


def read_any(text: str, source: str) -> Any:
    """An instance in any format the core reads (the format detected from the text and name),
    within the server's limits."""
    try:
        return limits.check_instance(_core.read_instance(text, source, None), source)
    except _core.InputError as e:
        raise ApiError(400, "parse", str(e), line=e.line) from None


def to_toml(instance: Any) -> str:
    try:
        return str(_core.write_instance(instance, "native"))
    except ValueError as e:
        raise ApiError(400, "instance", str(e)) from None


def to_editor(instance: Any) -> dict[str, Any]:
    """An instance as the editor's JSON (x = column, y = row)."""
    return {
        "title": instance.title,
        "width": instance.width,
        "height": instance.height,
        "blocked": [list(c) for c in instance.blocked],
        "walls": [[list(a), list(b)] for a, b in instance.walls],
        "agents": [{"name": a.name, "start": list(a.start), "goal": list(a.goal)} for a in instance.agents],
    }


def from_editor(data: Any) -> Any:
    """The editor's JSON as an instance; anything malformed is a `bad_request` or `instance` error."""
    if not isinstance(data, dict):
        raise ApiError(400, "bad_request", "the instance must be a JSON object")
    width, height = limits.check_side(data.get("width"), "width"), limits.check_side(data.get("height"), "height")
    agents_in = data.get("agents", [])
    if not isinstance(agents_in, list):
        raise ApiError(400, "bad_request", "'agents' must be a list")
    if len(agents_in) > limits.MAX_AGENTS:
        raise ApiError(413, "too_large", f"{len(agents_in)} agents; the server takes at most {limits.MAX_AGENTS}")
    size = (width, height)
    agents = []
    for i, a in enumerate(agents_in):
        if not isinstance(a, dict) or not isinstance(a.get("name"), str):
            raise ApiError(400, "bad_request", f"agent {i + 1} needs a name")
        name = a["name"].strip()
        if not name:
            raise ApiError(400, "instance", f"agent {i + 1} has an empty name")
        for what in ("start", "goal"):
            if a.get(what) is None:
                raise ApiError(400, "instance", f"agent '{name}' has no {what} yet")
        start, goal = _xy(a["start"], f"agent '{name}' start", size), _xy(a["goal"], f"agent '{name}' goal", size)
        agents.append((name, start, goal))
    blocked = [_xy(c, "a blocked tile", size) for c in _list(data, "blocked")]
    walls = []
    for w in _list(data, "walls"):
        if not isinstance(w, list) or len(w) != 2:
            raise ApiError(400, "bad_request", "a wall is a pair of tiles [[x, y], [x, y]]")
        walls.append((_xy(w[0], "a wall tile", size), _xy(w[1], "a wall tile", size)))
    title = data.get("title", "")
    if not isinstance(title, str):
        raise ApiError(400, "bad_request", "'title' must be a string")
    try:
        return _core.Instance(width, height, agents, blocked, walls, title)
    except ValueError as e:
        raise ApiError(400, "instance", str(e)) from None


def _list(data: dict[str, Any], key: str) -> list[Any]:
    v = data.get(key, [])
    if not isinstance(v, list):
        raise ApiError(400, "bad_request", f"'{key}' must be a list")
    return v


def _xy(v: Any, what: str, size: tuple[int, int]) -> tuple[int, int]:
    ok = isinstance(v, list | tuple) and len(v) == 2 and all(isinstance(n, int) and not isinstance(n, bool) for n in v)
    if not ok:
        raise ApiError(400, "bad_request", f"{what} must be [x, y], not {json.dumps(v)[:80]}")
    if not (0 <= v[0] < size[0] and 0 <= v[1] < size[1]):
        raise ApiError(400, "instance", f"{what} [{v[0]}, {v[1]}] is outside the {size[0]}x{size[1]} map")
    return (v[0], v[1])


@dataclass(frozen=True)
class Solved:
    show_json: str
    cost: int
    makespan: int
    semantics: str


def check_semantics(semantics: str) -> str:
    if semantics not in ozomapf.SEMANTICS:
        raise ApiError(
            400, "bad_request", f"unknown semantics '{semantics}' (expected one of {', '.join(ozomapf.SEMANTICS)})"
        )
    return semantics


def solve_show(instance: Any, semantics: str, preset: str | None, time_limit_s: float) -> Solved:
    """Solves within `time_limit_s`, validates the plan, and compiles its show with a display
    profile preset (docs/profile.md; None: the default, the paper's prototype). Run by the solve
    worker (ozomapf.server.solve_worker), a child process with the server's memory limit."""
    check_semantics(semantics)
    problem = instance.problem()
    if problem:
        raise ApiError(400, "instance", problem)
    result = ozomapf.solve(instance, semantics, time_limit=time_limit_s)
    if result.plan is None:
        reason = result.no_plan.message if result.no_plan is not None else "the solver found no plan"
        raise ApiError(422, "no_plan", reason)
    verdict = ozomapf.validate(instance, result.plan, semantics)
    if not verdict.ok or verdict.soc is None or verdict.makespan is None:
        why = verdict.violation.message if verdict.violation is not None else "unknown"
        raise ApiError(422, "validation", f"the solver's plan does not validate: {why}")
    plan = result.plan
    if plan.semantics != semantics:  # the show's U-turn and timing rules follow the plan's semantics
        plan = ozomapf.Plan(plan.paths, plan.names, semantics)
    try:
        show = _core.compile_show(instance, plan, preset=preset)
    except ValueError as e:
        raise ApiError(400, "bad_request", str(e)) from None
    return Solved(str(show), verdict.soc, verdict.makespan, semantics)
