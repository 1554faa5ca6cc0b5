"""``ozomapf validate``: verdicts, semantics resolution, notes, violations, unreadable plans."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from conftest import DATA, run_cli
from optimal_costs import optimal_soc

import ozomapf

# A 4x2 map with the tile (3,1) blocked: a1 goes (0,0)->(2,0), a2 goes (1,1)->(0,1).
TINY = ozomapf.Instance(4, 2, [("a1", (0, 0), (2, 0)), ("a2", (1, 1), (0, 1))], blocked=[(3, 1)], title="tiny")


@pytest.fixture
def tiny(tmp_path: Path) -> Path:
    p = tmp_path / "tiny.toml"
    p.write_text(ozomapf.write_instance(TINY, "native"))
    return p


def lacam(tmp_path: Path, *steps: str) -> Path:
    p = tmp_path / "plan.txt"
    p.write_text("".join(f"{t}:{s}\n" for t, s in enumerate(steps)))
    return p


def test_valid_plan(tiny: Path, tmp_path: Path) -> None:
    plan = lacam(tmp_path, "(0,0),(1,1),", "(1,0),(0,1),", "(2,0),(0,1),")
    r = run_cli("validate", tiny, plan)
    assert (r.code, r.out) == (0, "ok: sum-of-costs 3, makespan 2 (standard)\n")  # hand-made plan
    assert r.err == ""


def test_plan_option_and_json_output(tiny: Path, tmp_path: Path) -> None:
    plan = lacam(tmp_path, "(0,0),(1,1),", "(1,0),(0,1),", "(2,0),(0,1),")
    r = run_cli("validate", tiny, "--plan", plan, "--json")
    assert r.code == 0
    doc = json.loads(r.out)
    assert doc["ok"] is True and doc["sum_of_costs"] == 3 and doc["makespan"] == 2  # hand-made plan
    assert doc["costs"] == [2, 1]
    assert doc["plan_format"] == "lacam" and doc["semantics"] == "standard"
    both = run_cli("validate", tiny, plan, "--plan", plan)
    assert both.code == 2 and "not both" in both.err


@pytest.mark.parametrize(
    ("steps", "kind", "words"),
    [
        (["(0,0),(1,1),", "(2,0),(0,1),"], "jump", "jumps from (0,0) to (2,0)"),
        (["(0,0),(1,1),", "(-1,0),(0,1),", "(0,0),(0,1),", "(1,0),(0,1),", "(2,0),(0,1),"], "off_map", "leaves"),
        (["(0,0),(1,1),", "(1,0),(1,0),", "(2,0),(0,0),", "(2,0),(0,1),"], "vertex_conflict", "both at (1,0) at t=1"),
        (["(0,0),(1,1),", "(1,0),(1,1),", "(1,1),(1,0),", "(2,1),(0,0),", "(2,0),(0,1),"], "swap_conflict", "swap"),
        (["(0,0),(1,1),", "(1,0),(0,1),", "(2,0),(0,1),", "(3,0),(0,1),", "(3,1),(0,1),"], "blocked_tile", "blocked"),
        (["(1,0),(1,1),", "(2,0),(0,1),"], "wrong_start", "not at its start"),
        (["(0,0),(1,1),", "(1,0),(0,1),"], "wrong_goal", "not at its goal"),
        (["(0,0),", "(1,0),", "(2,0),"], "agent_count", "the plan has 1 agents, the instance 2"),
    ],
)
def test_invalid_plans_exit_1_with_the_violation(tiny: Path, tmp_path: Path, steps, kind, words) -> None:
    r = run_cli("validate", tiny, lacam(tmp_path, *steps))
    assert r.code == 1, r.out + r.err
    assert r.out.startswith("not valid (standard): ") and f"[{kind}]" in r.out and words in r.out
    j = run_cli("validate", tiny, lacam(tmp_path, *steps), "--json")
    assert j.code == 1 and json.loads(j.out)["violation"]["kind"] == kind


def test_unknown_agent_in_a_json_plan(tiny: Path, tmp_path: Path) -> None:
    out = tmp_path / "p.json"
    assert run_cli("solve", tiny, "-o", out).code == 0
    doc = json.loads(out.read_text())
    doc["agents"][1]["name"] = "zz"
    out.write_text(json.dumps(doc))
    r = run_cli("validate", tiny, out)
    assert r.code == 1 and "agent 'zz', which the instance does not have" in r.out and "[unknown_agent]" in r.out


def test_json_plan_embeds_its_instance(tmp_path: Path) -> None:
    out = tmp_path / "snake.json"
    assert run_cli("solve", "snake", "--semantics", "m2u", "-o", out).code == 0
    r = run_cli("validate", out)
    assert r.code == 0 and r.out.startswith(f"ok: sum-of-costs {optimal_soc('snake', 'm2u')}, makespan ")
    assert r.out.rstrip().endswith("(m2u)")
    other = run_cli("validate", "swap", out)
    assert other.code == 1 and "differs from swap" in other.err


def test_explicit_semantics_wins_with_a_warning(tmp_path: Path) -> None:
    out = tmp_path / "snake.json"
    assert run_cli("solve", "snake", "-o", out).code == 0  # standard: agents follow each other
    r = run_cli("validate", out, "--semantics", "m2u")
    assert r.code == 1
    assert "states semantics standard; checking it as m2u" in r.err
    assert "[enter_occupied]" in r.out and r.out.startswith("not valid (m2u)")
    same = run_cli("validate", out, "--semantics", "standard")
    assert same.code == 0 and same.err == ""


def test_foreign_plan_without_semantics_is_judged_standard(tmp_path: Path) -> None:
    plan = tmp_path / "snake.cbsh"
    assert run_cli("solve", "snake", "--format", "cbsh", "-o", plan).code == 0
    r = run_cli("validate", "snake", plan)
    assert r.code == 0 and "(standard)" in r.out and r.err == ""
    m2u = run_cli("validate", "snake", plan, "--semantics", "m2u")
    assert m2u.code == 1 and m2u.err == ""  # nothing stated, so nothing to warn about


def test_stated_cost_that_differs_gives_a_note(tmp_path: Path) -> None:
    plan = tmp_path / "plan.txt"
    assert run_cli("solve", "snake", "--format", "lacam", "-o", plan).code == 0
    best, stated = optimal_soc("snake", "standard"), optimal_soc("snake", "standard") - 4
    plan.write_text(plan.read_text().replace(f"soc={best}", f"soc={stated}"))
    r = run_cli("validate", "snake", plan)
    assert r.code == 0
    assert f"ok: sum-of-costs {best}" in r.out
    note = f"note: the plan states sum-of-costs {stated}; the validator finds {best} (the validator's word stands)"
    assert note in r.out


def test_k_robust(tmp_path: Path) -> None:
    plan = tmp_path / "plan.txt"
    assert run_cli("solve", "snake", "--format", "lacam", "-o", plan).code == 0
    assert run_cli("validate", "snake", plan, "--k-robust", "0").code == 0
    r = run_cli("validate", "snake", plan, "--k-robust", "1")
    assert r.code == 1 and "[k_robust_conflict]" in r.out
    assert run_cli("validate", "snake", plan, "--k-robust", "-1").code == 2


@pytest.mark.parametrize(
    ("content", "words"),
    [
        ("", "cannot tell the plan format"),
        ("hello world\n", "cannot tell the plan format"),
        ('{"schema": "ozomapf.plan/1", "agents": [', "EOF while parsing"),
        ("0:(0,0),(1,1),\n1:(1,0),(0,\n", ":2:"),
    ],
)
def test_unreadable_plans_exit_2_naming_the_file(tiny: Path, tmp_path: Path, content: str, words: str) -> None:
    plan = tmp_path / "bad-plan.txt"
    plan.write_text(content)
    r = run_cli("validate", tiny, plan)
    assert r.code == 2, r.out + r.err
    assert r.err.startswith(f"ozomapf: error: {plan}") and words in r.err
    assert r.out == ""


def test_missing_or_binary_plan_files(tiny: Path, tmp_path: Path) -> None:
    r = run_cli("validate", tiny, tmp_path / "nope.txt")
    assert r.code == 2 and "nope.txt" in r.err and "No such file" in r.err
    binary = tmp_path / "plan.bin"
    binary.write_bytes(b"\xff\xfe\x00garbage")
    b = run_cli("validate", tiny, binary)
    assert b.code == 2 and "plan.bin: not a text file" in b.err


def test_foreign_plan_alone_needs_its_instance(tmp_path: Path) -> None:
    plan = lacam(tmp_path, "(0,0),(1,1),")
    r = run_cli("validate", plan)
    assert r.code == 2 and str(plan) in r.err and "instance" in r.err


def test_paper_map_plans_from_files(tmp_path: Path) -> None:
    plan = tmp_path / "swap.txt"
    assert run_cli("solve", DATA / "8x3_6a_swap.ozomap", "--format", "boox", "-o", plan).code == 0
    r = run_cli("validate", DATA / "8x3_6a_swap.ozomap", plan)
    assert r.code == 0 and f"sum-of-costs {optimal_soc('swap', 'standard')}" in r.out


def test_same_instance_under_another_title_is_no_warning(tmp_path: Path) -> None:
    out = tmp_path / "snake.json"
    assert run_cli("solve", "snake", "-o", out).code == 0
    r = run_cli("validate", DATA / "10x2_6a_snake.ozomap", out)
    assert r.code == 0 and r.err == ""
