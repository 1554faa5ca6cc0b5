"""``ozomapf solve --rotations [--start-heading ...]`` and ``ozomapf program primitives``."""

from __future__ import annotations

import itertools
import json
import subprocess
import sys
from pathlib import Path

import pytest
from optimal_costs import optimal_soc

import ozomapf
from ozomapf import _core
from ozomapf.cli.program import solve_with_rotations, validate_with_rotations


def cli(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "ozomapf.cli", *args], capture_output=True, text=True)


@pytest.mark.parametrize("semantics", ["standard", "m2u"])
def test_solve_with_rotations_writes_schema_2_with_headings(tmp_path: Path, semantics: str) -> None:
    out = tmp_path / "plan.json"
    r = cli("solve", "ordering", "--rotations", "--semantics", semantics, "-o", str(out))
    assert r.returncode == 0, r.stderr
    doc = json.loads(out.read_text())
    assert doc["schema"] == "ozomapf.plan/2"
    assert doc["solver"]["name"] == "cbs-rotations"
    for agent in doc["agents"]:
        assert len(agent["headings"]) == len(agent["path"])
        assert set(agent["headings"]) <= {"right", "down", "left", "up"}
    pf = ozomapf.read_plan(out)
    assert pf.instance is not None
    check = validate_with_rotations(pf.instance, pf.plan, semantics)
    assert check.ok, check.violation
    assert check.soc == doc["cost"]
    # ozomapf.validate takes the heading-aware path for a plan with headings: the same costs.
    plain = ozomapf.validate(pf.instance, pf.plan, semantics)
    assert plain.rotations and plain.soc == doc["cost"]


def test_start_heading_and_the_visualizer_form(tmp_path: Path) -> None:
    out = tmp_path / "plan.txt"
    r = cli("solve", "3x3_2a", "--rotations", "--start-heading", "up", "--format", "lacam", "-o", str(out))
    assert r.returncode == 0, r.stderr
    steps = [line for line in out.read_text().splitlines() if ":(" in line]
    assert steps[0].count("Y_MINUS") == 2, steps[0]  # both agents start facing up (-y)
    instance = ozomapf.load_instance("3x3_2a")
    plan = ozomapf.read_plan(out, instance).plan
    assert _core.plan_headings(plan) is not None
    assert validate_with_rotations(instance, plan, "standard", "up").ok
    assert not validate_with_rotations(instance, plan, "standard", "down").ok
    free = solve_with_rotations(instance, "standard")
    fixed = solve_with_rotations(instance, "standard", "up")
    assert free.plan is not None and fixed.plan is not None
    assert validate_with_rotations(instance, free.plan, "standard").soc == free.cost
    assert validate_with_rotations(instance, fixed.plan, "standard", "up").soc == fixed.cost
    assert free.cost is not None and fixed.cost is not None and free.cost <= fixed.cost
    r = cli("solve", "3x3_2a", "--start-heading", "up")
    assert r.returncode == 2 and "--rotations" in r.stderr
    r = cli("solve", "3x3_2a", "--rotations", "--start-heading", "sideways")
    assert r.returncode != 0 and "sideways" in r.stderr


def test_a_plan_without_headings_is_not_a_rotation_plan() -> None:
    instance = ozomapf.load_instance("3x3_2a")
    plain = ozomapf.solve(instance).plan
    assert plain is not None
    check = validate_with_rotations(instance, plain, "standard")
    assert not check.ok and check.violation is not None
    assert check.violation.kind == "missing_headings"


def test_program_primitives_writes_one_file_per_robot(tmp_path: Path) -> None:
    out = tmp_path / "progs"
    r = cli("program", "primitives", "ordering", "--semantics", "m2u", "-o", str(out))
    assert r.returncode == 0, r.stderr
    instance = ozomapf.load_instance("ordering")
    files = sorted(p.name for p in out.iterdir())
    assert files == sorted(f"{a.name}.ozocode" for a in instance.agents)
    for a in instance.agents:
        text = (out / f"{a.name}.ozocode").read_text()
        assert text.startswith('<xml xmlns="http://www.w3.org/1999/xhtml">')
        assert f"{a.name}: start at ({a.start[0]},{a.start[1]}) facing" in r.stderr
        # Replays in the interpreter to its end.
        trace = _core.interpret_program(text, ["red"], 100, 1000)
        assert trace[-1][0] == "finished"
    # From the plan file instead of the instance; Python form; a countdown start.
    plan = tmp_path / "plan.json"
    assert cli("solve", "ordering", "--rotations", "--semantics", "m2u", "-o", str(plan)).returncode == 0
    timing = tmp_path / "t.toml"
    timing.write_text('start = "countdown"\ncountdown_s = 5\n')
    out2 = tmp_path / "py"
    r = cli("program", "primitives", str(plan), "--timing", str(timing), "--format", "py", "-o", str(out2))
    assert r.returncode == 0, r.stderr
    text = (out2 / f"{instance.agents[0].name}.py").read_text()
    assert "await asyncio.sleep(5)" in text
    compile(text, "a.py", "exec")


def turns(plan: ozomapf.Plan) -> int:
    """How many times the plan's paths change direction (waits aside)."""
    count = 0
    for path in plan.paths:
        dirs = [(b[0] - a[0], b[1] - a[1]) for a, b in itertools.pairwise(path) if a != b]
        count += sum(x != y for x, y in itertools.pairwise(dirs))
    return count


def test_program_primitives_refuses_a_plan_without_rotations(tmp_path: Path) -> None:
    # A robot from one corner of a 2x2 square to the other turns once on every shortest path.
    corner = tmp_path / "corner.toml"
    corner.write_text(ozomapf.write_instance(ozomapf.Instance(2, 2, [("a", (0, 0), (1, 1))]), "native"))
    plan = tmp_path / "turning.json"
    assert cli("solve", str(corner), "-o", str(plan)).returncode == 0
    pf = ozomapf.read_plan(plan)
    assert pf.instance is not None and ozomapf.validate(pf.instance, pf.plan).soc == 2 and turns(pf.plan) == 1
    r = cli("program", "primitives", str(plan), "-o", str(tmp_path / "p"))
    assert r.returncode == 2 and "--rotations" in r.stderr, r.stderr
    # On 3x3_2a (a plus sign) both robots cross the centre straight: any turn would take a detour
    # of two steps more than the optimum. A plan without turns needs no headings.
    straight = tmp_path / "straight.json"
    assert cli("solve", "3x3_2a", "-o", str(straight)).returncode == 0
    pf = ozomapf.read_plan(straight)
    assert pf.instance is not None and turns(pf.plan) == 0
    assert ozomapf.validate(pf.instance, pf.plan).soc == optimal_soc("3x3_2a.ozomap", "standard")
    r = cli("program", "primitives", str(straight), "-o", str(tmp_path / "p"))
    assert r.returncode == 0, r.stderr
    bad = tmp_path / "bad.toml"
    bad.write_text("tile_mm = -3\n")
    r = cli("program", "primitives", "ordering", "--timing", str(bad), "-o", str(tmp_path / "q"))
    assert r.returncode == 2 and "tile_mm" in r.stderr


def test_program_reflex_forms(tmp_path: Path) -> None:
    r = cli("program", "reflex", "-o", str(tmp_path / "x.txt"))
    assert r.returncode == 2 and ".ozocode or .py" in r.stderr
    r = cli("program", "reflex", "--preset", "nope", "-o", str(tmp_path / "x.py"))
    assert r.returncode == 2 and "preset" in r.stderr
    profile = tmp_path / "p.toml"
    profile.write_text("[robot]\nspeed_red_mm_s = 40.0\n")
    r = cli("program", "reflex", "--profile", str(profile), "-o", str(tmp_path / "r.py"))
    assert r.returncode == 0, r.stderr
    assert "line_following_speed.write(40)" in (tmp_path / "r.py").read_text()
    r = cli("program", "reflex", "--wait-for-flash", "-o", str(tmp_path / "r.ozocode"))
    assert r.returncode == 0, r.stderr
    assert "controls_whileUntil" in (tmp_path / "r.ozocode").read_text()


@pytest.mark.parametrize("semantics", ["standard", "m2u"])
def test_program_primitives_for_the_paper_maps(tmp_path: Path, semantics: str) -> None:
    """The paper's experiment maps all get their per-robot programs (the rotation-aware solver
    runs the one ICBS: snake and swap solve in seconds, not beyond 10 s as before), and each
    program's moves, replayed in the interpreter, are its robot's plan: one line following per
    move, one rotation per turn."""
    for name in ["snake", "swap", "rotation", "ordering"]:
        out = tmp_path / f"{name}-{semantics}"
        r = cli("program", "primitives", name, "--semantics", semantics, "--time-limit", "60", "-o", str(out))
        assert r.returncode == 0, (name, r.stderr)
        instance = ozomapf.load_instance(name)
        plan = solve_with_rotations(instance, semantics).plan
        assert plan is not None and validate_with_rotations(instance, plan, semantics).ok
        headings = _core.plan_headings(plan)
        assert headings is not None
        for path, heads, agent in zip(plan.paths, headings, plan.names, strict=True):
            trace = _core.interpret_program((out / f"{agent}.ozocode").read_text(), ["red"], 1000, 5000)
            moves = sum(1 for a, b in itertools.pairwise(path) if a != b)
            turns = sum(1 for a, b in itertools.pairwise(heads) if a != b)
            assert sum(1 for k, _, _ in trace if k == "follow_line") == moves, (name, agent)
            assert sum(1 for k, _, _ in trace if k == "rotate") == turns, (name, agent)
