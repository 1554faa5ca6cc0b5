"""The reflex program for Ozobot's Python runtime (``ozomapf program reflex -o reflex.py``).

- API check: every module, class, function and attribute the generated files use exists in
  Ozobot's library, by ``ozomapf.twin.evo_check.check_python_program``: against the library
  installed in the Python 3.13 environment of ``scripts/evo-env`` and against the recorded
  listing of ``ozobot-evo`` 0.3.2 (``python/ozomapf/twin/evo_api_0.3.2.json``, the fallback
  without that environment), which a test holds equal to the installed library's.
- Runs: the ``.py`` runs through the real ``ozobot-evo`` (``evo_library.LibraryProgram``, a
  Python 3.13 child) and through the twin's stand-in (``evo_standin.EvoProgram``) against a view
  that answers like the interpreter's scripted mock robot; both action sequences equal the
  ``.ozocode`` form's in the program interpreter (``_core.interpret_program``).
  (``tests/test_twin_python_program.py`` runs both forms in the twin itself.)
- ``--robot-name``: the program opens the robot by the name given, one file per robot.
"""

from __future__ import annotations

import json
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

import ozomapf
from ozomapf import _core
from ozomapf.twin import evo_check, evo_library
from ozomapf.twin.evo_standin import EvoProgram


@pytest.fixture(params=["installed", "recorded"])
def listing(request: pytest.FixtureRequest, monkeypatch: pytest.MonkeyPatch) -> Iterator[str]:
    """Checks against the installed library, or (no Python 3.13 environment) the recorded listing."""
    if request.param == "recorded":
        monkeypatch.setenv("OZOMAPF_EVO_PYTHON", "standin")
    else:
        assert evo_library.evo_python() is not None, "no Python 3.13 environment with ozobot-evo: run scripts/evo-env"
    evo_check._listing.cache_clear()
    source = evo_check.api_source()
    assert ("recorded" in source) == (request.param == "recorded"), source
    yield request.param
    evo_check._listing.cache_clear()


def _check(tmp_path: Path, text: str) -> list[tuple[int, int, str]]:
    path = tmp_path / "p.py"
    path.write_text(text, encoding="utf-8")
    return evo_check.check_python_program(path)


def test_the_recorded_listing_is_the_installed_librarys() -> None:
    python = evo_library.evo_python()
    assert python is not None, "no Python 3.13 environment with ozobot-evo: run scripts/evo-env"
    got = subprocess.run([str(python), "-I", str(evo_check.CHILD)], capture_output=True, text=True, check=True)
    live = json.loads(got.stdout)
    recorded = json.loads(evo_check.RECORDED.read_text())
    assert live["packages"] == recorded["packages"] == ["ozobot-evo 0.3.2", "ozobot-linefollower 0.3.2"]
    assert live["modules"] == recorded["modules"]
    assert live["classes"] == recorded["classes"]
    assert "follow_line" in live["classes"]["LineFollower"]["members"]


@pytest.mark.parametrize("flash", [False, True])
def test_every_name_the_reflex_program_uses_is_in_the_library(tmp_path: Path, listing: str, flash: bool) -> None:
    assert _check(tmp_path, _core.reflex_program("py", wait_for_flash=flash)) == []


def test_the_check_catches_a_misspelt_name_at_its_line_and_column(tmp_path: Path, listing: str) -> None:
    text = _core.reflex_program("py")
    lines = text.splitlines()
    for old, new, what in [
        ("line_following_speed", "line_follow_speed", "EvoVirtualMemory has no attribute 'line_follow_speed'"),
        ("NamedColor.RED", "NamedColor.ORANGE", "NamedColor has no attribute 'ORANGE'"),
        (").value", ").colour", "Sample has no attribute 'colour'"),
        ("evo.follow_line(", "evo.follow_lines(", "Evo has no attribute 'follow_lines'"),
        ("import EvoHandle", "import EvoHandel", "ozobot.evo has no EvoHandel"),
    ]:
        at = next(i for i, line in enumerate(lines) if old in line)
        changed = "\n".join([*lines[:at], lines[at].replace(old, new, 1), *lines[at + 1 :]]) + "\n"
        found = _check(tmp_path, changed)
        assert found, (old, new)
        line, col, message = found[0]
        assert line == at + 1 and message.startswith(what), found
        name = new.split(".")[-1].split("(")[0].removeprefix("import ")
        assert lines[at].replace(old, new, 1)[col - 1 :].startswith(name) or "import" in new, (col, lines[at])
    assert _check(tmp_path, "x = (\n")[0][2].startswith("SyntaxError")
    with pytest.raises(ozomapf.InputError, match="cannot read"):
        evo_check.check_python_program(tmp_path / "missing.py")


def test_primitive_programs_in_python_use_only_the_library(tmp_path: Path, listing: str) -> None:
    instance = ozomapf.load_instance("ordering")
    from ozomapf.cli.program import solve_with_rotations

    plan = solve_with_rotations(instance, "m2u").plan
    assert plan is not None
    assert ozomapf.validate(instance, plan, semantics="m2u").ok
    for _, text in _core.primitive_programs(instance, plan, None, "py"):
        assert _check(tmp_path, text) == []
        assert "await evo.rotate(" in text or "await evo.follow_line(" in text


def test_program_reflex_writes_one_file_per_robot_name(tmp_path: Path) -> None:
    out = tmp_path / "reflex.py"
    cmd = [sys.executable, "-m", "ozomapf.cli", "program", "reflex", "-o", str(out)]
    subprocess.run([*cmd, "--robot-name", "A", "--robot-name", 'Evo "2"'], check=True, capture_output=True)
    a, b = (tmp_path / "reflex_A.py").read_text(), (tmp_path / "reflex_Evo__2_.py").read_text()
    assert '\nROBOT_NAME = "A"\n' in a and '\nROBOT_NAME = "Evo \\"2\\""\n' in b
    assert a.replace('"A"', '"Evo"') == _core.reflex_program("py")
    assert a.endswith("\nasyncio.run(main())\n") and "__main__" not in a
    assert not out.exists()
    bad = subprocess.run([*cmd[:-2], "-o", str(tmp_path / "r.ozocode"), "--robot-name", "A"], capture_output=True)
    assert bad.returncode == 2 and b"--robot-name is for the .py form" in bad.stderr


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


def run_program(
    path: Path, colors: list[str], segments: int, max_actions: int, runtime: str
) -> list[tuple[str, float, str]]:
    """The actions the file takes through the real ozobot-evo (``runtime="library"``) or the
    twin's stand-in, in the interpreter's trace form."""
    program: Any
    if runtime == "library":
        python = evo_library.evo_python()
        assert python is not None, "no Python 3.13 environment with ozobot-evo: run scripts/evo-env"
        program = evo_library.LibraryProgram(path.read_text(), str(path), python)
    else:
        program = EvoProgram.from_file(path)
    try:
        return _actions(program, ScriptedView(colors, segments), max_actions)
    finally:
        if runtime == "library":
            program.close()


def _actions(program: Any, view: ScriptedView, max_actions: int) -> list[tuple[str, float, str]]:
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


@pytest.mark.parametrize("runtime", ["library", "stand-in"])
@pytest.mark.parametrize(
    ("flash", "colors", "segments"),
    [
        (False, ["red", "black", "blue", "white"], 5),
        (True, ["white", "white", "red", "black", "green", "blue"], 3),
        (True, ["red"], 1),
    ],
)
def test_the_python_form_acts_like_the_ozocode_form(
    tmp_path: Path, flash: bool, colors: list[str], segments: int, runtime: str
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
    got = run_program(py, colors, segments, n, runtime)
    assert normalised(got) == normalised(expected)
    kinds = {k for k, _, _ in expected}
    assert "follow_line" in kinds
    # Algorithm 2 from confirmed blocks: a color off the speed table (white: no line) also stops.
    assert ("stop" in kinds) == any(c not in ("red", "black", "blue") for c in colors)
    speeds = {a for k, a, _ in expected if k == "follow_line"}
    assert speeds <= {37.0, 30.0, 23.0, 21.0} and len(speeds) >= min(2, len(set(colors)))


@pytest.mark.parametrize("runtime", ["library", "stand-in"])
def test_primitive_programs_act_alike_in_both_forms(tmp_path: Path, runtime: str) -> None:
    instance = ozomapf.load_instance("3x3_2a")
    from ozomapf.cli.program import solve_with_rotations

    plan = solve_with_rotations(instance, "standard").plan
    assert plan is not None
    assert ozomapf.validate(instance, plan).ok
    oz = dict(_core.primitive_programs(instance, plan, None, "ozocode"))
    py = dict(_core.primitive_programs(instance, plan, None, "py"))
    assert oz.keys() == py.keys() == {a.name for a in instance.agents}
    for name in oz:
        expected = _core.interpret_program(oz[name], ["red"], 100, 500)
        path = tmp_path / f"{name}.py"
        path.write_text(py[name])
        got = run_program(path, ["red"], 100, 500, runtime)
        assert normalised(got) == normalised(expected)
        assert expected[-1][0] == "finished"


def test_primitive_programs_in_python_open_the_robot_named_after_their_agent(tmp_path: Path) -> None:
    cmd = [sys.executable, "-m", "ozomapf.cli", "program", "primitives", "3x3_2a", "--format", "py"]
    subprocess.run([*cmd, "-o", str(tmp_path)], check=True, capture_output=True)
    names = [a.name for a in ozomapf.load_instance("3x3_2a").agents]
    for name in names:
        text = (tmp_path / f"{name}.py").read_text()
        assert f'\nROBOT_NAME = "{name}"\n' in text
        assert "EvoHandle(name=ROBOT_NAME)" in text
    assert len(list(tmp_path.glob("*.py"))) == len(names) == 2


def test_the_check_follows_the_sync_handle_and_the_robot_passed_on(tmp_path: Path, listing: str) -> None:
    text = (
        "from ozobot.evo import SyncEvoHandle\n"
        "from ozobot.linefollower import Direction\n\n\n"
        "def go(robot):\n"
        "    robot.follow_line(Direction.STRAIGHT)\n"
        "    robot.data.surface_colour.read()\n\n\n"
        'with SyncEvoHandle(name="A") as evo:\n'
        "    go(evo)\n"
        "    evo.follow_lines(Direction.LEFT)\n"
    )
    found = _check(tmp_path, text)
    assert [(line, col) for line, col, _ in found] == [(7, 16), (12, 9)], found
    assert "surface_colour" in found[0][2] and "follow_lines" in found[1][2]
