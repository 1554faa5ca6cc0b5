"""``ozomapf bench``: child processes with peak memory, solver options in the rows and the CSV,
and ``--compare pymapf`` against the real pymapf 0.9.0 (the ``bench`` extra)."""

from __future__ import annotations

import csv
from pathlib import Path
from typing import Any

from conftest import DATA, run_cli
from optimal_costs import optimal_soc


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


def test_bench_compare_pymapf_side_by_side(tmp_path: Path) -> None:
    out = tmp_path / "b.csv"
    # 8 agents solve at their individual shortest paths; 16 need a detour (74, SIC 72), so pymapf's
    # CBS resolves conflicts. It takes about 2 s of a 300 s limit: both solve on any machine.
    r = run_cli(
        "bench", DATA / "empty-8-8.map", "--scen-dir", DATA, "--agents", "8,16", "--time-limit", 300,
        "--compare", "pymapf", "--csv", out, "--repeat-under", "1e-9",
    )  # fmt: skip
    assert r.code == 0, r.err
    rows = list(csv.DictReader(out.open()))
    got = [(row["solver"], row["agents"], row["success"], row["soc"], row["runs"]) for row in rows]
    best = {k: str(optimal_soc("empty-8-8.map", "standard", int(k))) for k in ["8", "16"]}
    # A solve slower than --repeat-under is timed once.
    assert got == [(solver, k, "True", best[k], "1") for k in ["8", "16"] for solver in ["ozomapf", "pymapf"]]
    assert "2 of 2 solved" in r.out and "pymapf: 2 of 2 solved" in r.out
    assert "both solved 2: pymapf/ozomapf time ratio" in r.out and "equal sum of costs on 2 of 2" in r.out


def test_bench_compare_needs_standard_soc() -> None:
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
