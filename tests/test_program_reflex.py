"""The reflex program for Ozobot's Python runtime (``ozomapf program reflex -o reflex.py``).

- API check: every module, class, function and attribute the generated file uses exists in the
  published ``ozobot-evo`` 0.3.2 API (with ``ozobot-linefollower`` 0.3.2), as listed in
  ``tests/data/ozobot_evo_0.3.2_api.json`` (extracted from the wheels by
  ``tests/data/extract_ozobot_api.py``; nothing is downloaded here). Attribute chains on the
  robot are followed through the API's type annotations (``evo.data`` is an
  ``EvoVirtualMemory``, its ``surface_color`` a region whose ``read()`` gives a ``Sample`` with
  ``.value``, ...).
- Stand-in run: the ``.py`` runs through the twin's stand-in for that API
  (``ozomapf.twin.evo_standin.EvoProgram``) against a view that answers like the interpreter's
  scripted mock robot; its action sequence equals the ``.ozocode`` form's in the program
  interpreter (``_core.interpret_program``). (``tests/test_twin_python_program.py`` runs both
  forms in the twin itself.)
"""

from __future__ import annotations

import ast
import asyncio
import json
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

import ozomapf
from ozomapf import _core
from ozomapf.twin.evo_standin import EvoProgram

API = json.loads((Path(__file__).parent / "data" / "ozobot_evo_0.3.2_api.json").read_text())
CLASSES: dict[str, Any] = API["classes"]
TRACK_MM = 23.0


def _split_type(t: str) -> tuple[str, list[str]]:
    """``A[B[C], D]`` -> ``("A", ["B[C]", "D"])``."""
    t = t.strip()
    if "[" not in t:
        return t, []
    head, inner = t[: t.index("[")], t[t.index("[") + 1 : t.rindex("]")]
    args, depth, cur = [], 0, ""
    for ch in inner:
        if ch == "," and depth == 0:
            args.append(cur.strip())
            cur = ""
            continue
        depth += ch == "["
        depth -= ch == "]"
        cur += ch
    args.append(cur.strip())
    return head, args


def _first_of_union(t: str) -> str:
    """``A[B | C] | None`` -> ``A[B | C]``: the first member of a top-level union."""
    depth = 0
    for i, ch in enumerate(t):
        depth += ch == "["
        depth -= ch == "]"
        if ch == "|" and depth == 0:
            return t[:i].strip()
    return t.strip()


def _member(cls: str, name: str) -> tuple[bool, str | None]:
    """Whether class ``cls`` (or a base) has ``name``, and its annotated type."""
    seen: list[str] = [cls]
    while seen:
        c = seen.pop(0)
        info = CLASSES.get(c)
        if info is None:
            continue
        if name in info["members"]:
            return True, info["members"][name]
        seen += info["bases"]
    return False, None


class ApiChecker(ast.NodeVisitor):
    """Resolves the names a generated program uses against the API listing."""

    def __init__(self) -> None:
        self.errors: list[str] = []
        self.used: set[str] = set()
        self.imported: dict[str, str] = {}  # local name -> class
        self.robot_from_handle = False

    def visit_ImportFrom(self, node: ast.ImportFrom) -> None:
        mod = node.module or ""
        names = API["modules"].get(mod)
        if names is None:
            self.errors.append(f"module {mod} is not part of the API")
            return
        for a in node.names:
            if a.name not in names:
                self.errors.append(f"{mod} has no {a.name}")
            self.imported[a.asname or a.name] = a.name
            self.used.add(f"{mod}.{a.name}")

    def visit_Import(self, node: ast.Import) -> None:
        for a in node.names:
            if a.name != "asyncio":
                self.errors.append(f"import {a.name}: only asyncio and the Ozobot API are expected")

    def visit_AsyncWith(self, node: ast.AsyncWith) -> None:
        for item in node.items:
            call = item.context_expr
            if isinstance(call, ast.Call) and isinstance(call.func, ast.Name):
                cls = self.imported.get(call.func.id)
                ok, ret = _member(cls or "", "__aenter__")
                if ok and ret == "Evo" and isinstance(item.optional_vars, ast.Name):
                    self.robot_from_handle = item.optional_vars.id == "evo"
        self.generic_visit(node)

    def type_of(self, e: ast.expr) -> str | None:
        """The API type of an expression (``None``: not an API value)."""
        if isinstance(e, ast.Name):
            if e.id == "evo":
                return "Evo"
            return f"type:{self.imported[e.id]}" if e.id in self.imported else None
        if isinstance(e, ast.Await):
            return self.type_of(e.value)
        if isinstance(e, ast.Call):
            return self.type_of(e.func)
        if isinstance(e, ast.Attribute):
            if isinstance(e.value, ast.Name) and e.value.id == "asyncio":
                if not hasattr(asyncio, e.attr):
                    self.errors.append(f"asyncio has no {e.attr}")
                return None
            receiver = self.type_of(e.value)
            if receiver is None:
                return None
            head, args = _split_type(receiver.removeprefix("type:"))
            ok, ann = _member(head, e.attr)
            self.used.add(f"{head}.{e.attr}")
            if not ok:
                self.errors.append(f"{head} has no attribute {e.attr!r} (line {e.lineno})")
                return None
            if ann == "T" and args:
                return args[0]  # a region's read() gives its type argument
            if ann is None or ann == "None":
                return None
            return _first_of_union(ann)
        return None

    def visit_Attribute(self, node: ast.Attribute) -> None:
        self.type_of(node)
        # Nested attributes are resolved as part of this chain.
        for child in ast.iter_child_nodes(node):
            if not isinstance(child, ast.Attribute):
                self.visit(child)


def check_api(source: str) -> ApiChecker:
    checker = ApiChecker()
    checker.visit(ast.parse(source))
    return checker


@pytest.mark.parametrize("flash", [False, True])
def test_every_name_the_reflex_program_uses_is_in_the_published_api(flash: bool) -> None:
    text = _core.reflex_program("py", wait_for_flash=flash)
    checker = check_api(text)
    assert checker.errors == []
    assert checker.robot_from_handle, "the robot must come from 'async with EvoHandle() as evo'"
    for name in [
        "ozobot.evo.EvoHandle",
        "Evo.follow_line",
        "Evo.data",
        "EvoVirtualMemory.line_following_speed",
        "EvoVirtualMemory.surface_color",
        "ReadableWritableRegion.write",
        "ReadableWatchableRegion.read",
        "Sample.value",
        "NamedColor.RED",
        "Direction.STRAIGHT",
    ]:
        assert name in checker.used, f"{name} not used: {sorted(checker.used)}"


def test_the_checker_catches_a_misspelt_name() -> None:
    text = _core.reflex_program("py").replace("line_following_speed", "line_follow_speed")
    assert any("line_follow_speed" in e for e in check_api(text).errors)
    text = _core.reflex_program("py").replace("NamedColor.RED", "NamedColor.ORANGE")
    assert any("ORANGE" in e for e in check_api(text).errors)
    text = _core.reflex_program("py").replace(".value", ".colour")
    assert any("colour" in e for e in check_api(text).errors)


def test_primitive_programs_in_python_use_only_the_api() -> None:
    instance = ozomapf.load_instance("ordering")
    from ozomapf.cli.program import solve_with_rotations

    plan = solve_with_rotations(instance, "m2u").plan
    assert plan is not None
    used: set[str] = set()
    for _, text in _core.primitive_programs(instance, plan, None, "py"):
        checker = check_api(text)
        assert checker.errors == []
        used |= checker.used
    assert {"Evo.rotate", "Evo.follow_line", "Evo.data"} <= used


# The scripted robot of ``_core.interpret_program``, as a view for the twin's stand-in.


class ScriptedView:
    """What ``EvoProgram.step`` reads, answering like the interpreter's scripted robot: after k
    timed actions the surface shows ``colors[k % len]``; after j line followings there is a way
    straight while j < segments."""

    def __init__(self, colors: list[str], segments: int) -> None:
        self.colors, self.segments = colors, segments
        self.actions = 0
        self.follows = 0
        self.speed = 0.0
        self.direction = "forward"

    def surface_color(self) -> str:
        return self.colors[self.actions % len(self.colors)]

    def way_available(self, direction: str) -> bool:
        return direction == "forward" and self.follows < self.segments

    def set_line_follow_speed(self, speed_mm_s: float) -> None:
        self.speed = speed_mm_s

    def choose_direction(self, direction: str) -> None:
        self.direction = direction


WORDS = {"forward": "straight", "left": "left", "right": "right", "backward": "backward"}


def run_in_stand_in(path: Path, colors: list[str], segments: int, max_actions: int) -> list[tuple[str, float, str]]:
    """The actions the file takes through the twin's ozobot-evo stand-in, in the interpreter's
    trace form."""
    program = EvoProgram.from_file(path)
    view = ScriptedView(colors, segments)
    trace: list[tuple[str, float, str]] = []
    while len(trace) < max_actions:
        action = program.step(view)
        kind = action[0]
        if kind == "finished":
            trace.append(("finished", 0.0, ""))
            break
        if kind == "follow_line":
            view.follows += 1
            trace.append(("follow_line", view.speed, WORDS[view.direction]))
        elif kind == "rotate":
            trace.append(("rotate", float(action[1]), f"{action[2]:.6f}"))
        elif kind == "move":
            trace.append(("move", float(action[1]), f"{action[2]}"))
        elif kind == "stop":
            trace.append(("stop", 0.0, ""))
        else:
            assert kind == "delay", action
            trace.append(("delay", float(action[1]), ""))
        view.actions += 1
    return trace


def normalised(trace: list[tuple[str, float, str]]) -> list[tuple[str, float, str]]:
    out = []
    for kind, a, b in trace:
        if kind == "rotate":
            b = f"{float(b):.3f}"
        out.append((kind, round(a, 9), b))
    return out


@pytest.mark.parametrize(
    ("flash", "colors", "segments"),
    [
        (False, ["red", "black", "blue", "white"], 5),
        (True, ["white", "white", "red", "black", "green", "blue"], 3),
        (True, ["red"], 1),
    ],
)
def test_the_python_form_acts_like_the_ozocode_form(
    tmp_path: Path, flash: bool, colors: list[str], segments: int
) -> None:
    py = tmp_path / "reflex.py"
    oz = tmp_path / "reflex.ozocode"
    args = ["--wait-for-flash"] if flash else []
    for out in (py, oz):
        subprocess.run(
            [sys.executable, "-m", "ozomapf.cli", "program", "reflex", *args, "-o", str(out)],
            check=True,
            capture_output=True,
        )
    n = 40
    expected = _core.interpret_program(oz.read_text(), colors, segments, n)
    got = run_in_stand_in(py, colors, segments, n)
    assert normalised(got) == normalised(expected)
    kinds = {k for k, _, _ in expected}
    assert "follow_line" in kinds and "stop" in kinds
    speeds = {a for k, a, _ in expected if k == "follow_line"}
    assert speeds <= {37.0, 30.0, 23.0, 21.0} and len(speeds) >= min(2, len(set(colors)))


def test_primitive_programs_act_alike_in_both_forms(tmp_path: Path) -> None:
    instance = ozomapf.load_instance("3x3_2a")
    from ozomapf.cli.program import solve_with_rotations

    plan = solve_with_rotations(instance, "standard").plan
    assert plan is not None
    oz = dict(_core.primitive_programs(instance, plan, None, "ozocode"))
    py = dict(_core.primitive_programs(instance, plan, None, "py"))
    assert oz.keys() == py.keys() == {a.name for a in instance.agents}
    for name in oz:
        expected = _core.interpret_program(oz[name], ["red"], 100, 500)
        path = tmp_path / f"{name}.py"
        path.write_text(py[name])
        got = run_in_stand_in(path, ["red"], 100, 500)
        assert normalised(got) == normalised(expected)
        assert expected[-1][0] == "finished"
