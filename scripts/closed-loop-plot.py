"""Success against speed-noise strength, open loop against closed loop, on the paper's 7 plans,
with the default profile and with the strategy profile (docs/closed-loop.md, README "Closed-loop
execution"). Writes docs/closed-loop-noise.png and
prints the numbers. Usage: python scripts/closed-loop-plot.py [RUNS] (default 20 runs per plan
and strength; the seeds of run i are the same in both loops)."""

from __future__ import annotations

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg", force=True)
from matplotlib.figure import Figure

import ozomapf
from ozomapf import twin
from ozomapf.cli.strategy import profile_program, strategy_plans
from ozomapf.strategy.profile_file import split
from ozomapf.twin import closed_loop
from ozomapf.twin.noise import NoiseSpec
from ozomapf.twin.plans import PAPER_MAPS, PlanSpec

# Multipliers of the default speed-noise strengths (bias sd 1 %, jitter sd 3 %).
STRENGTHS = [0.0, 1.0, 2.0, 3.0]
ROOT = Path(__file__).resolve().parent.parent
OUT = ROOT / "docs" / "closed-loop-noise.png"
STRATEGY = ROOT / "examples" / "strategy.toml"


def noise(k: float) -> NoiseSpec:
    return NoiseSpec(f"speed x{k:g}", f"[speed]\nbias_sd = {0.01 * k}\njitter_sd = {0.03 * k}\n")


def profiles() -> list[tuple[str, list[PlanSpec], str | None]]:
    """(label, plans, program) for the default profile and the strategy profile
    (examples/strategy.toml: its plan choice, display and speed table)."""
    pairs = [(name, ozomapf.load_instance(name)) for name in PAPER_MAPS]
    strategy = split(STRATEGY.read_text(), str(STRATEGY))
    assert strategy.plan_choice is not None
    plans = strategy_plans(pairs, "both", strategy.plan_choice, strategy.display_toml, 60.0)
    program = profile_program(strategy.display_toml, None)
    return [("default profile", twin.build_plans(pairs, "both"), None), ("strategy profile", plans, program)]


def main() -> None:
    runs = int(sys.argv[1]) if len(sys.argv) > 1 else 20
    fig = Figure(figsize=(6.4, 4.0))
    ax = fig.add_subplot()
    for (label, plans, program), color in zip(profiles(), ["tab:blue", "tab:orange"], strict=True):
        opened, closed = [], []
        for k in STRENGTHS:
            spec = noise(k)
            o = twin.run_experiment(plans, runs=runs, seed=0, noise=spec, program_ozocode=program).rows()
            c = closed_loop.run_experiment_closed_loop(plans, runs=runs, seed=0, noise=spec, program_ozocode=program)[
                0
            ].rows()
            n = sum(r.runs for r in o)
            opened.append(sum(r.success for r in o) / n)
            closed.append(sum(r.success for r in c) / n)
            print(
                f"{label}, speed noise x{k:g}: open loop {opened[-1]:.3f}, closed loop {closed[-1]:.3f} ({n} runs each)"
            )
        ax.plot(STRENGTHS, [100 * x for x in opened], "o--", color=color, label=f"open loop, {label}")
        ax.plot(STRENGTHS, [100 * x for x in closed], "s-", color=color, label=f"closed loop, {label}")
    ax.set_xlabel("speed-noise strength (x the default bias 1 %, jitter 3 %)")
    ax.set_ylabel("success (%)")
    ax.plot([1.0, 2.0], [99.0, 97.0], "kv", markersize=7, label="closed-loop target (99 % at x1, 97 % at x2)")
    ax.set_ylim(85, 100.5)
    ax.grid(alpha=0.3)
    ax.legend(loc="lower left", fontsize=8)
    ax.set_title(f"the paper's 7 plans, {runs} runs each per strength (twin, camera error model)", fontsize=10)
    fig.tight_layout()
    fig.savefig(OUT, dpi=110)
    print(f"wrote {OUT}")


if __name__ == "__main__":
    main()
