"""The camera's error model against the full pipeline, in closed loop (not run in CI; docs/closed-loop.md,
"The error model against the full pipeline").

Runs the paper's 7 plans RUNS times each in the twin's closed loop twice with the same seeds: once
with the monitor fed by the fitted error model (``closed_loop/error_model.toml``, what every bulk
experiment uses), once by the full pipeline (``closed_loop/pipeline.py``: the simulated camera
renders every frame at 30 fps, without its hand, and the tracker reads it). Prints, per plan, the
successes of both, the runs whose outcome differs, and the mean difference of the robots' held
time, and writes the table to bench/results/closed-loop-pipeline.txt. About 25-40 ms per frame:
20 runs per plan take some 30 minutes on 2 cores.

    python bench/closed_loop_pipeline.py [RUNS] [--profile examples/strategy.toml|default] [--procs 2]
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

from tqdm import tqdm

import ozomapf
from ozomapf import twin
from ozomapf.cli.strategy import profile_program, strategy_plans
from ozomapf.strategy.profile_file import split
from ozomapf.twin import resolve_noise
from ozomapf.twin.plans import PAPER_MAPS, PlanSpec

ROOT = Path(__file__).resolve().parent.parent
OUT = ROOT / "bench" / "results" / "closed-loop-pipeline.txt"


def plans_of(profile: str) -> tuple[list[PlanSpec], str | None]:
    pairs = [(name, ozomapf.load_instance(name)) for name in PAPER_MAPS]
    if profile == "default":
        return twin.build_plans(pairs, "both"), None
    strategy = split(Path(profile).read_text(encoding="utf-8"), profile)
    assert strategy.plan_choice is not None, f"{profile}: no [plan_choice]"
    plans = strategy_plans(pairs, "both", strategy.plan_choice, strategy.display_toml, 60.0)
    return plans, profile_program(strategy.display_toml, None)


def one_pipeline_run(task: tuple[str, str | None, int, int]) -> tuple[bool, list[float]]:
    from ozomapf.closed_loop.pipeline import simulate_full_pipeline

    show_json, program, seed, run_index = task
    r = simulate_full_pipeline(
        show_json, noise=resolve_noise("default"), seed=seed, run_index=run_index, program=program
    )
    return r.failure is None, [float(x) for x in r.raw["closed_loop"]["held_s"]]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="?", type=int, default=20)
    ap.add_argument("--profile", default=str(ROOT / "examples" / "strategy.toml"))
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--procs", type=int, default=2)
    args = ap.parse_args()
    plans, program = plans_of(args.profile)
    noise = resolve_noise("default")
    t0 = time.time()
    model = {}
    for p in plans:
        rows = json.loads(
            ozomapf._core.run_experiment_closed_loop(
                p.show_json, program, noise.toml, args.seed, args.runs, 0, None, "camera"
            )
        )
        model[p.name] = [(r["outcome"]["status"] == "success", [float(x) for x in r["held_s"]]) for r in rows]
    tasks = [(p.name, (p.show_json, program, args.seed, i)) for p in plans for i in range(args.runs)]
    piped: dict[str, list[tuple[bool, list[float]]]] = {p.name: [] for p in plans}
    with ProcessPoolExecutor(args.procs) as pool:
        results = pool.map(one_pipeline_run, [t for _, t in tasks])
        for (name, _), res in tqdm(zip(tasks, results, strict=True), total=len(tasks), desc="full pipeline"):
            piped[name].append(res)
    lines = [
        f"# python bench/closed_loop_pipeline.py {args.runs} --profile {args.profile} --seed {args.seed}",
        f"# default noise; closed loop; error model (closed_loop/error_model.toml) against the full pipeline "
        f"(simulated camera at 30 fps without its hand, tracker); {time.time() - t0:.0f} s",
        "plan                     model  pipeline  outcomes differ  mean |held_s difference| per robot (s)",
    ]
    tot = [0, 0, 0]
    for p in plans:
        label = p.label
        m, f = model[p.name], piped[p.name]
        ok_m, ok_f = sum(s for s, _ in m), sum(s for s, _ in f)
        differ = sum(a[0] != b[0] for a, b in zip(m, f, strict=True))
        dh = statistics.mean(abs(x - y) for a, b in zip(m, f, strict=True) for x, y in zip(a[1], b[1], strict=True))
        tot = [tot[0] + ok_m, tot[1] + ok_f, tot[2] + differ]
        lines.append(f"{label:<24} {ok_m:>3}/{len(m):<3} {ok_f:>3}/{len(f):<3}  {differ:>15}  {dh:.3f}")
    n = args.runs * len(plans)
    lines.append(f"{'all':<24} {tot[0]:>3}/{n:<3} {tot[1]:>3}/{n:<3}  {tot[2]:>15}")
    text = "\n".join(lines) + "\n"
    print(text, end="")
    OUT.parent.mkdir(parents=True, exist_ok=True)
    OUT.write_text(text, encoding="utf-8")
    print(f"wrote {OUT}")


if __name__ == "__main__":
    main()
