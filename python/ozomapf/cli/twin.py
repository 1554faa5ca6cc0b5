"""The digital twin's commands: ``simulate`` (one run, its outcome and a replay on the display
page), ``experiment`` (Monte Carlo over plans: the paper's Table 4 and a plot), ``record`` (a
physical run's outcome into the run log) and ``report`` (the run log as Table 4)."""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import ozomapf
from ozomapf import runlog, twin
from ozomapf.twin import closed_loop
from ozomapf.twin.experiment import default_threads
from ozomapf.twin.plans import PAPER_MAPS, PlanSpec, compile_plan, plan_name, show_facts
from ozomapf.twin.replay import show_with_replay

from . import arena
from .closed_loop import run_experiment_cli
from .common import (
    EXIT_FAIL,
    EXIT_OK,
    FPS,
    PX_PER_MM,
    RUNS,
    THREADS,
    CliError,
    add_command,
    add_instance_options,
    load_instance_from_args,
    load_with_plan,
    non_negative_int,
    note,
    plan_or_solve,
    port_int,
    positive_float,
    preset_name,
    profile_text,
    read_user_text,
    seed_int,
    warn,
    write_output,
)
from .display import DEFAULT_PORT
from .strategy import add_scheduler_option, profile_plan_choice, profile_program, scheduler_runner, strategy_plans

SIMULATE_EXAMPLES = """
  ozomapf simulate snake                               one run of the solved 'snake' with the default noise
  ozomapf simulate snake --semantics m2u --seed 3 --run-index 17
  ozomapf simulate swap --noise off                    the noise-free twin
  ozomapf simulate plan.json --noise my-noise.toml --program my.ozocode --json run.json
  ozomapf simulate ordering --replay                   the display page replays the simulated robots
  ozomapf simulate ordering --video run.mp4            film the replay (needs Chromium)
"""

EXPERIMENT_EXAMPLES = """
  ozomapf experiment                                   the paper's four maps, both semantics, 32 runs each
  ozomapf experiment --json results.json               also results.png (success rates, 95 % intervals)
  ozomapf experiment swap ordering --semantics m2u --runs 100 --seed 7 --threads 2
  ozomapf experiment --noise off --plot off.png
  ozomapf experiment --runlog                          also store every run in the run log
"""

RECORD_EXAMPLES = """
  ozomapf record snake --success
  ozomapf record swap_m2u --fail --robot a3 --class collision --note "bumped at the corner"
  ozomapf record show.json --fail --robot a1 --class incorrect_detection --runlog lab.sqlite3
  ozomapf record ordering_m2u --success --uturn-codes 1 --uturn-missed 0 --turn-waits 2 --turn-waits-wrong 1
"""

#: The longest --note a physical run takes.
MAX_NOTE_CHARS = 10_000

REPORT_EXAMPLES = """
  ozomapf report                                       physical and simulated runs side by side
  ozomapf report --kind physical --json physical.json
"""


# -- shared options -------------------------------------------------------------------------------


def _add_profile_options(g: argparse._ArgumentGroup) -> None:
    g.add_argument("--profile", metavar="FILE", help="a display profile (TOML, see docs/profile.md)")
    g.add_argument("--preset", metavar="NAME", type=preset_name, help="preset: prototype, large, xlarge, manual, paper")
    g.add_argument("--time-limit", metavar="S", type=positive_float, default=60.0, help="when solving: time limit (s)")


def _add_sim_options(p: argparse.ArgumentParser) -> argparse._ArgumentGroup:
    g = p.add_argument_group("simulation options")
    g.add_argument("--seed", type=seed_int, default=0, help="seed of the noise")
    g.add_argument(
        "--noise",
        metavar="off|default|FILE",
        default="default",
        help="noise preset (off, default) or a TOML file of noise sources (docs/twin.md)",
    )
    g.add_argument(
        "--program",
        metavar="FILE",
        help="a program for every robot: an .ozocode file, or its Python form for ozobot-evo (run through "
        "that library where scripts/evo-env made its Python 3.13 environment, else the twin's stand-in of it) "
        "(default: the reflex program)",
    )
    g.add_argument(
        "--closed-loop",
        action="store_true",
        help="closed loop: a simulated camera sees the robots and the monitor holds each robot's segment by the "
        "plan's dependencies (docs/closed-loop.md)",
    )
    g.add_argument(
        "--camera",
        metavar="ideal|FILE.toml",
        help="with --closed-loop: the camera's error model (TOML, docs/closed-loop.md) or ideal (the true poses); "
        "default: the default error model",
    )
    return g


def _camera(args: argparse.Namespace) -> closed_loop.CameraSpec | None:
    """The camera of --closed-loop (None: open loop); --camera without it is an error."""
    if not args.closed_loop:
        if args.camera is not None:
            raise CliError("--camera needs --closed-loop")
        return None
    try:
        return closed_loop.resolve_camera(args.camera)
    except ValueError as e:
        raise CliError(str(e)) from None


def _one_screen(plans: list[PlanSpec]) -> None:
    """The closed loop runs on one screen (its monitor knows no layout yet)."""
    if any(p.layout_json is not None for p in plans):
        raise CliError("--closed-loop runs on one screen: it does not take --screens or --layout yet")


def _add_runlog_option(g: argparse._ArgumentGroup | argparse.ArgumentParser, *, optional: bool) -> None:
    where = runlog.default_path()
    if optional:
        g.add_argument(
            "--runlog",
            nargs="?",
            const="",
            metavar="FILE",
            help=f"also store every run in a run log (SQLite; without FILE: {where})",
        )
    else:
        g.add_argument("--runlog", metavar="FILE", help=f"the run log (SQLite; default: {where})")


def _runlog_path(value: str | None) -> Path:
    return Path(value) if value else runlog.default_path()


def _noise(args: argparse.Namespace) -> twin.NoiseSpec:
    try:
        return twin.resolve_noise(args.noise)
    except ValueError as e:
        raise CliError(str(e)) from None


def _program(args: argparse.Namespace) -> str | None:
    if args.program is None:
        return profile_program(profile_text(args), args.preset)  # a profile's own speed table
    return read_user_text(args.program, "program (an .ozocode XML file or Python)")


def _sim_error(e: Exception) -> CliError:
    if isinstance(e, twin.TwinUnavailable):
        return CliError(str(e))
    return CliError(f"simulation: {e}")


def _instance_base(spec: str, instance: ozomapf.Instance) -> str:
    """An instance's name in plan names: a built-in's name, else its title (as the display page
    names a show's plan), else its file stem."""
    if spec in ozomapf.builtin_names():
        return spec
    return instance.title or Path(spec).stem


# -- simulate -------------------------------------------------------------------------------------


def _with_arena(args: argparse.Namespace, plan: PlanSpec) -> PlanSpec:
    """The plan on the arena the options name (--screens, --layout; docs/arena.md), with the
    stretches of its paths over gaps warned of."""
    if plan.no_plan is not None:
        return plan
    layout = arena.arena_layout(args, plan.show_json)
    if layout is None:
        return plan
    arena.warn_crossings(arena.gap_crossings(plan.show_json, layout))
    return dataclasses.replace(plan, layout_json=json.dumps(layout.to_json()))


def _one_plan(args: argparse.Namespace) -> PlanSpec:
    """The plan the options name (solved when none is given), validated and compiled."""
    chosen = plan_or_solve(args)
    instance, plan, semantics = chosen.instance, chosen.plan, chosen.semantics
    instance_spec, plan_path = chosen.instance_spec, chosen.plan_path
    verdict = ozomapf.validate(instance, plan, semantics=semantics)
    if not verdict.ok:
        assert verdict.violation is not None
        raise CliError(f"the plan is not valid ({semantics}): {verdict.violation.message}", EXIT_FAIL)
    base = _instance_base(instance_spec or str(plan_path), instance)
    show_json = compile_plan(instance, plan, semantics, profile_toml=profile_text(args), preset=args.preset)
    digest, names = show_facts(show_json)
    return PlanSpec(plan_name(base, semantics), base, semantics, show_json, digest, names)


def _record_of(
    plan: PlanSpec, run: twin.RunResult, noise: twin.NoiseSpec, program: str | None, seed: int
) -> runlog.RunRecord:
    f = run.failure
    return runlog.RunRecord(
        plan=plan.name,
        plan_digest=plan.digest,
        kind="simulated",
        outcome="success" if f is None else "failure",
        failure_class=None if f is None else f.failure_class,
        robot=None if f is None else f.robot_name,
        seed=seed,
        noise=noise.label,
        program=program,
        run_index=run.run_index,
        t_s=None if f is None else f.t_s,
        x_mm=None if f is None else f.x_mm,
        y_mm=None if f is None else f.y_mm,
        detail=None if f is None else f.detail,
    )


def _open_runlog(path: Path) -> runlog.RunLog:
    """The run log at ``path``, opened (made where it does not exist): a path that cannot hold
    one is an error before any work is done."""
    try:
        return runlog.RunLog(path)
    except runlog.RunLogError as e:
        raise CliError(str(e)) from None


def _check_runlog(value: str | None) -> Path | None:
    """The run log --runlog names (None without --runlog), checked by opening it."""
    if value is None:
        return None
    path = _runlog_path(value)
    _open_runlog(path).close()
    return path


def run_simulate(args: argparse.Namespace) -> int:
    noise = _noise(args)
    program = _program(args)
    log_path = _check_runlog(args.runlog)
    camera = _camera(args)
    plan = _with_arena(args, _one_plan(args))
    t0 = time.monotonic()
    traced = args.replay or args.json is not None or args.video is not None
    if camera is not None:
        _one_screen([plan])
    run = {"program": program, "noise": noise, "seed": args.seed, "run_index": args.run_index, "trace": traced}
    try:
        if camera is not None:
            result = closed_loop.simulate_closed_loop(plan.show_json, camera=camera, **run)
        else:
            result = twin.simulate(
                plan.show_json, program_name=args.program or "program", layout_json=plan.layout_json, **run
            )
    except (twin.TwinUnavailable, ValueError) as e:
        raise _sim_error(e) from None
    if camera is not None:
        note(closed_loop.describe_run(result.raw, camera))
    elapsed = time.monotonic() - t0
    made = (
        f"{plan.name}, seed {args.seed}, run {args.run_index}, noise {noise.label}, "
        f"program {args.program or 'reflex'}, ozomapf {ozomapf.__version__}"
    )
    if result.failure is None:
        print(f"success: all {len(plan.robot_names)} robots reached their goals ({made})")
    else:
        print(f"failure: {result.failure.describe()} ({made})")
    note(f"simulated in {elapsed:.2f} s")
    if result.program_runtime is not None:
        note(f"the Python program ran through {result.program_runtime}")
    if args.json is not None:
        doc = {
            "schema": "ozomapf.simulation/1",
            "plan": plan.name,
            "plan_digest": plan.digest,
            "semantics": plan.semantics,
            "seed": args.seed,
            "run_index": args.run_index,
            "noise": noise.label,
            "noise_toml": noise.toml,
            "program": args.program or "reflex (built in)",
            "ozomapf_version": ozomapf.__version__,
            "outcome": result.outcome_json(),
            "result": result.raw,
        }
        write_output(args.json, json.dumps(doc, indent=1) + "\n")
    if log_path is not None:
        with _open_runlog(log_path) as log:
            log.add(_record_of(plan, result, noise, args.program, args.seed))
        note(f"stored in the run log {log_path}")
    if args.video is not None:
        _film(args, show_with_replay(plan.show_json, result, noise=noise.label, program=args.program))
    if args.replay:
        from ozomapf.server import ServerError, serve

        show = show_with_replay(plan.show_json, result, noise=noise.label, program=args.program)
        try:
            serve(show, host=args.host, port=args.port, open_browser=not args.no_browser)
        except ServerError as e:
            raise CliError(str(e)) from None
    return EXIT_OK if result.failure is None else EXIT_FAIL


def _film(args: argparse.Namespace, show_json: str) -> None:
    """The display page with the replay, filmed by ozomapf.render (headless Chromium)."""
    from ozomapf import render

    out = Path(args.video)
    if out.suffix.lower() not in (".mp4", ".gif"):
        raise CliError(f"{out}: the video must be .mp4 or .gif")
    if render.find_chromium() is None:
        raise CliError(render.CHROMIUM_HELP)
    try:
        frames = render.render_video(show_json, out, fps=args.fps, px_per_mm=args.px_per_mm)
    except render.RenderError as e:
        raise CliError(str(e)) from None
    note(f"wrote {out} ({frames} frames at {args.fps:g} fps)")


# -- experiment -----------------------------------------------------------------------------------


class _Progress:
    """A progress bar per plan on stderr: redrawn in place on a terminal, one line per plan
    (when it ends) otherwise."""

    def __init__(self) -> None:
        self.tty = sys.stderr.isatty()
        self.t0 = 0.0

    def __call__(self, plan: PlanSpec, k: int, plans: int, done: int, runs: int) -> None:
        width = 24
        label = f"[{k + 1}/{plans}] {plan.label:<22}"
        if plan.no_plan is not None:
            sys.stderr.write(f"{label} no plan: {plan.no_plan}\n")
            return
        if done == 0:
            self.t0 = time.monotonic()
        if not self.tty and done < runs:
            return
        filled = round(width * done / runs)
        bar = "#" * filled + "." * (width - filled)
        end = "\n" if done == runs else ""
        start = "\r" if self.tty else ""
        sys.stderr.write(f"{start}{label} [{bar}] {done}/{runs} runs, {time.monotonic() - self.t0:.1f} s{end}")
        sys.stderr.flush()


def _experiment_plans(args: argparse.Namespace) -> list[PlanSpec]:
    specs: list[str] = args.instances or list(PAPER_MAPS)
    profile_toml = profile_text(args)
    plans: list[PlanSpec] = []
    pairs: list[tuple[str, ozomapf.Instance]] = []

    choice = profile_plan_choice(args)

    def flush() -> None:
        if choice is not None and not choice.neutral:
            plans.extend(strategy_plans(pairs, args.semantics, choice, profile_toml, args.time_limit))
        else:
            plans.extend(
                twin.build_plans(
                    pairs, args.semantics, profile_toml=profile_toml, preset=args.preset, time_limit=args.time_limit
                )
            )
        pairs.clear()

    for spec in specs:
        if spec.lower().endswith(".json") and Path(spec).is_file():
            # An ozomapf JSON plan: that plan alone, under its stated semantics.
            flush()
            loaded = load_with_plan(args, None, spec)
            assert loaded.plan is not None
            sem = args.semantics if args.semantics != "both" else (loaded.plan.semantics or "standard")
            verdict = ozomapf.validate(loaded.instance, loaded.plan, semantics=sem)
            if not verdict.ok:
                assert verdict.violation is not None
                raise CliError(f"{spec}: the plan is not valid ({sem}): {verdict.violation.message}", EXIT_FAIL)
            show_json = compile_plan(loaded.instance, loaded.plan, sem, profile_toml=profile_toml, preset=args.preset)
            digest, names = show_facts(show_json)
            base = _instance_base(spec, loaded.instance)
            plans.append(PlanSpec(plan_name(base, sem), base, sem, show_json, digest, names))
            continue
        instance = load_instance_from_args(args, spec)
        pairs.append((_instance_base(spec, instance), instance))
    flush()
    return plans


def _default_plot(args: argparse.Namespace) -> Path | None:
    if args.no_plot:
        return None
    if args.plot is not None:
        return Path(args.plot)
    if args.json is not None and args.json != "-":
        return Path(args.json).with_suffix(".png")
    return Path("experiment.png")


def run_experiment_cmd(args: argparse.Namespace) -> int:
    noise = _noise(args)
    program = _program(args)
    plot_path = _default_plot(args)
    log_path = _check_runlog(args.runlog)
    note("solving and compiling the plans ...")
    plans = [_with_arena(args, p) for p in _experiment_plans(args)]
    note(
        f"{len(plans)} plans x {args.runs} runs, seed {args.seed}, noise {noise.label}, "
        f"threads {args.threads or default_threads()}"
    )
    from ozomapf.twin.evo_library import runtime_name
    from ozomapf.twin.run import is_python_program

    if program is not None and is_python_program(program):
        note(f"the Python program runs through {runtime_name()}")
    if args.program is None and program is not None:
        note(f"the robots run the reflex program with the speed table of {args.profile}")
    runner = scheduler_runner(args.scheduler)
    camera = _camera(args)
    if camera is not None:
        _one_screen(plans)
        return run_experiment_cli(args, plans, noise, program, camera, plot_path)
    try:
        result = twin.run_experiment(
            plans,
            runs=args.runs,
            seed=args.seed,
            noise=noise,
            program_ozocode=program,
            program_label=args.program or (f"reflex, speeds of {args.profile}" if program is not None else None),
            threads=args.threads,
            progress=_Progress(),
            runner=runner,
        )
    except (twin.TwinUnavailable, ValueError) as e:
        raise _sim_error(e) from None
    finally:
        if runner is not None:
            runner.close()
    rows = result.rows()
    made = (
        f"ozomapf {ozomapf.__version__}, seed {args.seed}, noise {noise.label}, "
        f"program {args.program or 'reflex'}, {args.runs} runs per plan"
    )
    sys.stdout.write(f"# {made}\n")
    sys.stdout.write(twin.format_table(rows))
    sys.stdout.flush()
    doc = result.to_json()
    if args.json is not None:
        write_output(args.json, json.dumps(doc, indent=1) + "\n")
    if plot_path is not None:
        from ozomapf.twin.plot import plot_success

        try:
            plot_success(rows, plot_path, title="simulated runs: success rate per plan", footnote=made)
        except OSError as e:
            raise CliError(f"{plot_path}: {e.strerror or e}") from None
        note(f"wrote {plot_path}")
    if log_path is not None:
        path = log_path
        with _open_runlog(path) as log:
            stored = 0
            for pr in result.plans:
                records = [
                    _record_of(pr.plan, twin.RunResult(args.seed, i, f), noise, args.program, args.seed)
                    for i, f in enumerate(pr.failures)
                ]
                stored += len(log.add_many(records))
        note(f"stored {stored} simulated runs in the run log {path}")
    return EXIT_OK


# -- record and report ----------------------------------------------------------------------------


def _strip_semantics(name: str) -> tuple[str, str]:
    for sem in ozomapf.SEMANTICS:
        if name.endswith(f"_{sem}"):
            return name[: -len(sem) - 1], sem
    return name, "standard"


@dataclass
class RecordedPlan:
    """The plan a physical run is recorded under: its name, digest, robots and show (JSON)."""

    name: str
    digest: str | None
    robots: list[str]
    show_json: str | None = None


def resolve_plan_name(text: str, args: argparse.Namespace) -> RecordedPlan:
    """A plan's name, digest and robots from a show JSON, an ozomapf JSON plan, an instance file
    (solved) or a name ``MAP`` / ``MAP_m2u`` of a built-in or an instance file (solved under that
    semantics, as ``experiment`` and ``show`` solve it). Anything else is refused (exit 2)."""
    path = Path(text)
    if path.is_dir():
        raise CliError(f"{text}: is a folder, not a plan, show or instance file")
    if path.is_file():
        if path.suffix.lower() == ".json":
            doc = _read_json(text)
            if isinstance(doc, dict) and doc.get("schema") == "ozomapf.show/1":
                return _show_plan(text, doc)
            loaded = load_with_plan(args, None, text)
            assert loaded.plan is not None
            sem = args.semantics or loaded.plan.semantics or "standard"
            show = compile_plan(loaded.instance, loaded.plan, sem, allow_invalid=True)
            digest, names = show_facts(show)
            return RecordedPlan(plan_name(_instance_base(text, loaded.instance), sem), digest, names, show)
        return _solved_name(text, args.semantics or "standard", args)
    base, sem = _strip_semantics(text)
    if base in ozomapf.builtin_names() or Path(base).is_file():
        return _solved_name(base, args.semantics or sem, args)
    raise CliError(
        f"{text}: no such plan: neither a show, plan or instance file nor a built-in map "
        "(MAP or MAP_m2u; 'ozomapf info --list' lists the built-ins)"
    )


def _read_json(text: str) -> Any:
    raw = read_user_text(text, "JSON file")
    try:
        return json.loads(raw)
    except json.JSONDecodeError as e:
        raise CliError(f"{text}:{e.lineno}: not JSON: {e.msg}") from None
    except RecursionError:
        raise CliError(f"{text}: the JSON is nested too deeply to be a plan or a show") from None


def _show_plan(text: str, doc: dict[str, Any]) -> RecordedPlan:
    p = doc.get("plan")
    agents = doc.get("agents")
    if not isinstance(p, dict) or not isinstance(agents, list):
        raise CliError(f"{text}: a show without its plan or agents")
    names = [str(a.get("name", i)) if isinstance(a, dict) else str(i) for i, a in enumerate(agents)]
    digest = p.get("digest")
    name = plan_name(str(p.get("title") or Path(text).stem), str(p.get("semantics", "standard")))
    return RecordedPlan(name, digest if isinstance(digest, str) else None, names, json.dumps(doc))


def _solved_name(spec: str, semantics: str, args: argparse.Namespace) -> RecordedPlan:
    instance = load_instance_from_args(args, spec)
    robots = [a.name for a in instance.agents]
    result = ozomapf.solve(instance, semantics=semantics, time_limit=args.time_limit)
    name = plan_name(_instance_base(spec, instance), semantics)
    if result.plan is None:
        assert result.no_plan is not None
        raise CliError(
            f"{spec}: no {semantics} plan, so no run of {name} to record: {result.no_plan.message}", EXIT_FAIL
        )
    if semantics != "standard":
        # A plan that is the same under standard semantics is the experiment's one plan of both
        # (footnote 5): recorded under the standard plan's name and digest, as experiment does.
        standard = ozomapf.solve(instance, semantics="standard", time_limit=args.time_limit).plan
        if standard is not None and standard.paths == result.plan.paths:
            base = plan_name(_instance_base(spec, instance), "standard")
            note(f"{name} is the same plan as {base}: recorded as {base}")
            name, semantics = base, "standard"
    show = compile_plan(instance, result.plan, semantics)
    digest, _ = show_facts(show)
    return RecordedPlan(name, digest, robots, show)


def run_record(args: argparse.Namespace) -> int:
    if args.success and (args.robot or args.failure_class):
        raise CliError("a successful run has no --robot or --class")
    if args.fail and not args.failure_class:
        raise CliError("a failed run needs its --class (collision, incorrect_detection, lost_line)")
    if args.note is not None and len(args.note) > MAX_NOTE_CHARS:
        raise CliError(f"--note: at most {MAX_NOTE_CHARS} characters, not {len(args.note)}")
    args.tracked_doc = _read_tracked(args.tracked) if args.tracked is not None else None
    path = _runlog_path(args.runlog)
    with _open_runlog(path) as log:
        resolved = resolve_plan_name(args.plan, args)
        if args.robot is not None and args.robot not in resolved.robots:
            raise CliError(
                f"--robot {args.robot}: {resolved.name} has no such robot (its robots: {', '.join(resolved.robots)})"
            )
        return _store_record(args, resolved, log, path)


def _read_tracked(path: str) -> dict[str, Any]:
    """A --tracked file: the camera's trajectories (``ozomapf show --track --track-log``)."""
    text = read_user_text(path, "tracked trajectories (JSON)")
    try:
        doc = json.loads(text)
    except json.JSONDecodeError as e:
        raise CliError(f"{path}: line {e.lineno}: not JSON: {e.msg}") from None
    if not isinstance(doc, dict) or doc.get("schema") != "ozomapf.tracked/1":
        raise CliError(f"{path}: not tracked trajectories (ozomapf.tracked/1, from 'ozomapf show --track-log')")
    return doc


def _store_record(args: argparse.Namespace, resolved: RecordedPlan, log: runlog.RunLog, path: Path) -> int:
    name = resolved.name
    record = runlog.RunRecord(
        plan=name,
        plan_digest=resolved.digest,
        kind="physical",
        outcome="success" if args.success else "failure",
        failure_class=args.failure_class,
        robot=args.robot,
        note=args.note,
        **{c: getattr(args, c) for c in runlog.COUNTS},
    )
    try:
        record.check()
    except runlog.RunLogError as e:
        raise CliError(f"--{str(e).replace('_', '-')}") from None
    rid = log.add(record)
    if args.tracked_doc is not None:
        doc = dict(args.tracked_doc)
        if resolved.show_json is not None:
            from ozomapf.closed_loop import off_path

            doc["off_path"] = off_path.off_path(json.loads(resolved.show_json), doc)
            note(f"tracked: {off_path.summary(doc['off_path'])}")
        log.add_tracked(rid, doc)
    runs = log.records(kind="physical", plan=name)
    row = runlog.tally(runs)[0]
    what = "success" if args.success else f"failure ({args.failure_class}, robot {args.robot or '?'})"
    print(f"recorded run {rid} of {name}: {what}; {name} now {row.success}/{row.runs} physical runs successful")
    note(f"run log: {path}")
    return EXIT_OK


def run_report(args: argparse.Namespace) -> int:
    path = _runlog_path(args.runlog)
    if not path.exists():
        raise CliError(f"{path}: no run log yet (record runs with 'ozomapf record' or 'ozomapf experiment --runlog')")
    with _open_runlog(path) as log:
        phys_records = log.records(kind="physical")
        phys = runlog.tally(phys_records)
        sim = runlog.tally(log.records(kind="simulated"))
        tracked = _tracked_runs(log, phys_records) if args.kind != "simulated" else []
    rates = runlog.rates(phys_records)
    # With --json - stdout carries only the JSON: the table goes to stderr.
    table = sys.stderr if args.json == "-" else sys.stdout
    table.write(f"# run log {path}, ozomapf {ozomapf.__version__}\n")
    if args.kind == "physical":
        table.write(twin.format_table(phys))
    elif args.kind == "simulated":
        table.write(twin.format_table(sim))
    else:
        table.write(twin.format_side_by_side(phys, sim))
    if args.kind != "simulated":
        for rate in rates:
            if rate.chances:
                table.write(f"# physical: {rate.what}: {rate.events} of {rate.chances} ({rate.fraction():.1%})\n")
        from ozomapf.closed_loop import off_path

        for t in tracked:
            table.write(f"# physical run {t['run_id']} ({t['plan']}), tracked: {off_path.summary(t['off_path'])}\n")
    for row in phys + sim:
        if len(row.extra.get("digests", [])) > 1:
            warn(f"{row.plan}: runs of {len(row.extra['digests'])} different plans under this name")
    if args.json is not None:
        doc: dict[str, Any] = {
            "schema": "ozomapf.report/1",
            "runlog": str(path),
            "ozomapf_version": ozomapf.__version__,
        }
        if args.kind in ("physical", "both"):
            doc["physical"] = {
                "rows": [r.to_json() for r in phys],
                "rates": [r.to_json() for r in rates],
                "tracked": tracked,
            }
        if args.kind in ("simulated", "both"):
            doc["simulated"] = {"rows": [r.to_json() for r in sim]}
        write_output(args.json, json.dumps(doc, indent=1) + "\n")
    return EXIT_OK


def _tracked_runs(log: runlog.RunLog, records: list[runlog.RunRecord]) -> list[dict[str, Any]]:
    """The physical runs stored with tracked trajectories: run id, plan, and how far each robot
    was off its planned path (``off_path``, stored by ``record --tracked``)."""
    out = []
    for rec in records:
        doc = log.tracked(rec.id) if rec.id is not None else None
        if doc is not None and isinstance(doc.get("off_path"), list):
            out.append({"run_id": rec.id, "plan": rec.plan, "off_path": doc["off_path"]})
    return out


# -- registration ---------------------------------------------------------------------------------


def register(subparsers: Any) -> None:
    p = add_command(
        subparsers,
        "simulate",
        help="one run of a plan in the digital twin: its outcome, and a replay on the display page",
        description="Solves the instance if no plan is given, compiles the show and runs it once in the digital "
        "twin (simulated Ozobot Evo robots running the program on the show). Prints the outcome: success, or the "
        "failure's class (collision, incorrect detection, lost line), robot, time and place. Exit 0 on success, "
        "1 on a failed run. --replay serves the display page drawing the simulated robots over the show.",
        examples=SIMULATE_EXAMPLES,
    )
    p.add_argument(
        "paths",
        nargs="+",
        metavar="INSTANCE|PLAN",
        help="an instance (solved here when no plan is given), an ozomapf JSON plan, or INSTANCE PLAN",
    )
    add_instance_options(p, instance=False, plan_option=True)
    p.add_argument("--semantics", choices=ozomapf.SEMANTICS, default=None, help="standard or m2u (default: standard)")
    _add_profile_options(p.add_argument_group("show options"))
    g = _add_sim_options(p)
    g.add_argument("--run-index", type=seed_int, default=0, help="which run of the seed (as in experiment)")
    g.add_argument("--json", metavar="FILE", help="write the run (outcome, final poses, trace) as JSON ('-': stdout)")
    _add_runlog_option(g, optional=True)
    r = p.add_argument_group("replay")
    r.add_argument("--replay", action="store_true", help="serve the display page with the simulated robots drawn")
    r.add_argument("--host", default="127.0.0.1", help="bind address of the replay server")
    r.add_argument("--port", type=port_int, default=DEFAULT_PORT, help="port of the replay server (0: any free port)")
    r.add_argument("--no-browser", action="store_true", help="do not open a browser")
    r.add_argument("--video", metavar="FILE", help="film the replay as .mp4 or .gif (headless Chromium)")
    r.add_argument("--fps", type=FPS, default=10.0, help="frames per second of --video")
    r.add_argument("--px-per-mm", type=PX_PER_MM, default=2.0, help="scale of --video")
    arena.add_arena_options(p, avoid_gaps=False)
    p.set_defaults(run=run_simulate)

    p = add_command(
        subparsers,
        "experiment",
        help="Monte Carlo runs of plans in the digital twin: the paper's Table 4 and a plot",
        description="Solves each instance under each semantics (a plan identical under both is run once, as in "
        "the paper's footnote 5), runs every plan --runs times in the twin on all cores, and prints the paper's "
        "Table 4 (plan, success, fail, collision, ID = incorrect detection, lost = lost line). Run i of every "
        "plan is seeded by (--seed, i): the same seed gives the same table at any number of threads. Writes the "
        "rows as JSON (--json) and the success rates with 95 % Wilson intervals as a plot (--plot).",
        examples=EXPERIMENT_EXAMPLES,
    )
    p.add_argument(
        "instances",
        nargs="*",
        metavar="INSTANCE",
        help="instances (built-in names or files) or ozomapf JSON plans (default: snake rotation swap ordering)",
    )
    add_instance_options(p, instance=False)
    p.add_argument("--semantics", choices=("both", *ozomapf.SEMANTICS), default="both", help="which plans")
    p.add_argument("--runs", type=RUNS, default=32, help="runs per plan")
    _add_profile_options(p.add_argument_group("show options"))
    g = _add_sim_options(p)
    g.add_argument("--threads", type=THREADS, help="threads (default: all cores)")
    add_scheduler_option(g)
    o = p.add_argument_group("output")
    o.add_argument("--json", metavar="FILE", help="write the rows and what made them as JSON ('-': stdout)")
    o.add_argument("--plot", metavar="FILE.png", help="the plot (default: beside --json, else experiment.png)")
    o.add_argument("--no-plot", action="store_true", help="write no plot")
    _add_runlog_option(o, optional=True)
    arena.add_arena_options(p, avoid_gaps=False)
    p.set_defaults(run=run_experiment_cmd)

    p = add_command(
        subparsers,
        "record",
        help="store a physical run's outcome in the run log",
        description="Stores the outcome of one run on real robots in the run log (SQLite): the plan's name and "
        "digest, success or the failure's robot and class, a note, the time and the ozomapf version. "
        "PLAN_OR_NAME is a show or plan JSON file, an instance, or a name like snake or snake_m2u (solved "
        "as 'ozomapf show' solves it, for the plan's digest).",
        examples=RECORD_EXAMPLES,
    )
    p.add_argument("plan", metavar="PLAN_OR_NAME", help="the plan that ran: a name (snake, swap_m2u) or a file")
    what = p.add_mutually_exclusive_group(required=True)
    what.add_argument("--success", action="store_true", help="every robot reached its goal")
    what.add_argument("--fail", action="store_true", help="the run failed")
    p.add_argument("--robot", metavar="NAME", help="the robot that failed (e.g. a3)")
    p.add_argument(
        "--class", dest="failure_class", choices=runlog.CLASSES, help="why it failed (ID = incorrect_detection)"
    )
    p.add_argument("--note", metavar="TEXT", help="a note")
    p.add_argument("--tracked", metavar="FILE", help="the camera's tracked trajectories (show --track --track-log)")
    p.add_argument("--semantics", choices=ozomapf.SEMANTICS, default=None, help="the plan's semantics (for a file)")
    c = p.add_argument_group(
        "detection counts", "what the twin's calibration needs from real robots (docs/twin.md, Calibration)"
    )
    for name, what in (
        ("uturn_codes", "U-turn codes shown to the robots"),
        ("uturn_missed", "of them not executed"),
        ("uturn_doubled", "of them executed twice"),
        ("bars", "bars driven over"),
        ("bars_missed", "of them not read (the LED did not change)"),
        ("turn_waits", "waits on a turn tile"),
        ("turn_waits_wrong", "of them that left the robot in the wrong orientation"),
    ):
        c.add_argument(f"--{name.replace('_', '-')}", dest=name, type=non_negative_int, metavar="N", help=what)
    _add_runlog_option(p, optional=False)
    add_instance_options(p, instance=False)
    p.add_argument("--time-limit", type=positive_float, default=60.0, help=argparse.SUPPRESS)
    p.set_defaults(run=run_record)

    p = add_command(
        subparsers,
        "report",
        help="the run log as the paper's Table 4: physical, simulated, or both side by side",
        description="Counts the runs in the run log per plan: success, fail, collision, ID (incorrect "
        "detection), lost (lost line).",
        examples=REPORT_EXAMPLES,
    )
    _add_runlog_option(p, optional=False)
    p.add_argument("--kind", choices=("physical", "simulated", "both"), default="both", help="which runs")
    p.add_argument("--json", metavar="FILE", help="write the rows as JSON ('-': stdout)")
    p.set_defaults(run=run_report)
