"""``ozomapf desync``: the hardware desynchronization study of the paper's section 5 in the twin
(docs/desync.md). Each map is solved with rotations, its per-robot primitive programs run on the
printed map with the twin's noise, and every action's end is detected from the robot's pose."""

from __future__ import annotations

import argparse
import json
import math
from typing import Any

import ozomapf

from .. import _core
from .common import RUNS, CliError, add_command, seed_int, write_output
from .program import solve_with_rotations

#: The study's five maps (the paper's kinds), by name: ``desync-grid`` etc.
MAPS: list[str] = ["grid", "tunnel", "race", "roundtunnel", "turtle"]
ACTIONS: list[str] = ["move", "rotate", "wait"]

EXAMPLES = """
  ozomapf desync                                   the five maps, 10 runs each, default noise
  ozomapf desync --runs 50 --seed 3 --json d.json  more runs, written as JSON
  ozomapf desync desync-turtle --plot turtle.png   one map, with a plot
  ozomapf desync ordering --noise off              any instance; noise off: differences ~0
"""


def load_map(spec: str) -> ozomapf.Instance:
    """A study map by name (``desync-grid`` or ``grid``: built-in instances), else any instance spec."""
    short = spec.removeprefix("desync-")
    return ozomapf.load_instance(f"desync-{short}" if short in MAPS else spec)


def study(spec: str, runs: int, seed: int, noise: str = "default", timing_toml: str | None = None) -> dict[str, Any]:
    """The study of one instance: its rows and plan-duration differences."""
    instance = load_map(spec)
    solved = solve_with_rotations(instance, time_limit=60.0)
    if solved.plan is None:
        raise CliError(f"{spec}: no rotation plan ({solved.no_plan.message if solved.no_plan else 'no plan'})", 1)
    noise_toml = _core.noise_preset(noise)
    out: dict[str, Any] = json.loads(
        _core.desync_study(instance, solved.plan, timing_toml, noise_toml, seed, runs, True)
    )
    out["map"] = spec.removeprefix("desync-")
    return out


def run_study(specs: list[str], runs: int, seed: int, noise: str) -> dict[str, Any]:
    """The JSON document of the study over ``specs``."""
    studies = [study(s, runs, seed, noise) for s in specs]
    rows = [
        {
            "map": s["map"],
            "action": r["action"],
            "count": r["count"],
            "mean_ms": r["mean_ms"],
            "min_ms": r["min_ms"],
            "max_ms": r["max_ms"],
        }
        for s in studies
        for r in s["rows"]
    ]
    plans = [
        {"map": s["map"], "plan_diff_ms": s["plan_diff_ms"], "unmatched": s["unmatched"], "tile_mm": s["tile_mm"]}
        for s in studies
    ]
    return {
        "rows": rows,
        "plans": plans,
        "runs": runs,
        "seed": seed,
        "noise": noise,
        "ozomapf_version": ozomapf.__version__,
    }


def table(doc: dict[str, Any]) -> str:
    """The paper's Table 2 layout, the range of the action-time differences and the plan-duration
    differences."""
    maps = list(dict.fromkeys(r["map"] for r in doc["rows"]))
    lines = ["Average desynchronization per action and map [ms]", f"{'map':<14}{'move':>9}{'rotate':>9}{'wait':>9}"]
    for m in maps:
        cells = []
        for a in ACTIONS:
            row = next(r for r in doc["rows"] if r["map"] == m and r["action"] == a)
            cells.append(f"{row['mean_ms']:9.1f}" if row["count"] else f"{'-':>9}")
        lines.append(f"{m:<14}" + "".join(cells))
    counted = [r for r in doc["rows"] if r["count"]]
    if counted:
        lo = min(r["min_ms"] for r in counted)
        hi = max(r["max_ms"] for r in counted)
        lines.append(f"action-time differences in [{lo:.0f}, {hi:.0f}] ms")
    diffs = [d for p in doc["plans"] for d in p["plan_diff_ms"]]
    if diffs:
        worst = max(diffs, key=abs)
        lines.append(
            f"plan-duration differences in [{min(diffs):.0f}, {max(diffs):.0f}] ms (largest |d| {abs(worst):.0f} ms)"
        )
    lost = sum(p["unmatched"] for p in doc["plans"])
    if lost:
        lines.append(f"{lost} robot runs left out (their motions did not match their plan)")
    return "\n".join(lines)


def plot(doc: dict[str, Any], path: str) -> None:
    """A bar chart of the mean differences per map and action, with min-max whiskers."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    maps = list(dict.fromkeys(r["map"] for r in doc["rows"]))
    fig, ax = plt.subplots(figsize=(7, 3.5))
    width = 0.26
    for k, a in enumerate(ACTIONS):
        rows = [next(r for r in doc["rows"] if r["map"] == m and r["action"] == a) for m in maps]
        xs = [i + (k - 1) * width for i in range(len(maps))]
        means = [r["mean_ms"] for r in rows]
        err = [[r["mean_ms"] - r["min_ms"] for r in rows], [r["max_ms"] - r["mean_ms"] for r in rows]]
        ax.bar(xs, means, width, label=a, yerr=err, capsize=2)
    ax.set_xticks(range(len(maps)), maps)
    ax.set_ylabel("duration difference [ms]")
    ax.set_title(f"Desynchronization per action (seed {doc['seed']}, {doc['runs']} runs, noise {doc['noise']})")
    ax.axhline(0, color="black", linewidth=0.5)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def register(subparsers: Any) -> None:
    p = add_command(
        subparsers,
        "desync",
        help="hardware desynchronization study (paper section 5) in the twin",
        description="Solves each instance with rotations, runs its per-robot primitive programs on the "
        "printed map in the twin with noise, detects every action's end from the robot's pose and prints "
        "the average difference from the reference per action type and map (the paper's Table 2).",
        examples=EXAMPLES,
    )
    p.add_argument(
        "instances",
        nargs="*",
        metavar="INSTANCE",
        help="study maps (desync-grid, ...) or any instance (default: the five study maps)",
    )
    p.add_argument("--runs", type=RUNS, default=10, help="runs per map (default 10)")
    p.add_argument("--seed", type=seed_int, default=0, help="seed of the noise (default 0)")
    p.add_argument("--noise", choices=["default", "off"], default="default", help="noise preset (default: default)")
    p.add_argument("--json", metavar="FILE", help="write the study as JSON")
    p.add_argument("--plot", metavar="FILE.png", help="write a bar chart")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    specs = args.instances or [f"desync-{m}" for m in MAPS]
    doc = run_study(specs, args.runs, args.seed, args.noise)
    if not all(math.isfinite(r["mean_ms"]) for r in doc["rows"]):
        raise CliError("a mean difference is not finite", 1)
    print(table(doc))
    if args.json:
        write_output(args.json, json.dumps(doc, indent=2) + "\n")
    if args.plot:
        plot(doc, args.plot)
    return 0
