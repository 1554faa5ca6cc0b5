"""``ozomapf simulate`` and ``ozomapf experiment`` on the real simulator (ozomapf._core's
simulate_show / run_experiment, crates/ozomapf-sim): outcomes and exit codes, determinism at any
number of threads, a run of an experiment reproduced alone, the JSON, the plot, the run log, and
the replay served with the show."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest
from conftest import NOISY_TOML, Result
from server_http import get

import ozomapf
from ozomapf import twin
from ozomapf.runlog import CLASSES, RunLog
from ozomapf.server import start_server
from ozomapf.twin.plans import compile_plan
from ozomapf.twin.replay import show_with_replay

Cli = Callable[..., Result]
REPO = Path(__file__).resolve().parent.parent
PROGRAMS = REPO / "crates" / "ozomapf-program" / "programs"
PAPER_PLANS = ["snake", "snake_m2u", "rotation = rotation_m2u", "swap", "swap_m2u", "ordering", "ordering_m2u"]

# Every noise source off but the U-turn code, never executed: a robot that must turn back drives on.
SKIP_UTURNS = """
[speed]
enabled = false
[curve]
enabled = false
[color]
enabled = false
[intersection]
enabled = false
[start]
enabled = false
[placement]
enabled = false
[uturn]
enabled = true
skip_p = 1.0
twice_p = 0.0
"""


def show_of(name: str, semantics: str) -> str:
    inst = ozomapf.load_instance(name)
    plan = ozomapf.solve(inst, semantics=semantics).plan
    assert plan is not None
    return compile_plan(inst, plan, semantics)


def test_the_binding_is_there() -> None:
    assert twin.available()


def test_simulate_without_noise_succeeds(cli: Cli) -> None:
    r = cli("simulate", "snake", "--noise", "off")
    assert r.code == 0, r.err
    assert r.out.startswith("success: all 6 robots reached their goals")
    for what in ("snake", "seed 0", "run 0", "noise off", f"ozomapf {ozomapf.__version__}"):
        assert what in r.out


def test_a_failed_run_exits_1_naming_class_robot_time_and_place(cli: Cli, tmp_path: Path) -> None:
    noise = tmp_path / "skip.toml"
    noise.write_text(SKIP_UTURNS)
    out = tmp_path / "run.json"
    r = cli("simulate", "ordering", "--semantics", "m2u", "--noise", noise, "--json", out, "--runlog", tmp_path / "l")
    assert r.code == 1, r.err
    assert r.out.startswith("failure: ")
    doc = json.loads(out.read_text())
    o = doc["outcome"]
    assert o["status"] == "failure" and o["class"] in CLASSES
    names = [a.name for a in ozomapf.load_instance("ordering").agents]
    assert o["robot_name"] == names[o["robot"]]
    assert f"robot {o['robot_name']} at t = {o['t_s']:.2f} s" in r.out
    assert f"({o['x_mm']:.0f}, {o['y_mm']:.0f}) mm" in r.out
    assert (doc["seed"], doc["noise"], doc["ozomapf_version"]) == (0, str(noise), ozomapf.__version__)
    assert doc["noise_toml"] == SKIP_UTURNS and doc["plan"] == "ordering_m2u"
    # The run's trace: every robot, named, sampled over the run.
    trace = doc["result"]["trace"]
    assert [rt["name"] for rt in trace["robots"]] == names
    assert all(len(rt["samples"]) > 100 for rt in trace["robots"])
    with RunLog(tmp_path / "l") as log:
        (rec,) = log.records()
    assert (rec.kind, rec.plan, rec.outcome, rec.failure_class, rec.robot) == (
        "simulated",
        "ordering_m2u",
        "failure",
        o["class"],
        o["robot_name"],
    )
    assert (rec.seed, rec.noise, rec.run_index, rec.t_s) == (0, str(noise), 0, o["t_s"])


def test_a_bad_noise_file_is_an_input_error(cli: Cli, tmp_path: Path) -> None:
    noise = tmp_path / "bad.toml"
    noise.write_text("[speed]\nbias_sd = -1.0\n")
    r = cli("simulate", "snake", "--noise", noise)
    assert r.code == 2 and "bias_sd" in r.err
    noise.write_text("[speed]\nwobble = 1\n")
    r = cli("simulate", "snake", "--noise", noise)
    assert r.code == 2 and "wobble" in r.err
    r = cli("simulate", "snake", "--noise", "loud")
    assert r.code == 2 and "off, default or a .toml file" in r.err


def test_the_shipped_reflex_file_is_the_default_program() -> None:
    show = show_of("ordering", "m2u")
    program = (PROGRAMS / "reflex-start-on-red.ozocode").read_text()
    for seed in (1, 2):
        a = twin.simulate(show, seed=seed)
        b = twin.simulate(show, program=program, seed=seed)
        assert a.outcome_json() == b.outcome_json()
        assert a.final_poses == b.final_poses


def test_a_bad_program_file_is_refused(cli: Cli, tmp_path: Path) -> None:
    bad = tmp_path / "bad.ozocode"
    bad.write_text("<xml><block type='nonsense'/>")
    r = cli("simulate", "snake", "--program", bad)
    assert r.code == 2 and "program" in r.err


def experiment(cli: Cli, tmp_path: Path, *args: str | Path, name: str = "e") -> tuple[Result, dict[str, Any]]:
    out = tmp_path / f"{name}.json"
    r = cli("experiment", *args, "--json", out)
    assert r.code == 0, r.err
    return r, json.loads(out.read_text())


def test_experiment_on_the_papers_maps(cli: Cli, tmp_path: Path) -> None:
    r, doc = experiment(cli, tmp_path, "--runs", "3", "--seed", "5")
    lines = r.out.splitlines()
    assert lines[0] == f"# ozomapf {ozomapf.__version__}, seed 5, noise default, program reflex, 3 runs per plan"
    assert lines[1].split() == ["plan", "success", "fail", "collision", "ID", "lost"]
    assert [row["plan"] for row in doc["rows"]] == PAPER_PLANS
    for line, row in zip(lines[2:], doc["rows"], strict=True):
        fail = row["collision"] + row["incorrect_detection"] + row["lost_line"]
        assert row["runs"] == 3 and row["success"] + fail == 3
        cells = line[len(row["plan"]) :].split()
        assert cells == [str(v) for v in (row["success"], fail, row["collision"], row["incorrect_detection"])] + [
            str(row["lost_line"])
        ]
    rotation = doc["rows"][2]
    assert rotation["same_as"] == ["rotation_m2u"] and rotation["semantics"] == "standard"
    assert (doc["seed"], doc["noise"], doc["ozomapf_version"], doc["runs"]) == (5, "default", ozomapf.__version__, 3)
    assert doc["program"] == "reflex (built in)"
    # One progress line per plan on stderr.
    for plan in PAPER_PLANS:
        assert f"{plan}" in r.err
    # The plot beside the JSON.
    png = tmp_path / "e.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 10000


def test_the_same_seed_gives_the_same_table_at_any_number_of_threads(cli: Cli, tmp_path: Path) -> None:
    (tmp_path / "noisy.toml").write_text(NOISY_TOML)  # these plans fail sometimes in 10 runs
    args = ("swap", "ordering", "--runs", "10", "--noise", str(tmp_path / "noisy.toml"), "--no-plot")
    _, one = experiment(cli, tmp_path, *args, "--seed", "11", "--threads", "1", name="t1")
    _, two = experiment(cli, tmp_path, *args, "--seed", "11", "--threads", "2", name="t2")
    _, three = experiment(cli, tmp_path, *args, "--seed", "11", "--threads", "3", name="t3")
    assert one["rows"] == two["rows"] == three["rows"]
    assert one["failures"] == two["failures"] == three["failures"]
    # The comparison compares something: some runs fail.
    assert sum(len(f) for f in one["failures"].values()) > 0
    _, other = experiment(cli, tmp_path, *args, "--seed", "12", name="t4")
    assert other["failures"] != one["failures"]


def test_simulate_reproduces_a_run_of_an_experiment(cli: Cli, tmp_path: Path) -> None:
    _, doc = experiment(cli, tmp_path, "swap", "--runs", "12", "--seed", "3", "--no-plot")
    runs = [(plan, f) for plan, fs in doc["failures"].items() for f in fs]
    assert runs, "no failed run to reproduce"
    plan, f = runs[-1]
    semantics = "m2u" if plan.endswith("_m2u") else "standard"
    out = tmp_path / "one.json"
    r = cli(
        "simulate", "swap", "--semantics", semantics, "--seed", "3", "--run-index", str(f["run_index"]), "--json", out
    )
    assert r.code == 1
    got = json.loads(out.read_text())["outcome"]
    assert {k: got[k] for k in ("class", "robot", "t_s", "x_mm", "y_mm")} == {
        k: f[k] for k in ("class", "robot", "t_s", "x_mm", "y_mm")
    }


def test_experiment_stores_its_runs_in_the_run_log(cli: Cli, tmp_path: Path) -> None:
    log = tmp_path / "runs.sqlite3"
    _, doc = experiment(cli, tmp_path, "ordering", "--runs", "6", "--runlog", log, "--no-plot")
    with RunLog(log) as rl:
        recs = rl.records()
    assert len(recs) == 12 and all(r.kind == "simulated" and r.seed == 0 and r.noise == "default" for r in recs)
    assert sorted({r.run_index for r in recs if r.run_index is not None}) == list(range(6))
    r = cli("report", "--runlog", log, "--kind", "simulated", "--json", tmp_path / "rep.json")
    assert r.code == 0
    rows = json.loads((tmp_path / "rep.json").read_text())["simulated"]["rows"]
    keys = ("plan", "runs", "success", "collision", "incorrect_detection", "lost_line")
    assert [{k: x[k] for k in keys} for x in rows] == [{k: x[k] for k in keys} for x in doc["rows"]]
    digests = {row["plan"]: row["digest"] for row in doc["rows"]}
    assert all(r.plan_digest == digests[r.plan] for r in recs)


def test_an_instance_without_a_plan_gets_a_no_plan_row(cli: Cli, tmp_path: Path) -> None:
    # Two agents swapping places in a 2x1 corridor: no plan under either semantics.
    inst = tmp_path / "stuck.toml"
    inst.write_text(
        ozomapf.write_instance(ozomapf.Instance(2, 1, [("a", (0, 0), (1, 0)), ("b", (1, 0), (0, 0))]), "native")
    )
    args = (inst, "ordering", "--runs", "2", "--no-plot", "--semantics", "m2u", "--time-limit", "1")
    r, doc = experiment(cli, tmp_path, *args)
    assert doc["rows"][0]["runs"] == 0 and "no_plan" in doc["rows"][0]
    assert "no plan" in r.out.splitlines()[2]
    assert doc["rows"][1]["plan"] == "ordering_m2u" and doc["rows"][1]["runs"] == 2


def test_the_replay_is_served_in_the_show() -> None:
    show = show_of("snake", "standard")
    run = twin.simulate(show, noise="off", trace=True)
    served = show_with_replay(show, run, noise="off")
    with start_server(served, port=0) as h:
        got = get(h.base_url, "/api/show").json()
    assert got["schema"] == "ozomapf.show/1" and got["agents"] == json.loads(show)["agents"]
    rep = got["replay"]
    assert rep["outcome"] == {"status": "success"} and rep["noise"] == "off"
    assert [r["name"] for r in rep["trace"]["robots"]] == [a["name"] for a in got["agents"]]
    s = rep["trace"]["robots"][0]["samples"][-1]
    for key in ("t_s", "x_mm", "y_mm", "heading_deg", "line", "color", "action"):
        assert key in s


def serve_and_stop(*args: str) -> tuple[dict[str, Any], str | None, int]:
    """`ozomapf ARGS --port 0 --no-browser` as a real process: the show it serves, the outcome
    line it printed (if any) and its exit code after Ctrl-C."""
    proc = subprocess.Popen(
        [sys.executable, "-m", "ozomapf.cli", *args, "--port", "0", "--no-browser"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env={**os.environ, "PYTHONUNBUFFERED": "1"},
    )
    assert proc.stdout is not None
    url = None
    outcome = None
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and url is None:
        line = proc.stdout.readline()
        if not line:
            break
        if line.startswith(("success:", "failure:")):
            outcome = line
        parts = line.split()
        if len(parts) == 2 and parts[0] == "display:":
            url = parts[1]
    try:
        assert url is not None, proc.stderr.read() if proc.stderr else ""
        show: dict[str, Any] = get(url.split("/display/")[0], "/api/show").json()
    finally:
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=20)
    assert "Traceback" not in err
    return show, outcome, proc.returncode


def test_simulate_replay_serves_the_page_until_ctrl_c() -> None:
    show, outcome, code = serve_and_stop("simulate", "rotation", "--replay")
    assert show["replay"]["trace"]["robots"] and show["plan"]["title"] == "rotation"
    assert outcome is not None
    assert code == (0 if outcome.startswith("success") else 1)
    assert show["replay"]["outcome"]["status"] == outcome.split(":")[0]


def test_demo_sim_serves_the_snake_with_simulated_robots() -> None:
    show, _, code = serve_and_stop("demo", "--sim")
    assert code == 0 and show["plan"]["title"] == "snake"
    assert len(show["replay"]["trace"]["robots"]) == 6 and show["replay"]["noise"] == "default"
    plain, _, _ = serve_and_stop("demo")
    assert "replay" not in plain


@pytest.mark.parametrize("noise", ["off", "default"])
def test_python_api_outcomes_match_the_experiment(noise: str) -> None:
    show = show_of("swap", "standard")
    plan = twin.PlanSpec("swap", "swap", "standard", show, None, [a.name for a in ozomapf.load_instance("swap").agents])
    spec = twin.resolve_noise(noise)
    result = twin.run_experiment([plan], runs=4, seed=9, noise=spec, threads=2)
    alone = [twin.simulate(show, noise=noise, seed=9, run_index=i).failure for i in range(4)]
    assert result.plans[0].failures == alone
    # With a progress callback the runs go one by one through a thread pool: the same failures,
    # and the callback hears of every run.
    heard: list[tuple[int, int]] = []
    each = twin.run_experiment(
        [plan], runs=4, seed=9, noise=spec, threads=2, progress=lambda p, k, n, done, runs: heard.append((done, runs))
    )
    assert each.plans[0].failures == alone
    assert heard == [(0, 4), (1, 4), (2, 4), (3, 4), (4, 4)]


def test_noise_off_is_deterministic_and_default_is_not() -> None:
    show = show_of("swap", "m2u")
    off = [twin.simulate(show, noise="off", seed=s).final_poses for s in (1, 2)]
    on = [twin.simulate(show, noise="default", seed=s).final_poses for s in (1, 2)]
    assert off[0] == off[1]
    assert on[0] != on[1] and on[0] != off[0]
    # The presets are handed over as their whole TOML (what outputs record): the same runs as
    # the binding's own no-TOML (off) and empty-TOML (default) forms.
    spec = twin.resolve_noise("off")
    assert spec.toml is not None and "enabled = true" not in spec.toml
    assert twin.simulate(show, noise=twin.NoiseSpec("off", None), seed=1).final_poses == off[0]
    assert twin.simulate(show, noise=twin.NoiseSpec("default", ""), seed=1).final_poses == on[0]
