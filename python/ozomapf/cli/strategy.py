"""``ozomapf strategy search``: the display profile and plan choice that make the twin's runs
succeed (docs/strategy.md), written as a strategy profile that ``show``, ``export-show``,
``solve``, ``simulate``, ``experiment`` and ``program reflex`` take with ``--profile``. Also the
``--scheduler`` option (Dask) of ``experiment`` and ``strategy search``, and the reading of a
strategy profile's ``[plan_choice]`` for the other commands."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from ozomapf.strategy.profile_file import StrategyProfile

import ozomapf
from ozomapf import Instance, Plan, _core, twin

from .common import (
    EXIT_OK,
    RUNS,
    THREADS,
    CliError,
    add_command,
    add_instance_options,
    int_in,
    load_instance_from_args,
    note,
    positive_float,
    seed_int,
    write_file,
    write_output,
)

EXAMPLES = """
  ozomapf strategy search -o strategy.toml                      the paper's four maps, both semantics
  ozomapf strategy search --trials 60 --seed 5 -o strategy.toml
  ozomapf strategy search swap ordering --runs 32 --trials 20 -o s.toml --scheduler local:2
  ozomapf strategy search --scheduler tcp://10.0.0.5:8786 --trials 200 --runs 64 -o strategy.toml
  ozomapf experiment --profile strategy.toml --runs 100 --seed 7     the strategy, on fresh seeds
  ozomapf program reflex --profile strategy.toml -o reflex.ozocode   the program it was searched with
"""


# -- hooks used by the other commands -------------------------------------------------------------


def add_scheduler_option(g: argparse._ArgumentGroup | argparse.ArgumentParser) -> None:
    g.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        help="run the simulations on Dask: local:N (a local cluster of N processes) or tcp://HOST:PORT "
        "(a running 'dask scheduler'); the same results as without",
    )


def scheduler_runner(address: str | None) -> Any:
    """A Dask runner for ``--scheduler`` (None without one); errors exit 2."""
    if address is None:
        return None
    from ozomapf.twin.dask_runner import DaskRunner, SchedulerError

    try:
        return DaskRunner(address)
    except SchedulerError as e:
        raise CliError(str(e)) from None


def split_profile(text: str, path: str) -> StrategyProfile:
    """A profile file's display part and plan choice (:class:`StrategyProfile`); errors name the file."""
    from ozomapf.strategy.profile_file import StrategyFileError, split

    try:
        return split(text, path)
    except StrategyFileError as e:
        raise CliError(str(e)) from None


def profile_plan_choice(args: argparse.Namespace) -> Any:
    """The ``[plan_choice]`` of the --profile file, None without one."""
    path = getattr(args, "profile", None)
    if path is None:
        return None
    from .common import read_user_text

    return split_profile(read_user_text(path, "display profile"), path).plan_choice


def chosen_plan(args: argparse.Namespace, instance: Instance, semantics: str, solved: Plan) -> Plan:
    """The plan a --profile's plan choice picks among the optimal plans (``solved`` without one)."""
    choice = profile_plan_choice(args)
    if choice is None or choice.neutral:
        return solved
    from ozomapf.strategy.choice import choose_plan

    plan = choose_plan(instance, semantics, choice, time_limit=getattr(args, "time_limit", None))
    if plan is None:
        return solved
    note(f"plan chosen by {args.profile} among the optimal plans")
    return plan


def strategy_plans(
    pairs: list[tuple[str, Instance]], semantics: str, choice: Any, display_toml: str | None, time_limit: float | None
) -> list[Any]:
    """The plans of ``experiment`` under a profile's plan choice (as ``strategy search`` made them)."""
    from ozomapf.strategy.evaluate import load_problems, plans_for

    return plans_for(load_problems(pairs, semantics, time_limit=time_limit), choice, display_toml)


def profile_flash(display_toml: str | None, preset: str | None = None) -> bool:
    """Whether the profile shows the start flash."""
    tiny = Instance(1, 1, [("a1", (0, 0), (0, 0))])
    show = json.loads(_core.compile_show(tiny, Plan([[(0, 0)]]), profile_toml=display_toml, preset=preset))
    return bool(show["profile"]["start"]["flash"])


def profile_program(display_toml: str | None, preset: str | None) -> str | None:
    """The reflex program with the profile's speed table (waiting for the flash when it has one),
    or None where it is the twin's built-in program (the default table)."""
    if display_toml is None and preset is None:
        return None
    flash = profile_flash(display_toml, preset)
    mine: str = _core.reflex_program("ozocode", profile_toml=display_toml, preset=preset, wait_for_flash=flash)
    if mine == _core.reflex_program("ozocode", wait_for_flash=flash):
        return None
    return mine


# -- strategy search ------------------------------------------------------------------------------


def _instances(args: argparse.Namespace, specs: list[str]) -> list[tuple[str, Instance]]:
    out = []
    for spec in specs:
        instance = load_instance_from_args(args, spec)
        base = spec if spec in ozomapf.builtin_names() else instance.title or Path(spec).stem
        out.append((base, instance))
    return out


class _Bar:
    """tqdm over the trials, on stderr."""

    def __init__(self, total: int) -> None:
        from tqdm import tqdm  # type: ignore[import-untyped]

        self.bar = tqdm(total=total, unit="trial", file=sys.stderr, dynamic_ncols=True, leave=True)

    def __call__(self, done: Any, result: Any) -> None:
        best = result.best
        self.bar.set_postfix_str(f"last {done.rate:.3f}, best {best.rate:.3f} (trial {best.number})")
        self.bar.update(1)

    def close(self) -> None:
        self.bar.close()


def _search_rate(result: Any, number: int) -> str:
    t = next(t for t in result.trials if t.number == number)
    return f"{t.successes}/{t.runs}"


def run_search(args: argparse.Namespace) -> int:
    from ozomapf.strategy import evaluate as ev
    from ozomapf.strategy.plot import plot_search
    from ozomapf.strategy.profile_file import to_toml
    from ozomapf.strategy.robustness import PROTOTYPE_MAPS, report
    from ozomapf.strategy.search import confirm, search
    from ozomapf.twin.dask_runner import make_runner
    from ozomapf.twin.experiment import default_threads
    from ozomapf.twin.plans import PAPER_MAPS
    from ozomapf.twin.tables import format_table

    try:
        noise = twin.resolve_noise(args.noise)
    except ValueError as e:
        raise CliError(str(e)) from None
    specs: list[str] = args.instances or list(PAPER_MAPS)
    note("solving: the optimal plans of each instance ...")
    searched = ev.load_problems(_instances(args, specs), args.semantics, time_limit=args.time_limit)
    unseen_specs = [] if args.no_report else [m for m in PROTOTYPE_MAPS if m not in specs]
    unseen = ev.load_problems(_instances(args, unseen_specs), args.semantics, time_limit=args.time_limit)
    for p in searched:
        note(f"  {ozomapf.twin.plan_name(p.base, p.semantics)}: {len(p.cands)} optimal plans, cost {p.optimum}")
    runner = scheduler_runner(args.scheduler) or make_runner(None, args.threads or default_threads())
    note(f"{args.trials} trials x {args.runs} runs per plan, seed {args.seed}, noise {noise.label}, on {runner.label}")
    bar = _Bar(args.trials)
    try:
        result = search(
            searched,
            trials=args.trials,
            runs=args.runs,
            seed=args.seed,
            noise_toml=noise.toml,
            runner=runner,
            on_trial=bar,
        )
        bar.close()
        if args.confirm > 0:
            note(f"confirming the {args.confirm} leading trials ({args.confirm_runs} runs per plan, fresh seeds):")
            confirm(
                result,
                searched,
                top=args.confirm,
                runs=args.confirm_runs,
                seed=args.seed,
                noise_toml=noise.toml,
                runner=runner,
                on_trial=lambda t: note(
                    f"  trial {t.number}: {t.successes}/{t.runs} (search: {_search_rate(result, t.number)})"
                ),
            )
        best = result.best
        lines = []
        if not args.no_report:
            note(f"robustness of trial {best.number} ({args.report_runs} runs per plan, fresh seeds):")
            lines = report(
                best.strategy,
                searched,
                unseen,
                runs=args.report_runs,
                seed=args.seed,
                noise_toml=noise.toml,
                runner=runner,
                on_line=lambda line: note("  " + line.text()),
            )
    finally:
        runner.close()
    made = (
        f"ozomapf {ozomapf.__version__} strategy search {' '.join(specs)} --semantics {args.semantics} "
        f"--trials {args.trials} --runs {args.runs} --seed {args.seed} --noise {noise.label}"
    )
    shown = result.best_shown
    table = format_table(shown.evaluation.rows()) if shown.evaluation is not None else ""
    header = [
        made,
        f"best: trial {best.number} of {len(result.trials)}, {best.successes}/{best.runs} runs successful"
        + (f"; confirmed {shown.successes}/{shown.runs} on fresh seeds (its table below)" if shown is not best else ""),
        "(a display profile, docs/profile.md, with the plan choice of docs/strategy.md)",
        "",
        *table.rstrip("\n").split("\n"),
    ]
    if lines:
        header += ["", "robustness (successes/runs, %, 95 % Wilson interval):", *[line.text() for line in lines]]
    text = to_toml(best.strategy.profile(), best.strategy.plan_choice(), "\n".join(header))
    write_output(args.output, text)
    sys.stderr.write(f"# best: trial {best.number}, {shown.successes}/{shown.runs}\n{table}")
    plot = None if args.no_plot else Path(args.plot) if args.plot else Path(args.output).with_suffix(".png")
    if plot is not None and args.output != "-":
        try:
            plot_search(result, plot, footnote=made)
        except OSError as e:
            raise CliError(f"{plot}: {e.strerror or e}") from None
        note(f"wrote {plot}")
    if args.json is not None:
        doc = {
            "schema": "ozomapf.strategy-search/1",
            "command": made,
            "trials": [
                {
                    "number": t.number,
                    "successes": t.successes,
                    "runs": t.runs,
                    "params": t.strategy.params,
                    **({"error": t.error} if t.error else {}),
                }
                for t in result.trials
            ],
            "best": best.number,
            "confirmed": {str(n): {"successes": t.successes, "runs": t.runs} for n, t in result.confirmed.items()},
            "best_rows": [r.to_json() for r in best.evaluation.rows()] if best.evaluation else [],
            "robustness": [line.to_json() for line in lines],
        }
        if args.json == "-":
            write_output("-", json.dumps(doc, indent=1))
        else:
            write_file(args.json, json.dumps(doc, indent=1) + "\n")
    return EXIT_OK


def register(subparsers: Any) -> None:
    p = add_command(
        subparsers,
        "strategy",
        help="search the display profile and plan choice that make the twin's runs succeed",
        description="Strategy search (docs/strategy.md).",
        examples=EXAMPLES,
    )
    sub = p.add_subparsers(dest="strategy_command", metavar="KIND", required=True)
    s = add_command(
        sub,
        "search",
        help="search display profiles and plan choices with Optuna; write the best as a profile",
        description="Searches the display profile's keys (step and trail time, the colour-to-speed table of the "
        "reflex program, bars, the U-turn code, where a wait on a turn is drawn, the start flash) and the choice "
        "among plans of equal (optimal) cost, for the highest success in the digital twin. Optuna's TPE sampler "
        "seeded by --seed proposes one strategy per trial (the first: the defaults); each plan is run --runs "
        "times per trial, run r of plan P in trial T seeded by (--seed, T, P, r): the same result on any "
        "number of threads and on Dask. Writes the best strategy as a profile TOML (-o), a plot, and the "
        "best strategy's robustness: default noise, each noise strength x1.5, the prototype maps not searched.",
        examples=EXAMPLES,
    )
    s.add_argument("instances", nargs="*", metavar="INSTANCE", help="instances (default: snake rotation swap ordering)")
    add_instance_options(s, instance=False)
    s.add_argument("--semantics", choices=("both", *ozomapf.SEMANTICS), default="both", help="which plans")
    s.add_argument("--trials", type=RUNS, default=60, help="strategies tried")
    s.add_argument("--runs", type=RUNS, default=64, help="runs per plan and trial")
    s.add_argument("--seed", type=seed_int, default=0, help="seed of the sampler and of the runs")
    s.add_argument("--noise", metavar="off|default|FILE", default="default", help="the noise searched under")
    s.add_argument("--time-limit", metavar="S", type=positive_float, default=60.0, help="solver time limit (s)")
    s.add_argument("--threads", type=THREADS, help="threads without --scheduler (default: all cores)")
    add_scheduler_option(s)
    s.add_argument("-o", "--output", metavar="FILE", required=True, help="the strategy profile (TOML; - for stdout)")
    s.add_argument("--plot", metavar="FILE.png", help="the plot (default: beside -o with .png)")
    s.add_argument("--no-plot", action="store_true", help="write no plot")
    s.add_argument("--json", metavar="FILE", help="every trial and the report as JSON")
    s.add_argument(
        "--confirm",
        type=int_in(0, 1000),
        default=5,
        help="leading trials run again on fresh seeds; the best of them wins",
    )
    s.add_argument("--confirm-runs", type=RUNS, default=100, help="runs per plan of each confirmation")
    s.add_argument("--report-runs", type=RUNS, default=32, help="runs per plan of each robustness line")
    s.add_argument("--no-report", action="store_true", help="skip the robustness report")
    s.set_defaults(run=run_search)
