"""Physical runs into the run log: ``ozomapf record`` and ``ozomapf report`` on a real SQLite
file, and the display page's ``POST /api/runs`` on a real server."""

from __future__ import annotations

import json
import sqlite3
import subprocess
import sys
from collections.abc import Callable, Iterator
from pathlib import Path

import pytest
from conftest import Result
from server_http import post

import ozomapf
from ozomapf import _core
from ozomapf.runlog import RunLog, RunRecord
from ozomapf.server import start_server

Cli = Callable[..., Result]


def snake_digest(semantics: str) -> str:
    inst = ozomapf.load_instance("snake")
    plan = ozomapf.solve(inst, semantics=semantics).plan
    assert plan is not None
    plan = ozomapf.Plan(plan.paths, plan.names, semantics)
    digest: str = json.loads(_core.compile_show(inst, plan))["plan"]["digest"]
    return digest


def test_record_and_report_physical_runs(cli: Cli, tmp_path: Path) -> None:
    log = tmp_path / "lab.sqlite3"
    assert cli("record", "snake", "--success", "--runlog", log).code == 0
    r = cli("record", "snake_m2u", "--fail", "--robot", "a3", "--class", "collision", "--note", "bump", "--runlog", log)
    assert r.code == 0, r.err
    assert "snake_m2u now 0/1" in r.out
    assert cli("record", "snake_m2u", "--success", "--runlog", log).code == 0
    r = cli("record", "snake_m2u", "--fail", "--robot", "a1", "--class", "lost_line", "--runlog", log)
    assert "snake_m2u now 1/3" in r.out
    with RunLog(log) as rl:
        recs = rl.records()
    assert [(x.plan, x.outcome, x.failure_class, x.robot) for x in recs] == [
        ("snake", "success", None, None),
        ("snake_m2u", "failure", "collision", "a3"),
        ("snake_m2u", "success", None, None),
        ("snake_m2u", "failure", "lost_line", "a1"),
    ]
    assert recs[0].plan_digest == snake_digest("standard")
    assert recs[1].plan_digest == snake_digest("m2u") != recs[0].plan_digest
    assert recs[1].note == "bump" and all(x.kind == "physical" for x in recs)
    assert all(x.ozomapf_version == ozomapf.__version__ and x.seed is None for x in recs)

    r = cli("report", "--kind", "physical", "--runlog", log, "--json", tmp_path / "rep.json")
    assert r.code == 0, r.err
    lines = r.out.splitlines()
    assert lines[0].startswith("# run log") and ozomapf.__version__ in lines[0]
    assert lines[1].split() == ["plan", "success", "fail", "collision", "ID", "lost"]
    assert lines[2].split() == ["snake", "1", "0", "0", "0", "0"]
    assert lines[3].split() == ["snake_m2u", "1", "2", "1", "0", "1"]
    doc = json.loads((tmp_path / "rep.json").read_text())
    assert doc["ozomapf_version"] == ozomapf.__version__ and "simulated" not in doc
    assert doc["physical"]["rows"][1] == {
        "plan": "snake_m2u",
        "runs": 3,
        "success": 1,
        "collision": 1,
        "incorrect_detection": 0,
        "lost_line": 1,
        "digests": [snake_digest("m2u")],
    }


def test_report_both_puts_physical_and_simulated_side_by_side(cli: Cli, tmp_path: Path) -> None:
    log = tmp_path / "r.sqlite3"
    with RunLog(log) as rl:
        rl.add(RunRecord(plan="swap", kind="physical", outcome="success"))
        rl.add_many(
            [RunRecord(plan="swap", kind="simulated", outcome="success", seed=1, noise="default")] * 3
            + [
                RunRecord(
                    plan="swap",
                    kind="simulated",
                    outcome="failure",
                    failure_class="incorrect_detection",
                    seed=1,
                    noise="default",
                )
            ]
        )
    r = cli("report", "--runlog", log)
    assert r.code == 0, r.err
    lines = r.out.splitlines()
    assert "physical" in lines[1] and "simulated" in lines[1]
    assert lines[3].split() == ["swap", "1", "0", "0", "0", "0", "3", "1", "0", "1", "0"]
    r = cli("report", "--runlog", log, "--kind", "simulated", "--json", "-")
    # stdout is the JSON alone (the table went to stderr).
    assert json.loads(r.out)["simulated"]["rows"][0]["incorrect_detection"] == 1
    assert "swap" in r.err and "success  fail" in r.err and not r.out.startswith("#")


def test_record_from_a_show_file_and_a_plan_file(cli: Cli, tmp_path: Path) -> None:
    inst = ozomapf.load_instance("ordering")
    plan = ozomapf.solve(inst, semantics="m2u").plan
    assert plan is not None
    plan = ozomapf.Plan(plan.paths, plan.names, "m2u")
    show = tmp_path / "show.json"
    show.write_text(_core.compile_show(inst, plan))
    plan_file = tmp_path / "myplan.json"
    plan_file.write_text(ozomapf.write_plan(plan, inst, "json"))
    log = tmp_path / "r.sqlite3"
    assert cli("record", show, "--success", "--runlog", log).code == 0
    assert cli("record", plan_file, "--fail", "--class", "incorrect_detection", "--runlog", log).code == 0
    with RunLog(log) as rl:
        a, b = rl.records()
    digest = json.loads(show.read_text())["plan"]["digest"]
    assert (a.plan, a.plan_digest) == ("ordering_m2u", digest)
    # A JSON plan is named after the instance it embeds, as the display page names its show.
    assert (b.plan, b.plan_digest, b.robot) == ("ordering_m2u", digest, None)


@pytest.mark.parametrize(
    "args,message",
    [
        (["snake"], "one of the arguments --success --fail is required"),
        (["snake", "--fail"], "needs its --class"),
        (["snake", "--success", "--robot", "a1"], "no --robot"),
        (["snake", "--fail", "--class", "bad_luck"], "invalid choice"),
    ],
)
def test_record_refuses_incomplete_outcomes(cli: Cli, tmp_path: Path, args: list[str], message: str) -> None:
    log = tmp_path / "r.sqlite3"
    r = cli("record", *args, "--runlog", log)
    assert r.code == 2 and message in r.err
    assert not log.exists() or RunLog(log).count() == 0


def test_a_plan_the_same_in_both_semantics_is_recorded_under_one_name(cli: Cli, tmp_path: Path) -> None:
    """rotation's m2u plan is its standard plan: recorded as `rotation`, the experiment's row."""
    log = tmp_path / "r.sqlite3"
    r = cli("record", "rotation_m2u", "--success", "--runlog", log)
    assert r.code == 0 and "recorded as rotation" in r.err
    with RunLog(log) as rl:
        (rec,) = rl.records()
    inst = ozomapf.load_instance("rotation")
    plan = ozomapf.solve(inst).plan
    assert plan is not None
    assert (rec.plan, rec.plan_digest) == ("rotation", json.loads(_core.compile_show(inst, plan))["plan"]["digest"])


def test_an_unknown_name_is_refused(cli: Cli, tmp_path: Path) -> None:
    log = tmp_path / "r.sqlite3"
    r = cli("record", "my_lab_plan", "--success", "--runlog", log)
    assert r.code == 2 and "my_lab_plan: no such plan" in r.err and "info --list" in r.err
    assert RunLog(log).count() == 0


def test_a_robot_the_plan_does_not_have_is_refused(cli: Cli, tmp_path: Path) -> None:
    log = tmp_path / "r.sqlite3"
    r = cli("record", "swap", "--fail", "--robot", "zz9", "--class", "collision", "--runlog", log)
    assert r.code == 2 and "--robot zz9: swap has no such robot" in r.err and "a1, a2" in r.err
    assert RunLog(log).count() == 0
    r = cli("record", "swap", "--fail", "--robot", "a6", "--class", "collision", "--runlog", log)
    assert r.code == 0, r.err
    assert [x.robot for x in RunLog(log).records()] == ["a6"]


def test_a_show_file_names_its_robots(cli: Cli, tmp_path: Path) -> None:
    inst = ozomapf.load_instance("ordering")
    plan = ozomapf.solve(inst).plan
    assert plan is not None
    show = tmp_path / "show.json"
    show.write_text(_core.compile_show(inst, plan))
    log = tmp_path / "r.sqlite3"
    names = [a.name for a in inst.agents]
    bad = cli("record", show, "--fail", "--robot", "a9", "--class", "collision", "--runlog", log)
    assert bad.code == 2 and "a9" in bad.err and ", ".join(names) in bad.err
    good = cli("record", show, "--fail", "--robot", names[-1], "--class", "collision", "--runlog", log)
    assert good.code == 0, good.err


def test_report_without_a_run_log_says_so(cli: Cli, tmp_path: Path) -> None:
    r = cli("report", "--runlog", tmp_path / "none.sqlite3")
    assert r.code == 2 and "no run log yet" in r.err


def test_record_uses_the_default_run_log_of_a_real_process(tmp_path: Path) -> None:
    """A real `ozomapf record` process with XDG_DATA_HOME set writes the user's default file."""
    env = {"PATH": "/usr/bin:/bin", "HOME": str(tmp_path / "home"), "XDG_DATA_HOME": str(tmp_path / "xdg")}
    p = subprocess.run(
        [sys.executable, "-m", "ozomapf.cli", "record", "rotation", "--success"],
        capture_output=True,
        text=True,
        env=env,
        timeout=120,
    )
    assert p.returncode == 0, p.stderr
    path = tmp_path / "xdg" / "ozomapf" / "runs.sqlite3"
    with sqlite3.connect(path) as db:
        assert db.execute("SELECT plan, kind, outcome FROM runs").fetchall() == [("rotation", "physical", "success")]


@pytest.fixture
def snake_server(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Iterator[tuple[str, Path]]:
    log = tmp_path / "served.sqlite3"
    monkeypatch.setenv("OZOMAPF_RUNLOG", str(log))
    inst = ozomapf.load_instance("snake")
    plan = ozomapf.solve(inst, semantics="m2u").plan
    assert plan is not None
    show = _core.compile_show(inst, ozomapf.Plan(plan.paths, plan.names, "m2u"))
    with start_server(show, port=0) as h:
        yield h.base_url, log


def test_the_page_records_runs_through_the_api(snake_server: tuple[str, Path]) -> None:
    base, log = snake_server
    a = post(base, "/api/runs", {"outcome": "success"})
    assert a.status == 200, a.body
    b = post(base, "/api/runs", {"outcome": "failure", "robot": "a2", "class": "incorrect_detection", "note": "x"})
    assert b.status == 200, b.body
    got = b.json()
    assert got["ok"] and got["plan"] == "snake_m2u" and got["runlog"] == str(log)
    assert got["row"] == {
        "plan": "snake_m2u",
        "runs": 2,
        "success": 1,
        "collision": 0,
        "incorrect_detection": 1,
        "lost_line": 0,
    }
    with RunLog(log) as rl:
        recs = rl.records()
    assert [(r.id, r.outcome, r.robot, r.note) for r in recs] == [
        (a.json()["id"], "success", None, None),
        (got["id"], "failure", "a2", "x"),
    ]
    assert recs[0].plan_digest == snake_digest("m2u")


@pytest.mark.parametrize(
    "body",
    [
        {},
        {"outcome": "maybe"},
        {"outcome": "failure"},
        {"outcome": "failure", "class": "collision", "robot": "nobody"},
        {"outcome": "success", "class": "collision"},
        {"outcome": "success", "note": 5},
        [1, 2],
    ],
)
def test_the_api_refuses_bad_runs(snake_server: tuple[str, Path], body: object) -> None:
    base, log = snake_server
    a = post(base, "/api/runs", body)
    assert a.status == 400 and a.json()["error"]["kind"] == "bad_request"
    assert not log.exists() or RunLog(log).count() == 0


def test_the_api_needs_a_show(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("OZOMAPF_RUNLOG", str(tmp_path / "r.sqlite3"))
    with start_server("", port=0, page="editor") as h:
        a = post(h.base_url, "/api/runs", {"outcome": "success"})
    assert a.status == 404
