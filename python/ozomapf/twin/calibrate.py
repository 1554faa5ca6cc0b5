"""Calibration of the twin's noise to the paper's physical runs (docs/twin.md, "Calibration").

Table 4 (32 runs per plan on the paper's display, the ``paper`` profile preset): the parameters
of the detection failures (U-turn codes skipped and doubled, wrong orientations after a wait on a
turn, missed bars) are fitted by coordinate descent over a documented grid: each parameter in turn
takes the grid value with the best score, the others held, until a sweep changes nothing (or
``sweeps`` are done). Two scores, pooled over the fit seeds: ``within`` (the default) is minus the
log of the probability that a fresh check of ``CHECK_RUNS`` runs per plan (three seeds of 32) puts
every row's success rate inside the paper's 95 % Wilson interval, each row's count binomial at the
twin's smoothed rate: the done-when of issue 12, asked of the twin's expected table rather than of
one draw. ``likelihood`` is the multinomial negative log-likelihood of the paper's counts (success,
collision, incorrect detection, lost line; the paper has no lost line) under the twin's smoothed
class frequencies: it rewards the right causes too, but the paper's 32 of 32 on both snakes pull
the colour misreads down until rotation (whose failures are misreads only) sits at the top of its
interval; docs/twin.md compares the two. Table 2 (the desynchronisation study, ``ozomapf desync``) fixes the speed noise
(docs/desync.md); this module reports it for the fitted noise, it does not refit it.

``python -m ozomapf.twin.calibrate`` (or ``scripts/calibrate-twin``) reproduces the fit and the
sensitivity table (every fitted parameter at half and 1.5 times its value).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import ozomapf

from .experiment import run_experiment
from .noise import NoiseSpec
from .plans import PAPER_MAPS, PlanSpec, build_plans
from .tables import Row, wilson_interval

#: The paper's Table 4: plan -> (success, collision, incorrect detection) of 32 runs.
PAPER_TABLE4: dict[str, tuple[int, int, int]] = {
    "snake": (32, 0, 0),
    "snake_m2u": (32, 0, 0),
    "rotation": (29, 0, 3),
    "swap": (30, 0, 2),
    "swap_m2u": (30, 1, 1),
    "ordering": (30, 1, 1),
    "ordering_m2u": (24, 0, 8),
}
PAPER_RUNS = 32

#: The fitted parameters (``section.key``) and the grid each is searched on, within its physical
#: range (docs/twin.md).
GRID: dict[str, tuple[float, ...]] = {
    "curve.slowdown": (0.0, 0.03, 0.06, 0.1),
    "color.misread_p": (0.002, 0.004, 0.005, 0.006, 0.008),
    "wait_turn.wrong_p": (0.15, 0.2, 0.25),
    "uturn.skip_p": (0.005, 0.01, 0.02, 0.03),
    "uturn.twice_p": (0.0, 0.005, 0.01, 0.02),
    "intersection.miss_p": (0.002, 0.005),
}

#: Runs per plan of the check the ``within`` score predicts: three seeds of the paper's 32.
CHECK_RUNS = 96

#: The noise before the refit (session 6's defaults, the first fit's result;
#: examples/noise-session6.toml), printed on the check seeds beside the fit.
BEFORE: dict[str, float] = {
    "curve.slowdown": 0.0,
    "color.misread_p": 0.002,
    "wait_turn.wrong_p": 0.15,
    "uturn.skip_p": 0.03,
    "uturn.twice_p": 0.02,
    "intersection.miss_p": 0.002,
}

Params = dict[str, float]


def noise_toml(params: Params) -> str:
    """The noise TOML that sets ``params`` (``section.key``: value), every other strength at the
    twin's default."""
    sections: dict[str, list[str]] = {}
    for key, v in params.items():
        section, name = key.split(".", 1)
        sections.setdefault(section, []).append(f"{name} = {v!r}")
    return "".join(f"[{s}]\n" + "\n".join(lines) + "\n\n" for s, lines in sections.items())


def paper_plans() -> list[PlanSpec]:
    """The paper's seven plans on the ``paper`` preset (rotation's two plans are one)."""
    instances = [(m, ozomapf.load_instance(m)) for m in PAPER_MAPS]
    return build_plans(instances, "both", preset="paper")


def table4(plans: Sequence[PlanSpec], params: Params, seeds: Sequence[int], runs: int) -> list[Row]:
    """The twin's Table 4 rows with ``params``, the runs of every seed pooled."""
    spec = NoiseSpec("calibration", noise_toml(params))
    pooled: dict[str, Row] = {}
    for seed in seeds:
        result = run_experiment(plans, runs=runs, seed=seed, noise=spec)
        for plan_result in result.plans:
            row = pooled.setdefault(plan_result.plan.name, Row(plan_result.plan.label))
            for f in plan_result.failures:
                row.add(None if f is None else f.failure_class)
    return list(pooled.values())


def paper_counts(plan: str) -> tuple[int, int, int, int]:
    """(success, collision, incorrect detection, lost line) of a paper plan (``rotation =
    rotation_m2u`` is rotation's)."""
    s, c, i = PAPER_TABLE4[plan.split(" = ")[0]]
    return s, c, i, PAPER_RUNS - s - c - i


def paper_interval(plan: str) -> tuple[float, float]:
    """The paper's 95 % Wilson interval of a plan's success rate (32 runs)."""
    return wilson_interval(paper_counts(plan)[0], PAPER_RUNS)


def score(rows: Sequence[Row]) -> float:
    """The multinomial negative log-likelihood of the paper's counts under the rows' class
    frequencies (each smoothed by a quarter run, so no class is impossible)."""
    total = 0.0
    for row in rows:
        sim = (row.success, row.collision, row.incorrect_detection, row.lost_line)
        paper = paper_counts(row.plan)
        for k, p in zip(sim, paper, strict=True):
            q = (k + 0.25) / (row.runs + 1.0)
            total -= p * math.log(q)
    return total


def within_probability(rows: Sequence[Row], runs: int = CHECK_RUNS) -> float:
    """The probability that a check of ``runs`` runs per plan puts every row's success rate inside
    the paper's 95 % Wilson interval, each row's successes binomial at its smoothed rate
    ``(success + 0.5) / (runs + 1)``, the rows independent."""
    total = 1.0
    for row in rows:
        p = (row.success + 0.5) / (row.runs + 1.0)
        lo, hi = paper_interval(row.plan)
        inside = [k for k in range(runs + 1) if lo - 1e-12 <= k / runs <= hi + 1e-12]
        total *= sum(math.comb(runs, k) * p**k * (1.0 - p) ** (runs - k) for k in inside)
    return total


def within_score(rows: Sequence[Row]) -> float:
    """Minus the log of :func:`within_probability` (smaller is better, as :func:`score`)."""
    return -math.log(max(within_probability(rows), 1e-300))


#: The scores ``fit`` can minimise, by the name ``--objective`` gives them.
OBJECTIVES: dict[str, Callable[[Sequence[Row]], float]] = {"within": within_score, "likelihood": score}


def within(row: Row) -> bool:
    """Whether the row's success rate lies within the paper's 95 % Wilson interval."""
    lo, hi = paper_interval(row.plan)
    return lo <= row.success / row.runs <= hi


@dataclass
class Fit:
    params: Params
    score: float
    rows: list[Row]
    log: list[str]


def fit(
    evaluate: Callable[[Params], list[Row]],
    start: Params,
    grid: dict[str, tuple[float, ...]] = GRID,
    sweeps: int = 2,
    say: Callable[[str], None] = lambda _: None,
    objective: Callable[[Sequence[Row]], float] = score,
) -> Fit:
    """Coordinate descent over ``grid`` from ``start``, minimising ``objective`` of the rows;
    ``evaluate(params)`` gives the rows."""
    cache: dict[tuple[tuple[str, float], ...], tuple[float, list[Row]]] = {}
    log: list[str] = []

    def at(p: Params) -> tuple[float, list[Row]]:
        key = tuple(sorted(p.items()))
        if key not in cache:
            rows = evaluate(p)
            cache[key] = (objective(rows), rows)
            line = f"{objective(rows):8.2f}  " + "  ".join(f"{k}={v:g}" for k, v in p.items())
            line += "  |  " + " ".join(f"{r.success}" for r in rows)
            log.append(line)
            say(line)
        return cache[key]

    best = dict(start)
    best_score, best_rows = at(best)
    for _ in range(sweeps):
        changed = False
        for key, values in grid.items():
            for v in values:
                trial = {**best, key: v}
                s, rows = at(trial)
                if s < best_score - 1e-9:
                    best, best_score, best_rows, changed = trial, s, rows, True
        if not changed:
            break
    return Fit(best, best_score, best_rows, log)


def sensitivity(evaluate: Callable[[Params], list[Row]], params: Params) -> dict[str, dict[str, list[int]]]:
    """Per fitted parameter, the successes of every row at half and 1.5 times its value."""
    out: dict[str, dict[str, list[int]]] = {}
    for key, v in params.items():
        out[key] = {}
        for factor, name in ((0.5, "half"), (1.5, "1.5x")):
            rows = evaluate({**params, key: v * factor})
            out[key][name] = [r.success for r in rows]
    return out


def format_rows(rows: Sequence[Row]) -> str:
    lines = [f"{'plan':<28}{'twin':>10}{'C/ID/L':>10}{'paper':>8}  paper 95 % interval  within"]
    for r in rows:
        lo, hi = paper_interval(r.plan)
        lines.append(
            f"{r.plan:<28}{r.success:>5}/{r.runs:<4}{r.collision:>4}/{r.incorrect_detection}/{r.lost_line:<3}"
            f"{paper_counts(r.plan)[0]:>5}/32  {lo:.3f}-{hi:.3f}          {'yes' if within(r) else 'NO'}"
        )
    return "\n".join(lines)


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(
        prog="calibrate-twin", description="Fits the twin's detection noise to the paper's Table 4 (docs/twin.md)."
    )
    ap.add_argument(
        "--fit-seeds", type=int, nargs="+", default=list(range(100, 108)), help="seeds the fit runs on (100-107)"
    )
    ap.add_argument("--check-seeds", type=int, nargs="+", default=[0, 1, 2], help="seeds the fit is checked on")
    ap.add_argument("--runs", type=int, default=32, help="runs per plan and seed")
    ap.add_argument("--sweeps", type=int, default=1, help="coordinate-descent sweeps at most")
    ap.add_argument("--no-sensitivity", action="store_true", help="skip the half / 1.5x table")
    ap.add_argument("--check-only", action="store_true", help="no fit: check the default noise")
    ap.add_argument("--json", metavar="FILE", help="write the fit as JSON")
    ap.add_argument(
        "--objective", choices=sorted(OBJECTIVES), default="within", help="the score to minimise (default: within)"
    )
    ap.add_argument(
        "--start",
        metavar="KEY=VALUE",
        nargs="+",
        default=[],
        help="start the descent here (section.key=value) instead of at the default noise",
    )
    ap.add_argument(
        "--free",
        metavar="KEY",
        nargs="+",
        choices=list(GRID),
        default=list(GRID),
        help="fit only these parameters (section.key), the others held at the start (default: all)",
    )
    args = ap.parse_args(argv)
    start: Params = {}
    for item in args.start:
        key, _, value = item.partition("=")
        if key not in GRID:
            ap.error(f"--start {item}: {key!r} is not a fitted parameter ({', '.join(GRID)})")
        try:
            start[key] = float(value)
        except ValueError:
            ap.error(f"--start {item}: {value!r} is not a number")

    plans = paper_plans()

    def say(line: str) -> None:
        print(line, flush=True)

    def on(seeds: Sequence[int]) -> Callable[[Params], list[Row]]:
        return lambda p: table4(plans, p, seeds, args.runs)

    default = json.loads(json.dumps(_defaults()))
    doc: dict[str, object] = {"default": default, "fit_seeds": args.fit_seeds, "check_seeds": args.check_seeds}
    before = table4(plans, {} if args.check_only else BEFORE, args.check_seeds, args.runs)
    what = "the default noise" if args.check_only else f"the noise before the fit {BEFORE}"
    say(f"{what} on the check seeds {args.check_seeds}:\n{format_rows(before)}")
    doc["before"] = [r.to_json() for r in before]
    if args.check_only:
        return 0 if all(within(r) for r in before) else 1
    result = fit(
        on(args.fit_seeds),
        {**default, **start},
        grid={k: GRID[k] for k in args.free},
        sweeps=args.sweeps,
        say=say,
        objective=OBJECTIVES[args.objective],
    )
    say(f"fitted: {result.params} ({args.objective} score {result.score:.2f})")
    say(f"  a check of {CHECK_RUNS} runs per plan all within, predicted: {within_probability(result.rows):.2f}")
    after = table4(plans, result.params, args.check_seeds, args.runs)
    say(f"fitted noise on the check seeds {args.check_seeds}:\n{format_rows(after)}")
    doc.update(fitted=result.params, log=result.log, after=[r.to_json() for r in after])
    if not args.no_sensitivity:
        sens = sensitivity(on(args.fit_seeds), result.params)
        names = [r.plan for r in after]
        say("sensitivity (successes on the fit seeds): " + ", ".join(names))
        for key, by in sens.items():
            for name, counts in by.items():
                say(f"  {key} {name}: {counts}")
        doc["sensitivity"] = sens
    if args.json:
        with open(args.json, "w", encoding="utf-8") as f:
            json.dump(doc, f, indent=1)
    return 0


def _defaults() -> Params:
    """The default value of every fitted parameter (from the twin's own default noise)."""
    import tomllib

    from .. import _core

    d = tomllib.loads(_core.noise_preset("default"))
    return {key: float(d[key.split(".")[0]][key.split(".")[1]]) for key in GRID}


if __name__ == "__main__":
    sys.exit(main())
