"""``ozomapf bench``: ladders of agent counts on MovingAI maps, optionally side by side with pymapf.

Every instance runs in a child process of its own, so that its peak memory (the child's
``ru_maxrss``: the whole process, Python interpreter included) is measured honestly and a solver
that overruns its time limit can be killed. pymapf (``pip install pymapf==0.9.0``) runs on the
same instances, with the same time limit, in the same kind of child process.

Timing is the same for both solvers, in the manner of criterion: a solve that takes a second or
more is timed once; a quicker one is first repeated untimed for half a second (a warm-up: the
first solves in a fresh process also pay for faulting in code and heap, for caches and for the
processor's clock to rise, which is most of a sub-millisecond solve), then timed again and again
while the timed solves took under a second in all (up to 11), and the row reports the median
(``runs`` says how many were timed).
"""

from __future__ import annotations

import argparse
import csv
import importlib
import io
import json
import statistics
import subprocess
import sys
import time
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import ozomapf
from ozomapf import _core

from .common import (
    EXIT_OK,
    K_ROBUST,
    CliError,
    add_command,
    add_semantics_option,
    positive_int,
    seconds,
    write_output,
)

EXAMPLES = """
  ozomapf bench empty-8-8.map --scen-dir scen-even --agents 2:16:2
  ozomapf bench maps/random-32-32-10.map maps/room-32-32-4.map --scen-dir scen-even --agents 10:60:10 \\
      --time-limit 60 --csv results.csv
  ozomapf bench empty-8-8.map --scen empty-8-8-even-1.scen --agents 4,8,12 --semantics m2u
  ozomapf bench random-32-32-20.map --scen-dir scen-even --agents 50:100:10 --suboptimality 1.2
  ozomapf bench empty-16-16.map --scen-dir scen-even --agents 10:40:5 --compare pymapf
"""

# --solver: the CBS variants (high-level heuristic, target reasoning, rectangle and corridor
# reasoning).
SOLVERS: dict[str, tuple[str, bool, bool]] = {
    "cbs": ("cg", True, True),
    "cbs-wdg": ("wdg", True, True),
    "icbs": ("zero", False, False),
}
# A solve quicker than `repeat_under_s` (--repeat-under, default REPEAT_UNDER_S) is repeated
# untimed for half that, then timed while the timed solves took less than it in all (up to
# REPEATS), and the median reported.
REPEAT_UNDER_S = 1.0
REPEATS = 11
# Extra seconds a child may take beyond the time limit (start-up, loading, validation) before it
# is killed and counted as a failure.
GRACE_S = 30.0


def agent_ladder(text: str) -> list[int]:
    """``10:100:10`` (start:stop:step, stop included) or a list ``5,10,20``."""
    try:
        if ":" in text:
            parts = [int(p) for p in text.split(":")]
            if len(parts) == 2:
                parts.append(1)
            start, stop, step = parts
            if start < 1 or step < 1 or stop < start:
                raise ValueError
            return list(range(start, stop + 1, step))
        ks = [int(p) for p in text.split(",") if p.strip()]
        if not ks or min(ks) < 1:
            raise ValueError
        return ks
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected START:STOP:STEP or a list like 5,10,20, not {text!r}") from None


def suboptimality(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number of at least 1, not {text!r}") from None
    if not 1.0 <= v < float("inf"):
        raise argparse.ArgumentTypeError(f"expected a number of at least 1, not {text}")
    return v


def add_solver_options(p: argparse.ArgumentParser, default_solver: str = "cbs") -> None:
    """The solver options ``solve`` and ``bench`` share."""
    p.add_argument(
        "--solver",
        choices=sorted([*SOLVERS, "lacam", "sat", "auto"]),
        default=default_solver,
        help=f"auto: CBS, and on maps of at most 64 free tiles with 3 or more agents CBS for 1000 (up to 28 free "
        "tiles) or 50000 nodes then core-guided MDD-SAT "
        "(always CBS for other objectives, K or W; docs/solvers.md); cbs: CBS with the CG heuristic, target, "
        "rectangle and corridor reasoning; cbs-wdg: with the WDG heuristic; icbs: plain ICBS (no heuristic, no "
        "target, rectangle or corridor reasoning); sat: MDD-SAT, optimal, for small dense maps; lacam: anytime "
        f"LaCAM* for large swarms, the best plan by --time-limit, not proven optimal (default {default_solver})",
    )
    p.add_argument(
        "--suboptimality",
        type=suboptimality,
        default=1.0,
        metavar="W",
        help="bounded-suboptimal: a plan costing at most W times the lower bound reported (default 1: optimal)",
    )
    p.add_argument("--objective", choices=["soc", "makespan"], default="soc", help="what to minimise (default soc)")
    p.add_argument(
        "--memory-limit",
        type=positive_int,
        default=ozomapf.DEFAULT_MEMORY_LIMIT_MIB,
        metavar="MIB",
        help="the solver's memory budget: its search tree and per-agent distance tables, MiB; when spent it stops "
        f"and says so (default {ozomapf.DEFAULT_MEMORY_LIMIT_MIB})",
    )
    p.add_argument(
        "--k-robust",
        type=K_ROBUST,
        default=0,
        metavar="K",
        help="K-robust plans: no two agents at one tile within K steps of each other (default 0)",
    )


def solve_instance(
    instance: ozomapf.Instance,
    semantics: str,
    time_limit: float | None,
    seed: int = 0,
    solver: str = "cbs",
    suboptimality: float = 1.0,
    objective: str = "soc",
    k_robust: int = 0,
    memory_limit_mib: int = ozomapf.DEFAULT_MEMORY_LIMIT_MIB,
) -> ozomapf.SolveResult:
    """:func:`ozomapf.solve` with the solver options (in a worker thread, so Ctrl-C interrupts it)."""
    if solver == "cbs":
        return ozomapf.solve(
            instance,
            semantics=semantics,
            time_limit=time_limit,
            seed=seed,
            suboptimality=suboptimality,
            objective=objective,
            k_robust=k_robust,
            memory_limit_mib=memory_limit_mib,
        )
    if solver in ("lacam", "sat"):
        if suboptimality != 1.0 or objective != "soc" or k_robust:
            raise CliError(f"--solver {solver} takes none of --suboptimality, --objective, --k-robust")
        return ozomapf.run_solver(
            lambda: _core.solve(
                instance, semantics, time_limit, seed, memory_limit_mib=memory_limit_mib, solver=solver
            ),
            instance,
            semantics,
            time_limit,
        )
    heuristic, targets, symmetry = SOLVERS["cbs" if solver == "auto" else solver]
    return ozomapf.run_solver(
        lambda: _core.solve(
            instance,
            semantics,
            time_limit,
            seed,
            suboptimality=suboptimality,
            objective=objective,
            k_robust=k_robust,
            heuristic=heuristic,
            targets=targets,
            symmetry=symmetry,
            memory_limit_mib=memory_limit_mib,
            solver="auto" if solver == "auto" else "cbs",
        ),
        instance,
        semantics,
        time_limit,
        "makespan" if objective == "makespan" else "sum-of-costs",
    )


def register(subparsers: Any) -> None:
    p = add_command(
        subparsers,
        "bench",
        help="run the solver on ladders of agent counts per map",
        description="For each map, solves its scenario's first K agents for each K of the ladder and reports "
        "success, time, sum-of-costs, the lower bound, nodes expanded and peak memory (each instance in a child "
        "process of its own; a quick solve is warmed up, then timed several times and the median reported: "
        "--repeat-under). A ladder stops after its second failure. With --compare pymapf, pymapf's CBS runs "
        "on the same instances with the same time limit. Progress goes to stderr, the table to stdout.",
        examples=EXAMPLES,
    )
    p.add_argument("maps", nargs="+", metavar="MAP", help="MovingAI .map files")
    g = p.add_mutually_exclusive_group()
    g.add_argument("--scen", nargs="+", metavar="FILE", help="one scenario per map, in the order of the maps")
    g.add_argument("--scen-dir", metavar="DIR", help="find each map's scenario as DIR/<map stem>-even-1.scen")
    p.add_argument(
        "--agents",
        type=agent_ladder,
        default=agent_ladder("10:100:10"),
        metavar="LADDER",
        help="agent counts: START:STOP:STEP or a list (default: 10:100:10)",
    )
    p.add_argument("--time-limit", type=seconds, default=30.0, metavar="S", help="seconds per instance")
    add_semantics_option(p)
    add_solver_options(p)
    p.add_argument(
        "--compare",
        choices=["pymapf"],
        help="also run pymapf's CBS (pip install pymapf==0.9.0) on the same instances (standard, soc only)",
    )
    p.add_argument(
        "--repeat-under",
        type=seconds,
        default=REPEAT_UNDER_S,
        metavar="S",
        help="a solve quicker than S is warmed up for S/2, then timed up to 11 times within S and the median "
        f"reported (default {REPEAT_UNDER_S:g}; a tiny S times every solve once)",
    )
    p.add_argument("--csv", metavar="FILE", help="also write the rows as CSV")
    p.set_defaults(run=run)


@dataclass
class Row:
    map: str
    agents: int
    solver: str
    success: bool
    time_s: float
    soc: int | None
    makespan: int | None
    lower_bound: int
    nodes: int
    peak_rss_mb: float
    reason: str
    runs: int


def _scenarios(args: argparse.Namespace) -> list[str]:
    if args.scen:
        if len(args.scen) != len(args.maps):
            raise CliError(f"{len(args.maps)} maps but {len(args.scen)} scenarios: give one --scen per map")
        return list(args.scen)
    folder = Path(args.scen_dir) if args.scen_dir else None
    out = []
    for m in args.maps:
        stem = Path(m).stem
        scen = (folder or Path(m).parent) / f"{stem}-even-1.scen"
        if not scen.is_file():
            raise CliError(f"{m}: no scenario {scen}: give --scen FILE or --scen-dir DIR")
        out.append(str(scen))
    return out


def _peak_rss_mb() -> float:
    import resource

    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0  # kB on Linux


def median_time(
    first_s: float, again: Any, repeat_under_s: float = REPEAT_UNDER_S, clock: Any = time.perf_counter
) -> tuple[float, int]:
    """The time to report for a solve that took ``first_s``: itself if it took ``repeat_under_s``
    or more; otherwise, after ``again()`` (a solve, returning its time) repeated untimed for half
    of ``repeat_under_s`` on the wall ``clock``, the median of more timings from ``again()`` while
    they took under ``repeat_under_s`` of wall time (up to ``REPEATS``). Returns the time and how
    many timings it is of."""
    if first_s >= repeat_under_s:
        return first_s, 1
    started = clock()
    while clock() - started < repeat_under_s / 2:
        again()
    started, times = clock(), [again()]
    while clock() - started < repeat_under_s and len(times) < REPEATS:
        times.append(again())
    return statistics.median(times), len(times)


def _work_ozomapf(job: dict[str, Any]) -> dict[str, Any]:
    inst = ozomapf.load_instance(job["map"], scen=job["scen"], agents=job["agents"])

    def timed() -> tuple[ozomapf.SolveResult, float, float]:
        started = time.perf_counter()
        r = solve_instance(
            inst,
            job["semantics"],
            job["time_limit"],
            solver=job["solver"],
            suboptimality=job["suboptimality"],
            objective=job["objective"],
            k_robust=job["k_robust"],
            memory_limit_mib=job["memory_limit_mib"],
        )
        wall = time.perf_counter() - started
        return r, float(r.stats.get("time_s", wall)), wall

    r, first_s, wall = timed()
    time_s, runs = median_time(first_s, lambda: timed()[1], job["repeat_under"])
    out: dict[str, Any] = {
        "time_s": time_s,
        "runs": runs,
        "wall_s": wall,
        "nodes": int(r.stats.get("expanded", 0)),
        "lower_bound": r.lower_bound,
        "success": r.plan is not None,
        "soc": None,
        "makespan": None,
        "reason": "",
    }
    if r.plan is not None:
        v = ozomapf.validate(inst, r.plan, semantics=job["semantics"], k_robust=job["k_robust"])
        if not v.ok:
            raise RuntimeError(f"internal error: the solver's plan fails validation: {v.violation}")
        out["soc"], out["makespan"] = v.soc, v.makespan
    else:
        out["reason"] = r.no_plan.kind if r.no_plan else "no plan"
    return out


def _read_movingai(map_path: str, scen: str, k: int) -> tuple[list[list[int]], list[tuple[int, int, int, int]]]:
    lines = Path(map_path).read_text().splitlines()
    at = next(i for i, line in enumerate(lines) if line.strip() == "map")
    height = int(next(line.split()[1] for line in lines[:at] if line.startswith("height")))
    rows = [[0 if ch in ".GS" else 1 for ch in line.rstrip("\n")] for line in lines[at + 1 : at + 1 + height]]
    pairs = []
    for line in Path(scen).read_text().splitlines()[1:]:
        f = line.split("\t")
        if len(f) >= 8:
            pairs.append((int(f[4]), int(f[5]), int(f[6]), int(f[7])))
    return rows, pairs[:k]


def _work_pymapf(job: dict[str, Any]) -> dict[str, Any]:
    # Imported by name: an optional package without type information.
    pymapf: Any = importlib.import_module("pymapf")
    rows, pairs = _read_movingai(job["map"], job["scen"], job["agents"])
    grid = pymapf.GridMap(rows)
    # pymapf's cells are (row, column).
    agents = [pymapf.Agent(f"a{i + 1}", (sy, sx), (gy, gx)) for i, (sx, sy, gx, gy) in enumerate(pairs)]
    problem = pymapf.MAPFProblem(grid, agents)

    def timed() -> tuple[Any, float]:
        solver = pymapf.ConflictBasedSearch(max_expansions=10**12, time_limit=job["time_limit"])
        started = time.perf_counter()
        sol = solver.solve(problem)
        return sol, time.perf_counter() - started

    sol, wall = timed()
    ok = sol is not None and wall <= job["time_limit"]
    soc = int(sol.sum_of_costs) if ok and sol is not None else None
    time_s, runs = median_time(wall, lambda: timed()[1], job["repeat_under"]) if ok else (wall, 1)
    return {
        "time_s": time_s,
        "runs": runs,
        "wall_s": wall,
        "nodes": 0,
        "lower_bound": 0,
        "success": ok,
        "soc": soc,
        "makespan": None,
        "reason": "" if ok else "time_limit",
    }


def worker_main() -> None:
    """Child process: one job (JSON on argv[1]) in, one result (JSON, with peak RSS) out."""
    job = json.loads(sys.argv[1])
    out = _work_pymapf(job) if job["solver"] == "pymapf" else _work_ozomapf(job)
    out["peak_rss_mb"] = _peak_rss_mb()
    print(json.dumps(out))


def _run_child(job: dict[str, Any]) -> dict[str, Any]:
    code = "from ozomapf.cli.bench import worker_main; worker_main()"
    try:
        p = subprocess.run(
            [sys.executable, "-c", code, json.dumps(job)],
            capture_output=True,
            text=True,
            timeout=job["time_limit"] + GRACE_S,
            check=False,
        )
    except subprocess.TimeoutExpired:
        return {"success": False, "reason": "killed", "time_s": job["time_limit"] + GRACE_S}
    if p.returncode != 0:
        last = (p.stderr.strip().splitlines() or ["?"])[-1]
        if "internal error" in p.stderr:
            raise RuntimeError(last)
        return {"success": False, "reason": f"error: {last}", "time_s": 0.0}
    result: dict[str, Any] = json.loads(p.stdout.strip().splitlines()[-1])
    return result


def _row(map_name: str, k: int, solver: str, got: dict[str, Any]) -> Row:
    return Row(
        map_name,
        k,
        solver,
        bool(got.get("success")),
        float(got.get("time_s", 0.0)),
        got.get("soc"),
        got.get("makespan"),
        int(got.get("lower_bound", 0)),
        int(got.get("nodes", 0)),
        round(float(got.get("peak_rss_mb", 0.0)), 1),
        str(got.get("reason", "")),
        int(got.get("runs", 1)),
    )


def _solver_label(args: argparse.Namespace) -> str:
    label = "ozomapf" if args.solver == "cbs" else f"ozomapf-{args.solver}"
    if args.suboptimality > 1.0:
        label += f"-w{args.suboptimality:g}"
    if args.objective != "soc":
        label += f"-{args.objective}"
    if args.k_robust:
        label += f"-k{args.k_robust}"
    return label


def run(args: argparse.Namespace) -> int:
    scens = _scenarios(args)
    if args.compare == "pymapf":
        if args.semantics != "standard" or args.objective != "soc" or args.k_robust:
            raise CliError("--compare pymapf: pymapf solves standard semantics, sum of costs, not K-robust only")
        try:
            importlib.import_module("pymapf")
        except ImportError:
            raise CliError("--compare pymapf needs pymapf: pip install pymapf==0.9.0") from None
    label = _solver_label(args)
    rows: list[Row] = []
    for map_path, scen in zip(args.maps, scens, strict=True):
        name = Path(map_path).name
        failures = {label: 0, "pymapf": 0}
        for k in args.agents:
            try:
                ozomapf.load_instance(map_path, scen=scen, agents=k)
            except ozomapf.InputError as e:
                print(f"{name}: stopping at {k} agents: {e.message}", file=sys.stderr)
                break
            print(f"{name}: {k} agents ...", end="", file=sys.stderr, flush=True)
            job = {
                "map": str(map_path),
                "scen": str(scen),
                "agents": k,
                "semantics": args.semantics,
                "time_limit": args.time_limit,
                "solver": args.solver,
                "suboptimality": args.suboptimality,
                "objective": args.objective,
                "k_robust": args.k_robust,
                "memory_limit_mib": args.memory_limit,
                "repeat_under": args.repeat_under,
            }
            solvers = [label] + (["pymapf"] if args.compare and failures["pymapf"] < 2 else [])
            for solver in solvers:
                got = _run_child(job if solver == label else {**job, "solver": "pymapf"})
                row = _row(name, k, solver, got)
                rows.append(row)
                failures[solver] += not row.success
                status = f"soc {row.soc}" if row.success else row.reason
                tag = "" if solver == label else f" {solver}:"
                print(f"{tag} {status}, {row.time_s:.2f} s", end="", file=sys.stderr, flush=True)
            print(file=sys.stderr)
            if failures[label] >= 2:
                print(f"{name}: two failures, ladder stopped", file=sys.stderr)
                break
    _print_table(rows, label)
    if args.csv:
        buf = io.StringIO()
        w = csv.DictWriter(buf, fieldnames=list(Row.__dataclass_fields__), lineterminator="\n")
        w.writeheader()
        for row in rows:
            w.writerow(asdict(row))
        write_output(args.csv, buf.getvalue())
    return EXIT_OK


def _print_table(rows: list[Row], label: str) -> None:
    print(
        f"{'map':24} {'agents':>6} {'solver':>16} {'success':>7} {'time_s':>9} {'soc':>7} {'lb':>7} {'nodes':>9} "
        f"{'mem_mb':>7}"
    )
    for row in rows:
        soc_text = "-" if row.soc is None else str(row.soc)
        print(
            f"{row.map:24} {row.agents:6} {row.solver:>16} {('yes' if row.success else 'no'):>7} {row.time_s:9.6f} "
            f"{soc_text:>7} {row.lower_bound:7} {row.nodes:9} {row.peak_rss_mb:7.1f}"
        )
    ours = [r for r in rows if r.solver == label]
    print(f"{sum(r.success for r in ours)} of {len(ours)} solved")
    theirs = {(r.map, r.agents): r for r in rows if r.solver == "pymapf"}
    if theirs:
        print(f"pymapf: {sum(r.success for r in theirs.values())} of {len(theirs)} solved")
        both = [(r, theirs[(r.map, r.agents)]) for r in ours if (r.map, r.agents) in theirs]
        both = [(a, b) for a, b in both if a.success and b.success]
        if both:
            ratios = [b.time_s / max(a.time_s, 1e-6) for a, b in both]
            same = sum(a.soc == b.soc for a, b in both)
            print(
                f"both solved {len(both)}: pymapf/ozomapf time ratio min {min(ratios):.0f}x, median "
                f"{statistics.median(ratios):.0f}x; equal sum of costs on {same} of {len(both)}"
            )
