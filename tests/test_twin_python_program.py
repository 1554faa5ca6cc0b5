"""The Python form of a program runs in the twin (``python/ozomapf/twin/evo_standin.py``).

The reflex program written for Ozobot's Python API (``ozomapf program reflex -o reflex.py``) and
its ``.ozocode`` form drive the same simulated robots to the same run, noise and all: the same
outcome, the same final poses to the last bit. A changed ``.py`` gives another run (so the
comparison can fail), and a broken one an error naming its file and line.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

import ozomapf
from ozomapf import _core, twin
from ozomapf.twin.evo_standin import EvoProgram, ProgramError
from ozomapf.twin.plans import compile_plan


def _show(name: str, semantics: str) -> str:
    instance = ozomapf.load_instance(name)
    result = ozomapf.solve(instance, semantics=semantics)
    assert result.plan is not None
    return compile_plan(instance, result.plan, semantics)


@pytest.mark.parametrize(("name", "semantics"), [("snake", "standard"), ("swap", "m2u"), ("ordering", "standard")])
def test_reflex_py_and_ozocode_give_the_same_run_in_the_twin(name: str, semantics: str) -> None:
    show = _show(name, semantics)
    oz = _core.reflex_program("ozocode", wait_for_flash=True)
    py = _core.reflex_program("py", wait_for_flash=True)
    outcomes = set()
    for seed in range(4):
        a = twin.simulate(show, program=oz, noise="default", seed=seed, trace=True)
        b = twin.simulate(show, program=py, noise="default", seed=seed, trace=True)
        assert a == b
        assert a.trace == b.trace and a.trace is not None
        outcomes.add(a.failure is None)
    assert True in outcomes, "at least one run of the four must succeed"


def test_a_changed_program_changes_the_run() -> None:
    show = _show("snake", "standard")
    py = _core.reflex_program("py", wait_for_flash=True)
    faster = py.replace("line_following_speed.write(37)", "line_following_speed.write(60)")
    assert faster != py
    a = twin.simulate(show, program=py, noise="off")
    b = twin.simulate(show, program=faster, noise="off")
    assert a.final_poses != b.final_poses or a.failure != b.failure


def test_the_cli_runs_a_py_program_and_names_the_line_of_its_error(tmp_path: Path) -> None:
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
    assert f"{broken}:{at + 1}:" in bad.stderr and "follow_lines" in bad.stderr
    assert "Traceback" not in bad.stderr


def test_a_syntax_error_and_a_missing_main_are_named() -> None:
    with pytest.raises(ProgramError, match=r"p\.py:2: SyntaxError"):
        EvoProgram("x = 1\ndef (:\n", "p.py")
    with pytest.raises(ProgramError, match="no main"):
        EvoProgram("x = 1\n", "p.py")


def test_an_experiment_runs_the_py_form_like_the_ozocode_form() -> None:
    plan = twin.build_plans([("ordering", ozomapf.load_instance("ordering"))], "standard")[0]
    noise = twin.resolve_noise("default")
    oz = _core.reflex_program("ozocode", wait_for_flash=True)
    py = _core.reflex_program("py", wait_for_flash=True)
    a = twin.run_experiment([plan], runs=6, seed=2, noise=noise, program_ozocode=oz, threads=1)
    b = twin.run_experiment([plan], runs=6, seed=2, noise=noise, program_ozocode=py, threads=1)
    assert a.plans[0].failures == b.plans[0].failures
    assert len(a.plans[0].failures) == 6
