"""The solver options through the binding and ``ozomapf solve``: bounded suboptimality,
makespan, K-robustness and the CBS variants, each plan checked by the validator and the costs
against independent oracles: the brute force, the proven optima of tests/optimal_costs.py and, for
K-robustness, the SAT encoding of tests/oracle_sat.py."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from conftest import DATA, run_cli
from optimal_costs import optimal_soc
from oracle_sat import checked_optimum

import ozomapf
from ozomapf import _core

PAPER_MAPS = ["10x2_6a_snake", "5x5_4a_rotation", "8x3_6a_swap", "5x3_3a_ordering", "3x3_2a"]


@pytest.mark.parametrize("semantics", ["standard", "m2u"])
@pytest.mark.parametrize("name", ["3x3_2a", "5x3_3a_ordering", "5x5_4a_rotation"])
def test_variants_match_brute_force(name: str, semantics: str) -> None:
    inst = ozomapf.load_instance(DATA / f"{name}.ozomap")
    best = _core.optimal_cost_brute_force(inst, semantics, 2_000_000)
    assert isinstance(best, int)
    for heuristic, targets in [("cg", True), ("wdg", True), ("zero", False)]:
        r = _core.solve(inst, semantics, None, 0, heuristic=heuristic, targets=targets)
        assert r.solved and r.cost == best and r.lower_bound == best, (heuristic, targets)
        assert r.plan is not None and ozomapf.validate(inst, r.plan, semantics=semantics).soc == best
    sub = _core.solve(inst, semantics, None, 0, suboptimality=1.5)
    assert sub.solved and sub.plan is not None and sub.cost is not None
    assert sub.lower_bound <= best <= sub.cost <= 1.5 * sub.lower_bound
    assert ozomapf.validate(inst, sub.plan, semantics=semantics).ok


@pytest.mark.parametrize("semantics", ["standard", "m2u"])
def test_makespan_and_k_robust(semantics: str) -> None:
    inst = ozomapf.load_instance(DATA / "10x2_6a_snake.ozomap")
    soc = _core.solve(inst, semantics, None)
    ms = _core.solve(inst, semantics, None, objective="makespan")
    assert soc.plan is not None and ms.plan is not None and ms.cost is not None
    v_soc = ozomapf.validate(inst, soc.plan, semantics=semantics)
    v_ms = ozomapf.validate(inst, ms.plan, semantics=semantics)
    assert v_ms.ok and v_ms.makespan == ms.cost <= v_soc.makespan
    assert ms.plan.objective == "makespan"
    robust = _core.solve(inst, semantics, None, k_robust=1)
    assert robust.plan is not None and robust.cost is not None and soc.cost is not None
    assert ozomapf.validate(inst, robust.plan, semantics=semantics, k_robust=1).soc == robust.cost
    assert robust.cost == checked_optimum(str(DATA / "10x2_6a_snake.ozomap"), semantics, k_robust=1)


def test_bad_options_are_value_errors() -> None:
    inst = ozomapf.load_instance(DATA / "3x3_2a.ozomap")
    for kwargs in [{"suboptimality": 0.5}, {"objective": "fastest"}, {"heuristic": "magic"}]:
        with pytest.raises(ValueError):
            _core.solve(inst, "standard", None, 0, **kwargs)  # type: ignore[arg-type]


@pytest.mark.parametrize("name", PAPER_MAPS)
def test_cli_solve_options(tmp_path: Path, name: str) -> None:
    instance = DATA / f"{name}.ozomap"
    inst = ozomapf.load_instance(instance)
    plain = run_cli("solve", instance, "-o", tmp_path / "plain.json")
    assert plain.code == 0, plain.err
    base = ozomapf.validate(inst, ozomapf.read_plan(tmp_path / "plain.json", inst).plan)
    assert base.soc == optimal_soc(f"{name}.ozomap", "standard")
    sub = run_cli("solve", instance, "--suboptimality", "1.2", "-o", tmp_path / "sub.json")
    assert sub.code == 0 and "lower bound" in sub.err and "eecbs" in sub.err, sub.err
    v = ozomapf.validate(inst, ozomapf.read_plan(tmp_path / "sub.json", inst).plan)
    assert v.ok and base.soc <= v.soc <= 1.2 * base.soc
    ms = run_cli("solve", instance, "--objective", "makespan", "-o", tmp_path / "ms.json")
    assert ms.code == 0, ms.err
    doc = json.loads((tmp_path / "ms.json").read_text())
    assert doc["objective"] == "makespan"
    v = ozomapf.validate(inst, ozomapf.read_plan(tmp_path / "ms.json", inst).plan)
    assert v.ok and v.makespan <= base.makespan
    # Every map has a 1-robust plan (the SAT oracle finds the optimum); CBS finds one of that cost
    # in well under a second (the time limit is not what the test is about).
    rob = run_cli(
        "solve", instance, "--k-robust", "1", "--solver", "icbs", "--time-limit", "300", "-o", tmp_path / "k.json"
    )
    assert rob.code == 0, rob.err
    v = ozomapf.validate(inst, ozomapf.read_plan(tmp_path / "k.json", inst).plan, k_robust=1)
    assert v.ok and v.soc == checked_optimum(str(instance), "standard", k_robust=1)


def test_cli_solve_option_errors() -> None:
    instance = DATA / "3x3_2a.ozomap"
    assert run_cli("solve", instance, "--suboptimality", "0.9").code == 2
    assert run_cli("solve", instance, "--objective", "x").code == 2
    assert run_cli("solve", instance, "--k-robust", "-1").code == 2
    both = run_cli("solve", instance, "--rotations", "--k-robust", "1")
    assert both.code == 2 and "--rotations takes none of" in both.err


@pytest.mark.parametrize("semantics", ["standard", "m2u"])
def test_the_python_api_takes_the_solver_options(semantics: str) -> None:
    inst = ozomapf.load_instance(DATA / "5x3_3a_ordering.ozomap")
    best = _core.optimal_cost_brute_force(inst, semantics, 2_000_000)
    assert isinstance(best, int)
    opt = ozomapf.solve(inst, semantics, None)
    sub = ozomapf.solve(inst, semantics, None, suboptimality=2.0)
    ms = ozomapf.solve(inst, semantics, None, objective="makespan")
    robust = ozomapf.solve(inst, semantics, None, k_robust=1)
    for r in (opt, sub, ms, robust):
        assert r.plan is not None
        assert ozomapf.validate(inst, r.plan, semantics=semantics).ok
    assert opt.cost == best
    assert sub.cost is not None and best <= sub.cost <= 2.0 * sub.stats["lower_bound"]
    assert (
        ozomapf.validate(inst, ms.plan, semantics=semantics).makespan
        <= ozomapf.validate(inst, opt.plan, semantics=semantics).makespan
    )
    assert ozomapf.validate(inst, robust.plan, semantics=semantics, k_robust=1).soc == robust.cost
    assert robust.cost == checked_optimum(str(DATA / "5x3_3a_ordering.ozomap"), semantics, k_robust=1)


def test_solver_calls_reuse_one_worker_thread_unless_it_is_busy() -> None:
    import threading

    from ozomapf import _SolveWorker

    first = _SolveWorker.run(threading.get_ident)
    assert _SolveWorker.run(threading.get_ident) == first != threading.get_ident()
    # A call that is still running (its caller gave up waiting, as on Ctrl-C) keeps its worker:
    # a call meanwhile runs on another one instead of queueing behind it.
    release, started = threading.Event(), threading.Event()

    def stuck() -> int:
        started.set()
        release.wait(10)
        return threading.get_ident()

    caller = threading.Thread(target=lambda: _SolveWorker.run(stuck), daemon=True)
    caller.start()
    assert started.wait(10)
    other = _SolveWorker.run(threading.get_ident)
    assert other != first
    release.set()
    caller.join(10)
    # Of the two workers the one that ended first stays idle; the other stops when its call ends
    # (no thread is left behind per burst of concurrent calls).
    assert _SolveWorker._idle is not None and _SolveWorker._idle.thread.ident == other
    for t in [t for t in threading.enumerate() if t.ident == first]:  # if it has not ended yet
        t.join(10)
        assert not t.is_alive()
    assert sum(t.name == "ozomapf-solve" for t in threading.enumerate()) == 1
    # Errors in the call reach the caller.
    with pytest.raises(ZeroDivisionError):
        _SolveWorker.run(lambda: 1 // 0)
