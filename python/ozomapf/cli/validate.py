"""``ozomapf validate``: checks a plan with the core's validator (heading-aware for a plan with headings)."""

from __future__ import annotations

import argparse
import json
from typing import Any

import ozomapf

from .common import (
    EXIT_FAIL,
    EXIT_OK,
    K_ROBUST,
    CliError,
    add_command,
    add_instance_options,
    add_semantics_option,
    load_with_plan,
    resolve_semantics,
)

EXAMPLES = """
  ozomapf validate snake plan.txt                        a plan (any format) for the built-in 'snake'
  ozomapf validate plan.json                             an ozomapf JSON plan embeds its instance
  ozomapf validate rot.json                              a plan from 'solve --rotations': checked with rotations
  ozomapf validate maps/8x3_6a_swap.ozomap plan.txt --semantics m2u
  ozomapf validate empty-8-8.map plan.txt --scen empty-8-8-even-1.scen --agents 8
  ozomapf validate snake --plan plan.txt --json          the verdict as JSON
"""


def register(subparsers: Any) -> None:
    p = add_command(
        subparsers,
        "validate",
        help="check a plan: sum-of-costs and makespan, or its first violation",
        description="Checks a plan against its instance and prints 'ok: sum-of-costs N, makespan M' or the first "
        "violation (earliest time first). A plan with headings (ozomapf.plan/2, from 'solve --rotations') is "
        "checked with rotations: one heading per position, each step forward, a 90-degree turn or a wait. "
        "The semantics is --semantics if given (it wins over what the plan "
        "states, with a warning when they differ), else the plan's stated semantics, else standard. "
        "Exit 0 valid, 1 not valid, 2 unreadable input.",
        examples=EXAMPLES,
    )
    p.add_argument(
        "paths",
        nargs="+",
        metavar="[INSTANCE] PLAN",
        help="the instance (optional for an ozomapf JSON plan, which embeds it) and the plan file",
    )
    add_instance_options(p, instance=False, plan_option=True)
    add_semantics_option(p, default=None, help="standard or m2u (default: what the plan states, else standard)")
    p.add_argument(
        "--k-robust",
        metavar="K",
        type=K_ROBUST,
        default=0,
        help="also require K-robustness: no agent enters a tile within K steps after another left it",
    )
    p.add_argument("--json", action="store_true", help="print the verdict as JSON")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    paths: list[str] = args.paths
    if len(paths) > 2:
        raise CliError(f"expected [INSTANCE] PLAN, got {len(paths)} paths")
    if args.plan is not None:
        if len(paths) != 1:
            raise CliError("give the plan either as PLAN or as --plan FILE, not both")
        instance_spec, plan_path = paths[0], args.plan
    elif len(paths) == 2:
        instance_spec, plan_path = paths[0], paths[1]
    else:
        instance_spec, plan_path = None, paths[0]
    loaded = load_with_plan(args, instance_spec, plan_path)
    assert loaded.plan is not None
    semantics = resolve_semantics(args.semantics, loaded.plan, plan_path)
    verdict = ozomapf.validate(loaded.instance, loaded.plan, semantics=semantics, k_robust=args.k_robust)
    if args.json:
        out = verdict.to_json()
        out.update(plan=plan_path, plan_format=loaded.plan_format, k_robust=args.k_robust)
        print(json.dumps(out, indent=2))
    elif verdict.ok:
        robust = f", {args.k_robust}-robust" if args.k_robust else ""
        rotations = ", with rotations" if verdict.rotations else ""
        print(f"ok: sum-of-costs {verdict.soc}, makespan {verdict.makespan} ({semantics}{robust}{rotations})")
        for n in verdict.notes:
            print(f"note: {n} (the validator's word stands)")
    else:
        assert verdict.violation is not None
        v = verdict.violation
        rotations = ", with rotations" if verdict.rotations else ""
        print(f"not valid ({semantics}{rotations}): {v.message} [{v.kind}]")
    return EXIT_OK if verdict.ok else EXIT_FAIL
