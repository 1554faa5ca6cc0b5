"""``ozomapf solve --solver lacam``: the anytime solver through the command line, both semantics,
checked by the independent checker (mapfcheck), with its stats saying the plan is not proven
optimal; and its refusals."""

from __future__ import annotations

import json
from pathlib import Path

import mapfcheck
import pytest
from conftest import DATA, run_cli


@pytest.mark.parametrize("semantics", ["standard", "m2u"])
def test_lacam_plans_the_paper_maps_with_a_valid_plan_not_proven_optimal(tmp_path: Path, semantics: str) -> None:
    instance = DATA / "10x2_6a_snake.ozomap"
    out = tmp_path / "plan.json"
    r = run_cli("solve", instance, "--solver", "lacam", "--semantics", semantics, "--time-limit", "1", "-o", out)
    assert r.code == 0, r.err
    assert "not proven optimal" in r.err, r.err
    doc = json.loads(out.read_text())
    stats = doc["solver"]["stats"]
    assert stats["optimal"] is False
    costs = [soc for _, soc in stats["cost_over_time"]]
    assert costs and costs == sorted(costs, reverse=True), costs
    lacam = tmp_path / "plan.txt"
    assert run_cli("convert", out, "-o", lacam, "--to", "lacam").code == 0
    starts, goals, edges = mapfcheck.load_ozomap(str(instance))
    verdict = mapfcheck.check(starts, goals, edges, mapfcheck.load_plan(str(lacam)), semantics)
    assert verdict[0] == "ok", verdict
    # Not below the lower bound it states, and the plan's cost is the last one of its history.
    assert stats["lower_bound"] <= verdict[1] == costs[-1]


def test_lacam_refuses_the_cbs_only_options() -> None:
    r = run_cli("solve", "snake", "--solver", "lacam", "--suboptimality", "1.5")
    assert r.code == 2
    assert "--solver lacam" in r.err and "Traceback" not in r.err
