"""The twin against the paper's Table 4 (issue 12's done-when): ``ozomapf experiment --preset paper
--runs 32`` pooled over three seeds the calibration did not fit on (it fitted on 100 to 115,
docs/twin.md "Calibration"), with the default noise. The oracle is the paper: each row's success
rate within the paper's 95 % Wilson interval, and the failures of ordering_m2u and rotation mostly
incorrect detections (the paper's 8 of 8 and 3 of 3)."""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path

import pytest
from conftest import Result

from ozomapf.twin.calibrate import (
    CHECK_RUNS,
    PAPER_RUNS,
    PAPER_TABLE4,
    fit,
    noise_toml,
    score,
    within_probability,
    within_score,
)
from ozomapf.twin.tables import Row, wilson_interval

Cli = Callable[..., Result]
CHECK_SEEDS = (0, 1, 2)


@pytest.mark.slow
def test_table4_on_the_paper_preset_lies_within_the_papers_intervals(cli: Cli, tmp_path: Path) -> None:
    pooled: dict[str, Row] = {}
    for seed in CHECK_SEEDS:
        out = tmp_path / f"t4-{seed}.json"
        r = cli("experiment", "--preset", "paper", "--runs", "32", "--seed", str(seed), "--no-plot", "--json", out)
        assert r.code == 0, r.err
        doc = json.loads(out.read_text())
        for row in doc["rows"]:
            p = pooled.setdefault(row["plan"].split(" = ")[0], Row(row["plan"]))
            p.runs += row["runs"]
            p.success += row["success"]
            p.collision += row["collision"]
            p.incorrect_detection += row["incorrect_detection"]
            p.lost_line += row["lost_line"]
    assert set(pooled) == set(PAPER_TABLE4)
    outside = []
    for name, row in pooled.items():
        lo, hi = wilson_interval(PAPER_TABLE4[name][0], PAPER_RUNS)
        if not lo <= row.success / row.runs <= hi:
            outside.append(f"{name}: {row.success}/{row.runs} outside {lo:.3f}-{hi:.3f}")
    assert not outside, outside
    # The failures of ordering_m2u (the paper's 8 of 8) and of rotation (3 of 3) are mostly
    # incorrect detections.
    for name in ("ordering_m2u", "rotation"):
        row = pooled[name]
        assert row.incorrect_detection > (row.fail - row.incorrect_detection), row.to_json()


def test_the_score_prefers_the_papers_counts_and_the_fit_finds_the_best_grid_value() -> None:
    def rows(success_of: Callable[[str], int]) -> list[Row]:
        out = []
        for name, (s, c, i) in PAPER_TABLE4.items():
            row = Row(name, runs=PAPER_RUNS, success=success_of(name))
            row.incorrect_detection = PAPER_RUNS - row.success
            out.append(row)
            del s, c, i
        return out

    exact = rows(lambda n: PAPER_TABLE4[n][0])
    worse = rows(lambda n: PAPER_TABLE4[n][0] - 3 if PAPER_TABLE4[n][0] >= 3 else 0)
    assert score(exact) < score(worse)

    # A made-up twin whose ordering_m2u success falls with the parameter: the fit must pick the
    # grid value that gives the paper's 24 of 32 (p = 0.2), not the start.
    def evaluate(p: dict[str, float]) -> list[Row]:
        k = round(32 - 40 * p["x.p"])
        return rows(lambda n: k if n == "ordering_m2u" else PAPER_TABLE4[n][0])

    found = fit(evaluate, {"x.p": 0.0}, grid={"x.p": (0.0, 0.1, 0.2, 0.4)})
    assert found.params == {"x.p": 0.2}
    assert noise_toml({"wait_turn.wrong_p": 0.2, "uturn.skip_p": 0.01}) == (
        "[wait_turn]\nwrong_p = 0.2\n\n[uturn]\nskip_p = 0.01\n\n"
    )


def test_the_within_score_predicts_how_often_a_check_lands_inside_the_intervals() -> None:
    """within_probability against a Monte Carlo of the check it predicts (96 binomial runs per
    row at the rows' smoothed rates, every row inside the paper's interval), and its verdicts on
    the paper's own rates and on a twin that never fails rotation."""
    import random

    def rows(success_of: Callable[[str], int], runs: int) -> list[Row]:
        return [Row(name, runs=runs, success=success_of(name)) for name in PAPER_TABLE4]

    twin = rows(lambda n: {"rotation": 89, "swap": 82, "ordering_m2u": 75}.get(n, 92), 96)
    rng = random.Random(12)
    draws = 4000
    inside = 0
    for _ in range(draws):
        ok = True
        for row in twin:
            p = (row.success + 0.5) / (row.runs + 1.0)
            k = sum(rng.random() < p for _ in range(CHECK_RUNS))
            lo, hi = wilson_interval(PAPER_TABLE4[row.plan][0], PAPER_RUNS)
            ok = ok and lo <= k / CHECK_RUNS <= hi
        inside += ok
    assert within_probability(twin) == pytest.approx(inside / draws, abs=0.03)
    paper = rows(lambda n: PAPER_TABLE4[n][0] * 3, 96)
    assert within_probability(paper) > 0.5
    never_fails = rows(lambda n: 96 if n == "rotation" else PAPER_TABLE4[n][0] * 3, 96)
    assert within_probability(never_fails) < 0.05
    assert within_score(never_fails) > within_score(paper)
