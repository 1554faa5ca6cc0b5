"""``ozomapf solve``: an optimal plan for an instance."""

from __future__ import annotations

import argparse
from typing import Any

import ozomapf

from . import program as rotations
from .bench import add_solver_options, solve_instance
from .common import (
    EXIT_FAIL,
    EXIT_OK,
    CliError,
    add_command,
    add_instance_options,
    add_semantics_option,
    load_instance_from_args,
    note,
    seconds,
    seed_int,
    write_output,
)

EXAMPLES = """
  ozomapf solve snake                                  plan of the built-in 'snake' as JSON on stdout
  ozomapf solve snake --semantics m2u -o snake.json    move-to-unoccupied, written to a file
  ozomapf solve maps/10x2_6a_snake.ozomap --format lacam
  ozomapf solve empty-8-8.map --scen empty-8-8-even-1.scen --agents 8 --time-limit 30
  ozomapf solve board.ozomap --size 10x2               an .ozomap whose name does not carry its size
  ozomapf solve ordering --rotations --start-heading up  with headings: forward, turn left/right, wait
  ozomapf solve random-32-32-20.map --scen random-32-32-20-even-1.scen --agents 100 --suboptimality 1.2
  ozomapf solve snake --objective makespan             minimise the makespan instead of the sum of costs
  ozomapf solve board.toml --solver sat               force MDD-SAT (--solver cbs forces CBS)
  ozomapf solve snake --k-robust 1                     no tile entered within 1 step after another robot left
"""


class InternalError(RuntimeError):
    """The solver returned a plan that the validator rejects: a bug, never a user's fault."""


def register(subparsers: Any) -> None:
    p = add_command(
        subparsers,
        "solve",
        help="find an optimal plan (minimum sum of costs) for an instance",
        description="Finds an optimal plan (minimum sum of costs) with conflict-based search or, on maps of at most 64 "
        "free tiles with three or more robots where CBS does not finish soon, MDD-SAT (--solver auto, the default), "
        "validates it, and "
        "writes it to stdout or -o FILE; a one-line summary goes to stderr. When no plan is found nothing is "
        "written and the command exits 1 with the reason.",
        examples=EXAMPLES,
    )
    add_instance_options(p)
    add_semantics_option(p)
    p.add_argument("--time-limit", metavar="S", type=seconds, help="give up after S seconds (default: no limit)")
    p.add_argument("--seed", metavar="N", type=seed_int, default=0, help="breaks ties where the solver randomises")
    p.add_argument("--format", choices=ozomapf.plan_format_names(), default="json", help="plan format to write")
    p.add_argument(
        "--profile",
        metavar="FILE",
        help="a strategy profile (docs/strategy.md): its [plan_choice] picks among the optimal plans",
    )
    p.add_argument(
        "--rotations",
        action="store_true",
        help="agents have a heading; each step is forward, turn left, turn right or wait (plan JSON schema 2)",
    )
    p.add_argument(
        "--start-heading",
        metavar="H",
        help="with --rotations: right/down/left/up for every agent, or one per agent 'right,up,...' "
        "(default: the solver picks each agent's best)",
    )
    add_solver_options(p, default_solver="auto")
    p.add_argument("-o", "--output", metavar="FILE", help="write the plan to FILE (atomically) instead of stdout")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    instance = load_instance_from_args(args)
    if args.start_heading is not None and not args.rotations:
        raise CliError("--start-heading needs --rotations")
    solver_options = (
        args.solver not in ("cbs", "auto") or args.suboptimality != 1.0 or args.objective != "soc" or args.k_robust
    )
    if args.rotations and solver_options:
        raise CliError("--rotations takes none of --solver, --suboptimality, --objective, --k-robust")
    if args.rotations:
        result = rotations.solve_with_rotations(
            instance, args.semantics, args.start_heading, time_limit=args.time_limit, seed=args.seed
        )
    else:
        result = solve_instance(
            instance,
            args.semantics,
            args.time_limit,
            seed=args.seed,
            solver=args.solver,
            suboptimality=args.suboptimality,
            objective=args.objective,
            k_robust=args.k_robust,
            memory_limit_mib=args.memory_limit,
        )
    stats = result.stats
    if result.plan is None:
        assert result.no_plan is not None
        note(f"ozomapf: no plan found for {args.instance} ({args.semantics}): {result.no_plan.message}")
        return EXIT_FAIL
    if args.rotations:
        check = rotations.validate_with_rotations(instance, result.plan, args.semantics, args.start_heading)
    else:
        check = ozomapf.validate(instance, result.plan, semantics=args.semantics, k_robust=args.k_robust)
    if not check.ok:
        assert check.violation is not None
        raise InternalError(
            f"the solver's plan for {args.instance} fails validation ({check.violation.message}); "
            "this is a bug in ozomapf, please report it"
        )
    plan = result.plan
    if args.profile is not None:
        if args.rotations or solver_options:
            raise CliError("--profile takes none of --rotations, --solver, --suboptimality, --objective, --k-robust")
        from .strategy import chosen_plan

        plan = chosen_plan(args, instance, args.semantics, plan)
        check = ozomapf.validate(instance, plan, semantics=args.semantics)
        if not check.ok:
            assert check.violation is not None
            raise InternalError(f"the chosen plan fails validation ({check.violation.message})")
    text = ozomapf.write_plan(plan, instance, args.format)
    write_output(args.output, text)
    solver = result.plan.solver
    name = solver["name"] if solver else "solver"
    where = f" -> {args.output}" if args.output and args.output != "-" else ""
    bound = f", lower bound {result.lower_bound} (w = {args.suboptimality:g})" if args.suboptimality > 1.0 else ""
    if solver and solver["stats"].get("optimal") is False:
        s = solver["stats"]
        bound = (
            f", not proven optimal, lower bound {s.get('lower_bound', 0)}, first plan {s.get('first_cost')} "
            f"after {s.get('first_plan_s', 0.0):.3f} s"
        )
    note(
        f"{name} ({args.semantics}): {len(instance.agents)} agents, sum-of-costs {check.soc}, "
        f"makespan {check.makespan}, {stats.get('time_s', 0.0):.3f} s, {stats.get('expanded', 0)} nodes"
        f"{bound}{where}"
    )
    return EXIT_OK
