"""The Python form of a program runs in the twin through Ozobot's own library.

``ozomapf program reflex -o reflex.py`` is run by the twin under the real ``ozobot-evo`` 0.3.2
(its ``EvoHandle``, ``Evo``, web driver and pydantic models; the twin plays the editor's web
runtime, ``python/ozomapf/twin/evo_child.py``) in the Python 3.13 environment of
``scripts/evo-env`` (which CI creates before pytest; without it these tests fail, naming the
script). Its ``.ozocode`` form drives the same simulated robots to the same run, noise and all:
the same outcome, the same final poses and trace to the last bit, on the paper's maps. The
stand-in (``evo_standin.py``, the fallback without Python 3.13) gives the same run too. A
changed ``.py`` gives another run (so the comparison can fail), and a broken one an error
``file:line: Kind: message``, without a traceback.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

import ozomapf
from ozomapf import _core, twin
from ozomapf.twin import evo_library
from ozomapf.twin.evo_standin import EvoProgram, ProgramError
from ozomapf.twin.plans import compile_plan


def _show(name: str, semantics: str) -> str:
    instance = ozomapf.load_instance(name)
    result = ozomapf.solve(instance, semantics=semantics)
    assert result.plan is not None
    assert ozomapf.validate(instance, result.plan, semantics=semantics).ok
    return compile_plan(instance, result.plan, semantics)


def _evo_python() -> Path:
    python = evo_library.evo_python()
    assert python is not None, "no Python 3.13 environment with ozobot-evo: run scripts/evo-env"
    return python


@pytest.mark.parametrize(("name", "semantics"), [("snake", "standard"), ("swap", "m2u"), ("ordering", "standard")])
def test_reflex_py_through_ozobot_evo_gives_the_ozocode_run(name: str, semantics: str) -> None:
    _evo_python()
    show = _show(name, semantics)
    oz = _core.reflex_program("ozocode", wait_for_flash=True)
    py = _core.reflex_program("py", wait_for_flash=True)
    for seed in (0, 1):
        a = twin.simulate(show, program=oz, noise="default", seed=seed, trace=True)
        b = twin.simulate(show, program=py, noise="default", seed=seed, trace=True, program_name="reflex.py")
        assert b.program_runtime is not None and b.program_runtime.startswith(evo_library.LIBRARY)
        assert a == b
        assert a.trace == b.trace and a.trace is not None
        assert a.trace != twin.simulate(show, program=oz, noise="default", seed=seed + 7, trace=True).trace


def test_the_stand_in_gives_the_same_run_and_says_it_is_the_stand_in(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("OZOMAPF_EVO_PYTHON", "standin")
    show = _show("ordering", "standard")
    oz = _core.reflex_program("ozocode", wait_for_flash=True)
    py = _core.reflex_program("py", wait_for_flash=True)
    outcomes = set()
    for seed in range(4):
        a = twin.simulate(show, program=oz, noise="default", seed=seed, trace=True)
        b = twin.simulate(show, program=py, noise="default", seed=seed, trace=True)
        assert b.program_runtime == evo_library.STANDIN
        assert a == b and a.trace == b.trace
        outcomes.add(a.failure is None)
    assert True in outcomes, "at least one run of the four must succeed"


def test_each_robot_opens_its_name_through_the_web_driver() -> None:
    python = _evo_python()
    show = _show("ordering", "standard")
    py = _core.reflex_program("py", robot_name="Evo 7")
    simulate_show = _core.simulate_show_controlled
    with evo_library.python_controllers(py, "reflex.py", 3) as (controllers, runtime):
        assert runtime == evo_library.runtime_name() and str(python) in runtime
        result = json.loads(simulate_show(show, controllers, None, 0, 0, False))
        assert all(isinstance(c, evo_library.LibraryProgram) for c in controllers)
        # The name reaches the twin only as the robot name of the web runtime's remote calls.
        assert [c.robot_name for c in controllers] == ["Evo 7"] * 3  # type: ignore[attr-defined]
    assert result["outcome"]["status"] == "success"


def test_a_changed_program_changes_the_run() -> None:
    _evo_python()
    show = _show("ordering", "standard")
    py = _core.reflex_program("py", wait_for_flash=True)
    faster = py.replace("line_following_speed.write(37)", "line_following_speed.write(60)")
    assert faster != py
    a = twin.simulate(show, program=py, noise="off")
    b = twin.simulate(show, program=faster, noise="off")
    assert a.final_poses != b.final_poses or a.failure != b.failure


def _run_error(source: str) -> str:
    show = _show("ordering", "standard")
    with pytest.raises(ProgramError) as e:
        twin.simulate(show, program=source, noise="off", program_name="p.py")
    return str(e.value)


def test_the_library_refuses_a_handle_without_the_robots_name() -> None:
    _evo_python()
    py = _core.reflex_program("py").replace("EvoHandle(name=ROBOT_NAME)", "EvoHandle()")
    line = py.splitlines().index("    async with EvoHandle() as evo:") + 1
    assert (
        _run_error(py)
        == f"p.py:{line}: MissingRobotSelectorError: Cannot select robot, selector parameter missing: name"
    )


def test_what_the_twin_does_not_model_and_broken_programs_are_named_by_line() -> None:
    _evo_python()
    py = _core.reflex_program("py")
    lines = py.splitlines()
    at = next(i for i, line in enumerate(lines) if "follow_line(direction)" in line)
    tone = lines[at].replace("ways = await evo.follow_line(direction)", "await evo.play_tone(440, 1)")
    got = _run_error("\n".join([*lines[:at], tone, *lines[at + 1 :]]) + "\n")
    assert got.startswith(f"p.py:{at + 1}: TwinUnsupportedError: the twin does not model the robot's 'playTone'")
    assert _run_error("x = 1\ndef (:\n").startswith("p.py:2: SyntaxError")
    assert _run_error("import asyncio\nasyncio.run(asyncio.Event().wait())\n") == (
        "p.py:2: ProgramWaitsForeverError: the program waits, and no timer or robot action can end the wait"
    )


def test_the_cli_runs_a_py_program_says_through_what_and_names_the_line_of_its_error(tmp_path: Path) -> None:
    _evo_python()
    reflex = tmp_path / "reflex.py"
    subprocess.run(
        [sys.executable, "-m", "ozomapf.cli", "program", "reflex", "--wait-for-flash", "-o", str(reflex)],
        check=True,
        capture_output=True,
    )
    ok = subprocess.run(
        [sys.executable, "-m", "ozomapf.cli", "simulate", "ordering", "--program", str(reflex), "--noise", "off"],
        capture_output=True,
        text=True,
    )
    assert ok.returncode == 0, ok.stderr
    assert "success" in ok.stdout and str(reflex) in ok.stdout
    assert f"the Python program ran through {evo_library.LIBRARY}" in ok.stderr
    broken = tmp_path / "broken.py"
    lines = reflex.read_text().splitlines()
    at = next(i for i, line in enumerate(lines) if "follow_line(direction)" in line)
    lines[at] = lines[at].replace("follow_line(direction)", "follow_lines(direction)")
    broken.write_text("\n".join(lines) + "\n")
    bad = subprocess.run(
        [sys.executable, "-m", "ozomapf.cli", "simulate", "ordering", "--program", str(broken), "--noise", "off"],
        capture_output=True,
        text=True,
    )
    assert bad.returncode == 2
    assert f"{broken}:{at + 1}: AttributeError: 'Evo' object has no attribute 'follow_lines'" in bad.stderr
    assert "Traceback" not in bad.stderr


def test_the_stand_in_names_a_syntax_error_a_missing_start_and_a_missing_name() -> None:
    with pytest.raises(ProgramError, match=r"p\.py:2: SyntaxError"):
        EvoProgram("x = 1\ndef (:\n", "p.py")
    with pytest.raises(ProgramError, match="starts nothing"):
        EvoProgram("x = 1\n", "p.py")
    py = _core.reflex_program("py").replace("EvoHandle(name=ROBOT_NAME)", "EvoHandle()")
    with pytest.raises(ProgramError, match="MissingRobotSelectorError"):
        EvoProgram(py, "p.py").step(None)


def test_an_experiment_runs_the_py_form_like_the_ozocode_form() -> None:
    _evo_python()
    plan = twin.build_plans([("ordering", ozomapf.load_instance("ordering"))], "standard")[0]
    noise = twin.resolve_noise("default")
    oz = _core.reflex_program("ozocode", wait_for_flash=True)
    py = _core.reflex_program("py", wait_for_flash=True)
    a = twin.run_experiment([plan], runs=3, seed=2, noise=noise, program_ozocode=oz, threads=1)
    b = twin.run_experiment([plan], runs=3, seed=2, noise=noise, program_ozocode=py, threads=1)
    assert a.plans[0].failures == b.plans[0].failures
    assert len(a.plans[0].failures) == 3
