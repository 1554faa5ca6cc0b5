"""A corpus of bad command lines and files (issue 16), each run as a real subprocess of the
installed ``ozomapf``: the exact exit code (2 bad input or unusable output, 1 a plan that is not
valid or cannot be drawn), stderr naming the file or the option, and never a traceback.

Every case runs on tiny maps with one run and short limits: the corpus takes seconds. A case is
``(id, argv, exit code, words stderr must hold)``; ``{d}`` in an argument is the corpus folder,
and a few cases name a setup (a closed stdout, a full stdout, a locked run log)."""

from __future__ import annotations

import concurrent.futures
import contextlib
import os
import shutil
import sqlite3
import subprocess
import sys
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path

import pytest
from conftest import DATA, run_cli

from ozomapf.runlog import RunLog

EXE = shutil.which("ozomapf") or str(Path(sys.executable).parent / "ozomapf")
HUGE = "9" * 30
UTF16_TOML = "[display]\ntile_mm = 40\n".encode("utf-16")
GARBAGE = bytes(range(256)) * 4
DEEP_JSON = "[" * 100_000


@dataclass
class Case:
    id: str
    argv: list[str]
    code: int
    words: list[str]
    setup: str | None = None  # "close-stdout", "full-stdout", "locked-runlog"
    absent: list[str] = field(default_factory=list)  # words stderr must not hold


def case(
    id: str, argv: str | list[str], code: int, *words: str, setup: str | None = None, absent: tuple[str, ...] = ()
) -> Case:
    return Case(id, argv.split() if isinstance(argv, str) else argv, code, list(words), setup, list(absent))


#: The files of the corpus folder: name -> bytes or text.
FILES: dict[str, str | bytes] = {
    "u16.toml": UTF16_TOML,
    "u16.json": '{"schema": "ozomapf.plan/1"}'.encode("utf-16"),
    "deep.json": DEEP_JSON,
    "garbage.bin": GARBAGE,
    "garbage.toml": GARBAGE,
    "garbage.sqlite3": GARBAGE,
    "bad-utf8.toml": b'title = "caf\xe9"\nwidth = 3\n',
    "empty.toml": "",
    "empty.json": "",
    "truncated.json": '{"schema": "ozomapf.plan/1", "agents": [{"name": "a1", "path": [[0, 0',
    "wrongtypes.json": '{"schema": "ozomapf.plan/1", "agents": "everyone"}',
    "list.json": "[1, 2, 3]",
    "3x3_2a_jump.txt": "agents=2\nsolution=\n0:(0,1),(1,0),\n1:(2,1),(1,1),\n2:(1,1),(1,2),\n3:(2,1),(1,2),\n",
    "badprofile.toml": '[display]\ntile_mm = 50\n\n[bars]\nwidth_mm = "wide"\n',
    "unknownkey-profile.toml": "[display]\ntile_size = 50\n",
    "noise-1e308.toml": "[speed]\nbias_sd = 1e308\n",
    "noise-1e305.toml": "[speed]\nenabled = true\nbias_sd = 1e305\n",
    "noise-nan.toml": "[color]\nmisread_p = nan\n",
    "noise-negative.toml": "[placement]\nposition_sd_mm = -1.0\n",
    "noise-inf.toml": "[speed]\njitter_period_s = inf\n",
    "noise-p.toml": "[intersection]\nmiss_p = 1.5\n",
    "noise-sum.toml": "[uturn]\nskip_p = 0.7\ntwice_p = 0.7\n",
    "noise-unknown.toml": "[speed]\nbias = 0.01\n",
    "noise-type.toml": '[start]\nspread_s = "soon"\n',
    "noise-spread.toml": "[start]\nspread_s = 1e9\n",
    "program.ozocode": GARBAGE,
    "m.map": "type octile\nheight 2\nwidth 3\nmap\n...\n...\n",
    "m.scen": "version 1\n0\tm.map\t3\t2\t0\t0\t2\t1\t3\n",
}

D = "{d}"
J = f"{D}/3x3_2a_jump.txt"

CASES: list[Case] = [
    # --preset bogus, wherever a preset is taken
    case("preset show", "show snake --preset bogus --no-browser", 2, "--preset", "bogus"),
    case("preset export-show", f"export-show 2x2_1a --preset bogus -o {D}/x.html", 2, "--preset", "bogus"),
    case("preset simulate", "simulate 2x2_1a --preset bogus", 2, "--preset", "bogus"),
    case("preset experiment", "experiment 2x2_1a --runs 1 --no-plot --preset bogus", 2, "--preset", "bogus"),
    case("preset demo", "demo --preset bogus --no-browser", 2, "--preset", "bogus"),
    case("preset export-map", f"export-map 2x2_1a --preset bogus -o {D}/m.svg", 2, "--preset"),
    # ports out of range
    case("port 70000", "show snake --port 70000 --no-browser", 2, "--port", "70000"),
    case("port -1", "show snake --port -1 --no-browser", 2, "--port", "-1"),
    case("port replay", "simulate 2x2_1a --replay --port 99999 --no-browser", 2, "--port"),
    case("port edit", "edit 2x2_1a --port 65536 --no-browser", 2, "--port"),
    # UTF-16 and other non-UTF-8 files
    case("utf16 profile", f"export-show 2x2_1a --profile {D}/u16.toml -o {D}/x.html", 2, "u16.toml", "UTF-16"),
    case("utf16 timing", f"program primitives 3x3_2a --timing {D}/u16.toml -o {D}/progs", 2, "u16.toml", "UTF-8"),
    case("utf16 noise", f"simulate 2x2_1a --noise {D}/u16.toml", 2, "u16.toml", "UTF-16"),
    case("utf16 plan", f"record {D}/u16.json --success --runlog {D}/r1.sqlite3", 2, "u16.json"),
    case("bad utf-8 instance", f"solve {D}/bad-utf8.toml", 2, "bad-utf8.toml"),
    case("binary instance", f"info {D}/garbage.toml", 2, "garbage.toml"),
    case("binary program", f"simulate 2x2_1a --program {D}/program.ozocode", 2, "program.ozocode"),
    # very large integers
    case("seed simulate", f"simulate 2x2_1a --seed {HUGE}", 2, "--seed"),
    case("seed solve", f"solve 2x2_1a --seed {HUGE}", 2, "--seed"),
    case("seed desync", f"desync --seed {HUGE}", 2, "--seed"),
    case("run-index", f"simulate 2x2_1a --run-index {HUGE}", 2, "--run-index"),
    case("runs experiment", f"experiment 2x2_1a --runs {HUGE} --no-plot", 2, "--runs"),
    case("runs desync", f"desync --runs {HUGE}", 2, "--runs"),
    case("threads", f"experiment 2x2_1a --runs 1 --threads {HUGE} --no-plot", 2, "--threads"),
    case("agents", f"solve {D}/m.map --scen {D}/m.scen --agents {HUGE}", 2, "--agents"),
    case("size", f"solve {DATA}/8x3_6a_swap.ozomap --size {HUGE}x3", 2, "--size"),
    case("k-robust solve", f"solve 2x2_1a --k-robust {HUGE}", 2, "--k-robust"),
    case("k-robust validate", f"validate 2x2_1a {D}/empty.json --k-robust {HUGE}", 2, "--k-robust"),
    # negative, NaN and infinite numbers
    case("seed negative", "solve 2x2_1a --seed -1", 2, "--seed"),
    case("runs zero", "experiment 2x2_1a --runs 0 --no-plot", 2, "--runs"),
    case("time-limit nan", "solve 2x2_1a --time-limit nan", 2, "--time-limit"),
    case("time-limit inf", "solve 2x2_1a --time-limit inf", 2, "--time-limit"),
    case("time-limit 1e308", "solve 2x2_1a --time-limit 1e308", 2, "--time-limit"),
    case("time-limit negative", "simulate 2x2_1a --time-limit -5", 2, "--time-limit"),
    case("suboptimality inf", "solve 2x2_1a --suboptimality inf", 2, "--suboptimality"),
    case("render time nan", f"render 2x2_1a --time nan -o {D}/f.png", 2, "--time"),
    case("fps inf", f"render 2x2_1a -o {D}/v.mp4 --fps inf", 2, "--fps"),
    case("scale nan", f"export-show 2x2_1a --scale nan -o {D}/x.html", 2, "--scale"),
    case("scale zero", f"export-show 2x2_1a --scale 0 -o {D}/x.html", 2, "--scale"),
    case("scale huge", f"export-show 2x2_1a --scale 1e300 -o {D}/x.html", 2, "--scale"),
    # a --scale the profile does not allow: the option named, not a generated file's line
    case(
        "scale 0.41", "show snake --scale 0.41 --no-browser", 2, "--scale 0.41", "smallest scale", absent=("profile:",)
    ),
    # --runlog that cannot be a run log
    case("runlog folder record", f"record 2x2_1a --success --runlog {D}", 2, "is a folder"),
    case("runlog folder experiment", f"experiment 2x2_1a --runs 1 --no-plot --runlog {D}", 2, "is a folder"),
    case("runlog folder report", f"report --runlog {D}", 2, "is a folder"),
    case("runlog folder simulate", f"simulate 2x2_1a --runlog {D}", 2, "is a folder"),
    case(
        "runlog unwritable record", "record 2x2_1a --success --runlog /proc/ozomapf.sqlite3", 2, "/proc/ozomapf.sqlite3"
    ),
    case(
        "runlog unwritable experiment",
        "experiment 2x2_1a --runs 1 --no-plot --runlog /proc/ozomapf.sqlite3",
        2,
        "/proc/ozomapf.sqlite3",
    ),
    case("runlog missing report", f"report --runlog {D}/none.sqlite3", 2, "none.sqlite3", "no run log yet"),
    case("runlog garbage", f"report --runlog {D}/garbage.sqlite3", 2, "garbage.sqlite3", "not an ozomapf run log"),
    case(
        "runlog locked",
        f"record 2x2_1a --success --runlog {D}/locked.sqlite3",
        2,
        "locked.sqlite3",
        "in use by another writer",
        setup="locked-runlog",
    ),
    # record: what the instance does not have
    case("record deep json", f"record {D}/deep.json --success --runlog {D}/r2.sqlite3", 2, "deep.json"),
    case("record robot", f"record 2x2_1a --fail --robot zz9 --class collision --runlog {D}/r3.sqlite3", 2, "zz9"),
    case("record nosuch", f"record nosuch --success --runlog {D}/r4.sqlite3", 2, "nosuch"),
    case("record truncated", f"record {D}/truncated.json --success --runlog {D}/r5.sqlite3", 2, "truncated.json"),
    case("record folder", f"record {D} --success --runlog {D}/r6.sqlite3", 2, "is a folder"),
    # unusable output
    case("stdout closed solve", "solve 2x2_1a", 2, "standard output", setup="close-stdout"),
    case("stdout closed info", "info 2x2_1a", 2, "standard output", setup="close-stdout"),
    case("stdout full solve", "solve 2x2_1a", 2, "standard output", setup="full-stdout"),
    case("stdout full info", "info --list", 2, "standard output", setup="full-stdout"),
    case("-o /dev/full", "solve 2x2_1a -o /dev/full", 2, "/dev/full"),
    case("-o unwritable folder", "solve 2x2_1a -o /proc/plan.json", 2, "/proc/plan.json", absent=(".tmp",)),
    case("-o unwritable html", "export-show 2x2_1a -o /proc/show.html", 2, "/proc/show.html", absent=(".tmp",)),
    case("-o folder", f"solve 2x2_1a -o {D}", 2, "is a folder"),
    case("-o missing folder", f"solve 2x2_1a -o {D}/no/such/plan.json", 2, "plan.json", "does not exist"),
    case("--json unwritable", "simulate 2x2_1a --json /proc/run.json", 2, "/proc/run.json"),
    case("convert unwritable", "convert 2x2_1a -o /proc/m.toml", 2, "/proc/m.toml", absent=(".tmp",)),
    case("export-map unwritable", "export-map 2x2_1a --no-labels -o /proc/m.svg", 2, "/proc/m.svg", absent=(".tmp",)),
    case("plot unwritable", "experiment 2x2_1a --runs 1 --plot /proc/p.png", 2, "/proc/p.png"),
    case("convert binary", f"convert {D}/garbage.toml -o {D}/m.toml", 2, "garbage.toml"),
    # plans that are not valid or cannot be drawn: exit 1
    case("jump show", f"show 3x3_2a {J} --allow-invalid --no-browser", 1, "cannot be drawn", "jumps"),
    case("jump export-show", f"export-show 3x3_2a {J} --allow-invalid -o {D}/j.html", 1, "cannot be drawn"),
    case("jump render", f"render 3x3_2a {J} --allow-invalid --time 1 -o {D}/j.png", 1, "cannot be drawn"),
    case("jump without allow-invalid", f"export-show 3x3_2a {J} -o {D}/j.html", 1, "not valid", "jumps"),
    case("jump simulate", f"simulate 3x3_2a {J}", 1, "not valid"),
    # noise strengths out of their physical range: file, line and key
    case("noise 1e308", f"simulate 2x2_1a --noise {D}/noise-1e308.toml", 2, "noise-1e308.toml:2:", "speed.bias_sd"),
    case(
        "noise 1e305 experiment",
        f"experiment 2x2_1a --runs 1 --no-plot --noise {D}/noise-1e305.toml",
        2,
        "noise-1e305.toml:3:",
        "speed.bias_sd",
    ),
    case("noise nan", f"simulate 2x2_1a --noise {D}/noise-nan.toml", 2, "noise-nan.toml:2:", "color.misread_p"),
    case("noise negative", f"simulate 2x2_1a --noise {D}/noise-negative.toml", 2, "noise-negative.toml:2:"),
    case("noise inf", f"simulate 2x2_1a --noise {D}/noise-inf.toml", 2, "noise-inf.toml:2:", "jitter_period_s"),
    case("noise p", f"simulate 2x2_1a --noise {D}/noise-p.toml", 2, "noise-p.toml:2:", "intersection.miss_p"),
    case("noise sum", f"simulate 2x2_1a --noise {D}/noise-sum.toml", 2, "noise-sum.toml:2:", "skip_p + uturn.twice_p"),
    case("noise spread", f"simulate 2x2_1a --noise {D}/noise-spread.toml", 2, "noise-spread.toml:2:", "spread_s"),
    case("noise unknown key", f"simulate 2x2_1a --noise {D}/noise-unknown.toml", 2, "noise-unknown.toml:2:"),
    case("noise wrong type", f"simulate 2x2_1a --noise {D}/noise-type.toml", 2, "noise-type.toml:2:"),
    case("noise binary", f"simulate 2x2_1a --noise {D}/garbage.toml", 2, "garbage.toml"),
    case("noise folder", f"simulate 2x2_1a --noise {D}", 2, "--noise"),
    case("noise missing", f"experiment 2x2_1a --runs 1 --no-plot --noise {D}/none.toml", 2, "none.toml"),
    # profiles: the user's file named, not "profile"
    case(
        "profile bad value", f"export-show 2x2_1a --profile {D}/badprofile.toml -o {D}/x.html", 2, "badprofile.toml:5:"
    ),
    case(
        "profile unknown key",
        f"simulate 2x2_1a --profile {D}/unknownkey-profile.toml",
        2,
        "unknownkey-profile.toml",
        absent=("profile:",),
    ),
    case("profile folder", f"export-show 2x2_1a --profile {D} -o {D}/x.html", 2, "is a folder"),
    case("profile missing", f"export-show 2x2_1a --profile {D}/none.toml -o {D}/x.html", 2, "none.toml"),
    # instance and plan files that are not what they say
    case("empty instance", f"solve {D}/empty.toml", 2, "empty.toml"),
    case("missing instance", f"solve {D}/none.toml", 2, "none.toml"),
    case("folder instance", f"solve {D}", 2, D),
    case("binary plan", f"validate 2x2_1a {D}/garbage.bin", 2, "garbage.bin"),
    case("empty plan", f"validate 2x2_1a {D}/empty.json", 2, "empty.json"),
    case("truncated plan", f"validate 2x2_1a {D}/truncated.json", 2, "truncated.json"),
    case("wrong types plan", f"validate 2x2_1a {D}/wrongtypes.json", 2, "wrongtypes.json"),
    case("list plan", f"validate 2x2_1a {D}/list.json", 2, "list.json"),
    case("deep plan", f"validate 2x2_1a {D}/deep.json", 2, "deep.json"),
    case("folder plan", f"validate 2x2_1a {D}", 2, D),
    case("deep plan show", f"export-show {D}/deep.json -o {D}/x.html", 2, "deep.json"),
    case("truncated plan simulate", f"simulate {D}/truncated.json", 2, "truncated.json"),
]


def _materialise(d: Path) -> None:
    for name, content in FILES.items():
        path = d / name
        if isinstance(content, bytes):
            path.write_bytes(content)
        else:
            path.write_text(content, encoding="utf-8")
    locked = d / "locked.sqlite3"
    with RunLog(locked):
        pass


@pytest.fixture(scope="module")
def corpus(tmp_path_factory: pytest.TempPathFactory) -> Path:
    d = tmp_path_factory.mktemp("corpus")
    _materialise(d)
    return d


@contextlib.contextmanager
def locked_runlog(d: Path) -> Iterator[None]:
    """Another writer holding the run log's write lock while the case runs."""
    other = sqlite3.connect(d / "locked.sqlite3", isolation_level=None)
    other.execute("BEGIN IMMEDIATE")
    try:
        yield
    finally:
        other.execute("ROLLBACK")
        other.close()


@pytest.fixture(scope="module")
def outcomes(corpus: Path) -> dict[str, tuple[int, str, str]]:
    """Every case's (exit code, stdout, stderr), run two at a time (each is a process start and
    a little work: the corpus takes half the time)."""
    with concurrent.futures.ThreadPoolExecutor(max_workers=2) as pool:
        futures = {c.id: pool.submit(run_case, c, corpus) for c in CASES}
        return {k: f.result() for k, f in futures.items()}


def run_case(c: Case, d: Path) -> tuple[int, str, str]:
    if c.setup == "locked-runlog":
        with locked_runlog(d):
            return _run(c, d)
    return _run(c, d)


def _run(c: Case, d: Path) -> tuple[int, str, str]:
    argv = [a.replace("{d}", str(d)) for a in c.argv]
    env = dict(os.environ, OZOMAPF_RUNLOG_WAIT_S="0.2", OZOMAPF_RUNLOG=str(d / "default.sqlite3"))
    env["HOME"] = str(d)
    if c.setup == "close-stdout":
        # As a shell runs `ozomapf ... >&-`: descriptor 1 closed before the program starts.
        shell = ["/bin/sh", "-c", 'exec "$0" "$@" >&-', EXE, *argv]
        p = subprocess.run(shell, stderr=subprocess.PIPE, text=True, env=env, cwd=d, timeout=90)
        return p.returncode, "", p.stderr
    if c.setup == "full-stdout":
        with open("/dev/full", "w") as full:
            p = subprocess.run([EXE, *argv], stdout=full, stderr=subprocess.PIPE, text=True, env=env, cwd=d, timeout=90)
        return p.returncode, "", p.stderr
    p = subprocess.run([EXE, *argv], capture_output=True, text=True, env=env, cwd=d, timeout=90)
    return p.returncode, p.stdout, p.stderr


def test_the_corpus_is_large_and_every_id_is_one_case() -> None:
    assert len(CASES) >= 60
    assert len({c.id for c in CASES}) == len(CASES)


@pytest.mark.parametrize("c", CASES, ids=[c.id for c in CASES])
def test_bad_input(c: Case, corpus: Path, outcomes: dict[str, tuple[int, str, str]]) -> None:
    code, out, err = outcomes[c.id]
    shown = f"ozomapf {' '.join(c.argv)}\nexit {code}\nstdout: {out[-500:]}\nstderr: {err[-2000:]}"
    assert "Traceback" not in err + out, shown
    assert code == c.code, shown
    for w in c.words:
        assert w.replace("{d}", str(corpus)) in err, shown
    for w in c.absent:
        assert w not in err, shown
    assert "error: " in err, shown  # a message, not silence


def test_the_scale_an_error_suggests_works_and_a_smaller_one_does_not(tmp_path: Path) -> None:
    """The smallest scale the --scale error names is the edge: it compiles, 0.01 less does not."""
    out = tmp_path / "x.html"
    r = run_cli("export-show", "snake", "--scale", "0.41", "-o", out)
    assert r.code == 2 and "--scale 0.41: " in r.err and not out.exists(), r.err
    suggested = float(r.err.rsplit("--scale ", 1)[1].split()[0])
    assert 0.41 < suggested < 1.0
    assert run_cli("export-show", "snake", "--scale", str(suggested), "-o", out).code == 0
    below = run_cli("export-show", "snake", "--scale", f"{suggested - 0.01:.2f}", "-o", out)
    assert below.code == 2 and "--scale" in below.err
