"""``ozomapf bench``: child processes with peak memory, solver options in the rows and the CSV,
and ``--compare pymapf`` (against a stand-in package with pymapf's interface, so that the test
needs no download; the real comparison is in the README)."""

from __future__ import annotations

import csv
import textwrap
from pathlib import Path
from typing import Any

import pytest
from conftest import DATA, run_cli

FAKE_PYMAPF = '''
"""A stand-in with pymapf 0.9's interface: every agent walks its Manhattan distance."""
import time


class GridMap:
    def __init__(self, rows):
        self.rows = [list(r) for r in rows]


class Agent:
    def __init__(self, name, start, goal):
        self.name, self.start, self.goal = name, start, goal


class MAPFProblem:
    def __init__(self, grid, agents):
        self.grid, self.agents = grid, agents


class Solution:
    def __init__(self, soc):
        self.sum_of_costs = soc


class ConflictBasedSearch:
    def __init__(self, heuristic="manhattan", max_expansions=10000, time_limit=None):
        self.time_limit = time_limit

    def solve(self, problem, observer=None):
        if len(problem.agents) > 4:
            time.sleep(self.time_limit + 0.05)
            return None
        return Solution(sum(abs(a.start[0] - a.goal[0]) + abs(a.start[1] - a.goal[1]) for a in problem.agents))
'''


@pytest.fixture
def fake_pymapf(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    pkg = tmp_path / "fake" / "pymapf"
    pkg.mkdir(parents=True)
    (pkg / "__init__.py").write_text(textwrap.dedent(FAKE_PYMAPF))
    monkeypatch.syspath_prepend(str(tmp_path / "fake"))
    monkeypatch.setenv("PYTHONPATH", str(tmp_path / "fake"))
    return pkg


def test_bench_rows_have_memory_and_the_solver(tmp_path: Path) -> None:
    out = tmp_path / "b.csv"
    r = run_cli(
        "bench", DATA / "empty-8-8.map", "--scen-dir", DATA, "--agents", "4,8", "--time-limit", 10,
        "--suboptimality", "1.5", "--csv", out, "--repeat-under", "0.02",
    )  # fmt: skip
    assert r.code == 0, r.err
    assert "2 of 2 solved" in r.out and "mem_mb" in r.out
    rows = list(csv.DictReader(out.open()))
    assert [row["solver"] for row in rows] == ["ozomapf-w1.5", "ozomapf-w1.5"]
    for row in rows:
        assert row["success"] == "True"
        # A child process with the Python interpreter: some MB, far below 2 GB.
        assert 5.0 < float(row["peak_rss_mb"]) < 2048.0
        assert int(row["lower_bound"]) <= int(row["soc"]) <= 1.5 * int(row["lower_bound"])


def test_bench_makespan_and_k_robust_m2u(tmp_path: Path) -> None:
    out = tmp_path / "b.csv"
    r = run_cli(
        "bench", DATA / "empty-8-8.map", "--scen-dir", DATA, "--agents", "3,6", "--time-limit", 10,
        "--semantics", "m2u", "--objective", "makespan", "--k-robust", "1", "--csv", out, "--repeat-under", "1e-9",
    )  # fmt: skip
    assert r.code == 0, r.err
    rows = list(csv.DictReader(out.open()))
    assert [row["solver"] for row in rows] == ["ozomapf-makespan-k1"] * 2
    assert all(row["success"] == "True" and int(row["makespan"]) <= int(row["soc"]) for row in rows)


def test_bench_compare_pymapf_side_by_side(tmp_path: Path, fake_pymapf: Path) -> None:
    out = tmp_path / "b.csv"
    r = run_cli(
        "bench", DATA / "empty-8-8.map", "--scen-dir", DATA, "--agents", "2,4,6,8,10", "--time-limit", "0.5",
        "--compare", "pymapf", "--csv", out, "--repeat-under", "0.2",
    )  # fmt: skip
    assert r.code == 0, r.err
    rows = list(csv.DictReader(out.open()))
    ours = [(row["agents"], row["success"]) for row in rows if row["solver"] == "ozomapf"]
    theirs = [(row["agents"], row["success"]) for row in rows if row["solver"] == "pymapf"]
    assert ours == [(k, "True") for k in ["2", "4", "6", "8", "10"]]
    # The stand-in fails from 5 agents on; after two failures it is not run any more.
    assert theirs == [("2", "True"), ("4", "True"), ("6", "False"), ("8", "False")]
    # Quick solves are warmed up, then timed up to 11 times (the median is reported), failures
    # once (how many fit in the time is the machine's business; median_time's own test counts).
    quick = [int(row["runs"]) for row in rows if row["success"] == "True"]
    assert all(1 <= n <= 11 for n in quick) and max(quick) > 1, quick
    assert {row["runs"] for row in rows if row["success"] == "False"} == {"1"}
    assert "pymapf: 2 of 4 solved" in r.out
    assert "both solved 2: pymapf/ozomapf time ratio" in r.out


def test_bench_compare_needs_standard_soc(fake_pymapf: Path) -> None:
    r = run_cli("bench", DATA / "empty-8-8.map", "--scen-dir", DATA, "--compare", "pymapf", "--semantics", "m2u")
    assert r.code == 2 and "standard semantics" in r.err


def test_median_time_warms_up_and_repeats_only_quick_solves() -> None:
    from ozomapf.cli import bench

    now = [0.0]  # a wall clock that advances by each solve's time plus 0.01 s of overhead
    calls: list[float] = []

    def solving(times: list[float]) -> Any:
        it = iter(times)

        def solve() -> float:
            t = next(it)
            now[0] += t + 0.01
            calls.append(t)
            return t

        return solve

    def clock() -> float:
        return now[0]

    # Warm-up for 0.5 s of wall time: 0.2 0.2 0.2 (0.63 s); timed while under 1 s: 0.3 0.1 0.5
    # (0.93 s), 0.05 (0.99 s), 0.02 (1.02 s): the median of five.
    got = bench.median_time(0.2, solving([0.2, 0.2, 0.2, 0.3, 0.1, 0.5, 0.05, 0.02, 9.0]), 1.0, clock)
    assert got == (0.1, 5) and len(calls) == 8
    # Quick solves: timed REPEATS times at most.
    assert bench.median_time(1e-4, solving([1e-4] * 100), 1.0, clock) == (1e-4, bench.REPEATS)
    calls.clear()
    # A slow first solve is the answer, with no more solves.
    assert bench.median_time(2.5, solving([]), 1.0, clock) == (2.5, 1) and not calls
