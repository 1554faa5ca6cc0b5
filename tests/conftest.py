"""Shared fixtures: the test data folder and a way to run the command line in-process."""

from __future__ import annotations

import contextlib
import io
import signal
import sys
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import pytest

from ozomapf.cli import main

DATA = Path(__file__).parent / "data"

#: A twin noise stronger than the default (which the calibration may make rarer): runs fail often
#: enough that a test comparing outcomes (threads against Dask, seed against seed) compares
#: failures as well as successes.
NOISY_TOML = "[uturn]\nskip_p = 0.1\ntwice_p = 0.05\n\n[color]\nmisread_p = 0.01\n"
sys.path.insert(0, str(Path(__file__).parent))  # for the mapfcheck helper

# Ctrl-C as a user's terminal delivers it. A suite started in the background of a non-interactive
# shell (nohup, `cmd &`) inherits SIGINT ignored, and then neither this process nor the servers it
# starts would stop on the SIGINT the tests send them: the tests that press Ctrl-C hung there.
# A handler set here is reset to the default in every child at exec, so the children get it too.
if signal.getsignal(signal.SIGINT) == signal.SIG_IGN:
    signal.signal(signal.SIGINT, signal.default_int_handler)


@dataclass
class Result:
    code: int
    out: str
    err: str


def run_cli(*argv: str | Path) -> Result:
    """Runs ``ozomapf ARGV...`` in this process: its exit code, stdout and stderr."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            code = main([str(a) for a in argv])
        except SystemExit as e:  # argparse's usage errors and --help
            code = e.code if isinstance(e.code, int) else 2
    return Result(code, out.getvalue(), err.getvalue())


@pytest.fixture
def cli() -> Callable[..., Result]:
    return run_cli


@pytest.fixture
def data() -> Path:
    return DATA


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    """Runs the browser tests (tests/browser/) last. Their session-wide Playwright instance keeps
    an event loop running in the main thread, which would break later tests that start their own
    Playwright instance or call asyncio.run()."""
    browser_dir = Path(__file__).parent / "browser"
    items.sort(key=lambda item: browser_dir in Path(str(item.path)).parents)
