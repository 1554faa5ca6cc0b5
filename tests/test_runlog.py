"""The run log (ozomapf.runlog): a real SQLite file, records and tallies, and no lost record when
the writing process is killed (SIGKILL at a random moment, in a real subprocess)."""

from __future__ import annotations

import os
import random
import signal
import sqlite3
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

import ozomapf
from ozomapf.runlog import RunLog, RunLogError, RunRecord, default_path, tally


def test_records_round_trip_in_order(tmp_path: Path) -> None:
    path = tmp_path / "sub" / "runs.sqlite3"
    with RunLog(path) as log:
        a = log.add(RunRecord(plan="snake", kind="physical", outcome="success", plan_digest="fnv1a64:1"))
        b = log.add(
            RunRecord(
                plan="swap_m2u",
                kind="physical",
                outcome="failure",
                failure_class="collision",
                robot="a3",
                note="bumped at the corner",
            )
        )
        c = log.add(
            RunRecord(
                plan="swap_m2u",
                kind="simulated",
                outcome="failure",
                failure_class="lost_line",
                robot="a1",
                seed=7,
                noise="default",
                run_index=3,
                t_s=4.5,
                x_mm=10.0,
                y_mm=20.0,
                detail="no line",
            )
        )
    assert a < b < c
    with RunLog(path) as log:
        got = log.records()
        assert [r.id for r in got] == [a, b, c]
        assert got[0].plan_digest == "fnv1a64:1" and got[0].failure_class is None
        assert got[1].robot == "a3" and got[1].note == "bumped at the corner"
        assert got[2].seed == 7 and got[2].noise == "default" and got[2].run_index == 3 and got[2].t_s == 4.5
        assert all(r.ozomapf_version == ozomapf.__version__ for r in got)
        assert all(r.recorded_at.endswith("Z") for r in got)
        assert [r.id for r in log.records(kind="physical")] == [a, b]
        assert [r.id for r in log.records(plan="swap_m2u", kind="simulated")] == [c]
        assert log.integrity_check() == "ok"
    # WAL mode is a property of the file: another connection sees it.
    with sqlite3.connect(path) as db:
        assert db.execute("PRAGMA journal_mode").fetchone()[0] == "wal"


@pytest.mark.parametrize(
    "record",
    [
        RunRecord(plan="", kind="physical", outcome="success"),
        RunRecord(plan="snake", kind="dreamed", outcome="success"),
        RunRecord(plan="snake", kind="physical", outcome="maybe"),
        RunRecord(plan="snake", kind="physical", outcome="failure"),
        RunRecord(plan="snake", kind="physical", outcome="failure", failure_class="bad_luck"),
        RunRecord(plan="snake", kind="physical", outcome="success", failure_class="collision"),
    ],
)
def test_bad_records_are_refused_and_nothing_is_stored(tmp_path: Path, record: RunRecord) -> None:
    with RunLog(tmp_path / "r.sqlite3") as log:
        with pytest.raises(RunLogError):
            log.add(record)
        assert log.count() == 0


def test_add_many_is_all_or_nothing(tmp_path: Path) -> None:
    good = RunRecord(plan="snake", kind="simulated", outcome="success")
    bad = RunRecord(plan="snake", kind="simulated", outcome="failure")
    with RunLog(tmp_path / "r.sqlite3") as log:
        with pytest.raises(RunLogError):
            log.add_many([good, bad])
        assert log.count() == 0
        assert len(log.add_many([good, good])) == 2


def test_the_database_itself_refuses_what_the_checks_would(tmp_path: Path) -> None:
    """The CHECK constraints hold even for a writer that skips RunRecord.check."""
    path = tmp_path / "r.sqlite3"
    RunLog(path).close()
    with sqlite3.connect(path) as db, pytest.raises(sqlite3.IntegrityError):
        db.execute(
            "INSERT INTO runs (plan, kind, outcome, class, recorded_at, ozomapf_version) "
            "VALUES ('x', 'physical', 'success', 'collision', 'now', '0')"
        )


def test_a_file_that_is_not_a_run_log_is_refused(tmp_path: Path) -> None:
    text = tmp_path / "notes.sqlite3"
    text.write_text("just some text, not a database\n" * 100)
    with pytest.raises(RunLogError, match="not an ozomapf run log"):
        RunLog(text)
    other = tmp_path / "other.sqlite3"
    with sqlite3.connect(other) as db:
        db.execute("CREATE TABLE accounts (id INTEGER)")
    with pytest.raises(RunLogError, match="other tables"):
        RunLog(other)


def test_tally_counts_per_plan_and_fail_is_the_sum_of_the_classes() -> None:
    recs = [RunRecord(plan="a", kind="physical", outcome="success", plan_digest="d1") for _ in range(3)]
    recs += [
        RunRecord(plan="b", kind="physical", outcome="failure", failure_class="collision"),
        RunRecord(plan="a", kind="physical", outcome="failure", failure_class="incorrect_detection"),
        RunRecord(plan="a", kind="physical", outcome="failure", failure_class="lost_line", plan_digest="d2"),
    ]
    rows = tally(recs)
    assert [r.plan for r in rows] == ["a", "b"]
    a, b = rows
    assert (a.runs, a.success, a.fail, a.collision, a.incorrect_detection, a.lost_line) == (5, 3, 2, 0, 1, 1)
    assert a.extra["digests"] == ["d1", "d2"]
    assert (b.runs, b.success, b.fail, b.collision) == (1, 0, 1, 1)


def test_default_path_follows_the_environment(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    monkeypatch.delenv("OZOMAPF_RUNLOG", raising=False)
    monkeypatch.setenv("XDG_DATA_HOME", str(tmp_path / "data"))
    assert default_path() == tmp_path / "data" / "ozomapf" / "runs.sqlite3"
    monkeypatch.setenv("XDG_DATA_HOME", "relative/is/ignored")
    monkeypatch.setenv("HOME", str(tmp_path / "home"))
    assert default_path() == tmp_path / "home" / ".local" / "share" / "ozomapf" / "runs.sqlite3"
    monkeypatch.setenv("OZOMAPF_RUNLOG", str(tmp_path / "x.sqlite3"))
    assert default_path() == tmp_path / "x.sqlite3"


WRITER = textwrap.dedent(
    """
    import sys
    from ozomapf.runlog import RunLog, RunRecord

    log = RunLog(sys.argv[1])
    for i in range(100000):
        failed = i % 3 == 0
        rid = log.add(RunRecord(
            plan=f"plan{i % 7}", kind="simulated", outcome="failure" if failed else "success",
            failure_class="lost_line" if failed else None, robot=f"a{i % 5}", note="x" * (i % 200),
            seed=i, noise="default", run_index=i,
        ))
        print(rid, i, flush=True)
    """
)


@pytest.mark.parametrize("attempt", range(6))
def test_a_killed_writer_loses_no_committed_record(tmp_path: Path, attempt: int) -> None:
    """A real subprocess writes records one transaction each and prints each id once its add
    returned; SIGKILL at a random moment; afterwards the file opens, passes integrity_check and
    holds every printed record, intact."""
    path = tmp_path / "runs.sqlite3"
    rng = random.Random(attempt * 7919)  # six moments, the same each run
    delay_s = rng.uniform(0.3, 1.5)
    child = subprocess.Popen(
        [sys.executable, "-c", WRITER, str(path)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env={**os.environ, "PYTHONUNBUFFERED": "1"},
    )
    assert child.stdout is not None
    # Wait until it writes, then let it run on for the random delay, then kill it.
    first = child.stdout.readline()
    assert first, child.stderr.read() if child.stderr else "no output"
    time.sleep(delay_s)
    child.send_signal(signal.SIGKILL)
    child.wait()
    # Read the rest through the same buffered reader as the first line: communicate() would read
    # the pipe beneath it and lose the lines readline() had already buffered past the first (a
    # loaded machine's slow parent finds several waiting: seen as 4 "stored but not printed").
    rest = child.stdout.read()
    assert child.stderr is not None
    child.stderr.read()
    assert child.returncode == -signal.SIGKILL
    printed: dict[int, int] = {}
    for line in (first + rest).splitlines(keepends=True):
        if not line.endswith("\n"):
            continue  # cut off by the kill: its record may or may not be there
        id_text, index_text = line.split()
        printed[int(id_text)] = int(index_text)
    assert len(printed) > 1
    with sqlite3.connect(path) as db:
        assert db.execute("PRAGMA integrity_check").fetchone()[0] == "ok"
    with RunLog(path) as log:
        assert log.integrity_check() == "ok"
        stored = {r.id: r for r in log.records()}
    missing = set(printed) - set(stored)
    assert not missing, f"records committed but lost after SIGKILL at {delay_s:.2f} s: {sorted(missing)[:10]}"
    for rid, i in printed.items():
        r = stored[rid]
        assert (r.seed, r.run_index, r.plan, r.robot) == (i, i, f"plan{i % 7}", f"a{i % 5}")
        assert r.note == "x" * (i % 200)
        assert (r.outcome == "failure") == (i % 3 == 0)
    # At most the one record being written when the kill came is stored but not printed.
    assert len(stored) - len(printed) <= 1
    # The log takes new records after the crash.
    with RunLog(path) as log:
        log.add(RunRecord(plan="after", kind="physical", outcome="success"))
        assert log.records(plan="after")


def test_a_folder_is_not_a_run_log(tmp_path: Path) -> None:
    with pytest.raises(RunLogError, match="is a folder"):
        RunLog(tmp_path)


def test_a_locked_run_log_waits_as_long_as_told_then_says_so(tmp_path: Path) -> None:
    """Another writer holds the write lock: the write waits ``wait_s`` and then names the file
    and the lock (instead of SQLite's bare 'database is locked')."""
    path = tmp_path / "runs.sqlite3"
    RunLog(path).close()
    other = sqlite3.connect(path, isolation_level=None)
    other.execute("BEGIN IMMEDIATE")
    try:
        with RunLog(path, wait_s=0.05) as log:
            with pytest.raises(RunLogError, match="in use by another writer") as e:
                log.add(RunRecord(plan="snake", kind="physical", outcome="success"))
            assert str(path) in str(e.value)
    finally:
        other.execute("ROLLBACK")
        other.close()
    with RunLog(path, wait_s=0.05) as log:  # free again
        log.add(RunRecord(plan="snake", kind="physical", outcome="success"))
        assert log.count() == 1


@pytest.mark.parametrize("value,ok", [("0.5", True), ("0", True), ("soon", False), ("-1", False), ("nan", False)])
def test_the_wait_comes_from_the_environment(monkeypatch: pytest.MonkeyPatch, value: str, ok: bool) -> None:
    from ozomapf.runlog import wait_seconds

    monkeypatch.setenv("OZOMAPF_RUNLOG_WAIT_S", value)
    if ok:
        assert wait_seconds() == float(value)
    else:
        with pytest.raises(RunLogError, match="OZOMAPF_RUNLOG_WAIT_S"):
            wait_seconds()
