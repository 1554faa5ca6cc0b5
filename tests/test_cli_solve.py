"""``ozomapf solve``: plans for the paper's maps and MovingAI maps, formats, outputs, failures."""

from __future__ import annotations

import json
import os
import stat
import threading
from pathlib import Path

import mapfcheck
import pytest
from conftest import DATA, run_cli
from optimal_costs import optimal_soc

import ozomapf

PAPER_MAPS = ["10x2_6a_snake", "5x5_4a_rotation", "8x3_6a_swap", "5x3_3a_ordering"]


def independent_check(instance: Path, plan: Path, semantics: str, scen: Path | None = None, k: int = 0):
    """mapfcheck's verdict: ('ok', soc, makespan) or a reason string."""
    if instance.suffix == ".map":
        assert scen is not None
        starts, goals, edges = mapfcheck.load_movingai(str(instance), str(scen), k)
    else:
        starts, goals, edges = mapfcheck.load_ozomap(str(instance))
    return mapfcheck.check(starts, goals, edges, mapfcheck.load_plan(str(plan)), semantics)


@pytest.mark.parametrize("semantics", ["standard", "m2u"])
@pytest.mark.parametrize("name", PAPER_MAPS)
def test_paper_maps_solve_and_pass_both_checkers(tmp_path: Path, name: str, semantics: str) -> None:
    instance = DATA / f"{name}.ozomap"
    plan = tmp_path / "plan.txt"
    r = run_cli("solve", instance, "--semantics", semantics, "--format", "lacam", "-o", plan)
    assert r.code == 0, r.err
    assert r.out == ""
    assert f"({semantics})" in r.err and "sum-of-costs" in r.err and "nodes" in r.err
    inst = ozomapf.load_instance(instance)
    verdict = ozomapf.validate(inst, ozomapf.read_plan(plan, inst).plan, semantics=semantics)
    assert verdict.ok, verdict.violation
    independent = independent_check(instance, plan, semantics)
    assert independent == ("ok", verdict.soc, verdict.makespan)
    assert verdict.soc == optimal_soc(f"{name}.ozomap", semantics)
    # The validator's and the CLI's word agree.
    v = run_cli("validate", instance, plan, "--semantics", semantics)
    assert v.code == 0 and v.out.startswith(f"ok: sum-of-costs {verdict.soc}, makespan {verdict.makespan}")


@pytest.mark.parametrize("semantics", ["standard", "m2u"])
@pytest.mark.parametrize("name", ["ordering", "rotation", "3x3_2a", "2x2_1a"])
def test_solver_is_optimal_on_small_maps(name: str, semantics: str) -> None:
    inst = ozomapf.load_instance(name)
    result = ozomapf.solve(inst, semantics=semantics)
    assert result.plan is not None and result.no_plan is None
    optimum = ozomapf._core.optimal_cost_brute_force(inst, semantics, 2_000_000)
    assert isinstance(optimum, int)
    assert ozomapf.validate(inst, result.plan, semantics=semantics).soc == optimum == result.cost


def test_m2u_costs_at_least_standard() -> None:
    for name in ["snake", "swap", "ordering"]:
        inst = ozomapf.load_instance(name)
        std, m2u = ozomapf.solve(inst, "standard"), ozomapf.solve(inst, "m2u")
        assert std.cost is not None and m2u.cost is not None and m2u.cost >= std.cost


def test_movingai_empty_8_8_even_1_k8_is_optimal(tmp_path: Path) -> None:
    plan = tmp_path / "m.txt"
    m, scen = DATA / "empty-8-8.map", DATA / "empty-8-8-even-1.scen"
    r = run_cli("solve", m, "--scen", scen, "--agents", 8, "--format", "lacam", "-o", plan)
    assert r.code == 0, r.err
    best = optimal_soc("empty-8-8.map", "standard", 8)
    assert f"8 agents, sum-of-costs {best}," in r.err
    assert independent_check(m, plan, "standard", scen, 8)[:2] == ("ok", best)


def test_plan_goes_to_stdout_as_json_by_default() -> None:
    r = run_cli("solve", "snake")
    assert r.code == 0
    doc = json.loads(r.out)
    assert doc["schema"].startswith("ozomapf.plan/") and doc["semantics"] == "standard"
    assert doc["instance"]["title"] == "snake"
    assert f"sum-of-costs {optimal_soc('snake', 'standard')}" in r.err


@pytest.mark.parametrize("fmt", ["json", "lacam", "cbsh", "boox"])
def test_every_plan_format_is_written_and_reads_back(tmp_path: Path, fmt: str) -> None:
    out = tmp_path / f"plan.{fmt}"
    r = run_cli("solve", "swap", "--format", fmt, "-o", out)
    assert r.code == 0, r.err
    assert ozomapf._core.detect_plan_format(out.read_text()) == fmt
    v = run_cli("validate", "swap", out)
    assert v.code == 0 and f"sum-of-costs {optimal_soc('swap', 'standard')}" in v.out, v.out + v.err


def test_seed_and_time_limit_options_are_accepted() -> None:
    r = run_cli("solve", "ordering", "--seed", 7, "--time-limit", 30, "--format", "lacam")
    assert r.code == 0 and r.out.startswith("agents=3")


def test_infeasible_writes_nothing_and_names_the_agent(tmp_path: Path) -> None:
    walled = ozomapf.Instance(3, 2, [("robo", (0, 0), (2, 0))], walls=[((0, 0), (1, 0)), ((0, 0), (0, 1))])
    inst = tmp_path / "walled.toml"
    inst.write_text(ozomapf.write_instance(walled, "native"))
    out = tmp_path / "plan.json"
    r = run_cli("solve", inst, "-o", out)
    assert r.code == 1
    assert "no plan found" in r.err and "'robo'" in r.err and "cannot reach" in r.err
    assert not out.exists()
    assert list(tmp_path.iterdir()) == [inst]  # no temporary file left behind either


def test_time_limit_keeps_an_existing_output_and_reports_the_lower_bound(tmp_path: Path) -> None:
    out = tmp_path / "plan.json"
    out.write_text("precious")
    r = run_cli("solve", "swap", "--semantics", "m2u", "--time-limit", "0.000001", "-o", out)
    assert r.code == 1
    assert "no plan within 1e-06 s" in r.err and "at least" in r.err
    assert out.read_text() == "precious"


def test_output_into_a_named_pipe_is_written_not_replaced(tmp_path: Path) -> None:
    # Like -o /dev/null: a file that is not a regular file is written into, never renamed over.
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    got: list[str] = []
    reader = threading.Thread(target=lambda: got.append(fifo.read_text()))
    reader.start()
    r = run_cli("solve", "ordering", "--format", "lacam", "-o", fifo)
    reader.join(10)
    assert r.code == 0
    assert stat.S_ISFIFO(fifo.stat().st_mode)
    assert got and got[0].startswith("agents=3")


def test_output_into_a_missing_folder_is_an_input_error(tmp_path: Path) -> None:
    r = run_cli("solve", "ordering", "-o", tmp_path / "nope" / "plan.json")
    assert r.code == 2 and "does not exist" in r.err


def test_api_solve_result() -> None:
    inst = ozomapf.load_instance("ordering")
    res = ozomapf.solve(inst, semantics="m2u")
    best = optimal_soc("ordering", "m2u")
    assert res.solved and res.semantics == "m2u" and res.cost == best
    assert res.plan is not None and ozomapf.validate(inst, res.plan, semantics="m2u").soc == best
    assert res.stats["expanded"] >= 1 and res.lower_bound <= best
    timed_out = ozomapf.solve(ozomapf.load_instance("swap"), semantics="m2u", time_limit=1e-6)
    assert not timed_out.solved and timed_out.no_plan is not None
    assert timed_out.no_plan.kind == "time_limit" and timed_out.no_plan.lower_bound > 0
    with pytest.raises(ValueError, match="semantics"):
        ozomapf.solve(inst, semantics="rotation")
