"""The ``ozomapf`` command itself: help, version, the command registry."""

from __future__ import annotations

import shutil
import subprocess
import sys
import types
from pathlib import Path

import pytest
from conftest import run_cli
from optimal_costs import optimal_soc

import ozomapf
from ozomapf import cli

COMMANDS = ["solve", "validate", "convert", "info", "bench"]


@pytest.mark.parametrize("command", COMMANDS)
def test_every_command_has_help_with_examples(command: str) -> None:
    r = run_cli(command, "--help")
    assert r.code == 0
    assert r.out.startswith(f"usage: ozomapf {command}")
    assert "examples:\n  ozomapf " + command in r.out


def test_top_level_help_and_version() -> None:
    r = run_cli("--help")
    assert r.code == 0
    for command in COMMANDS:
        assert f"    {command} " in r.out
    assert "Exit codes: 0 success; 1 no plan found or plan not valid; 2 unreadable input" in r.out
    v = run_cli("--version")
    assert (v.code, v.out.strip()) == (0, f"ozomapf {ozomapf.__version__}")
    assert run_cli().code == 2  # a command is required


def test_listed_modules_that_do_not_exist_yet_are_skipped(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(cli, "COMMAND_MODULES", ["info", "not_written_yet"])
    assert [m.__name__ for m in cli._command_modules()] == ["ozomapf.cli.info"]


def test_a_listed_module_whose_own_import_fails_is_not_hidden(monkeypatch: pytest.MonkeyPatch) -> None:
    def failing_import(name: str) -> types.ModuleType:
        raise ModuleNotFoundError("No module named 'some_dependency'", name="some_dependency")

    monkeypatch.setattr(cli, "COMMAND_MODULES", ["info"])
    monkeypatch.setattr(cli.importlib, "import_module", failing_import)
    with pytest.raises(ModuleNotFoundError, match="some_dependency"):
        cli._command_modules()


def test_console_script_and_python_m(tmp_path: Path) -> None:
    exe = shutil.which("ozomapf") or str(Path(sys.executable).parent / "ozomapf")
    p = subprocess.run([exe, "solve", "ordering", "--format", "lacam"], capture_output=True, text=True, timeout=60)
    best = optimal_soc("ordering", "standard")
    assert p.returncode == 0 and p.stdout.startswith("agents=3") and f"sum-of-costs {best}" in p.stderr
    m = subprocess.run([sys.executable, "-m", "ozomapf.cli", "info", "ordering"], capture_output=True, text=True)
    assert m.returncode == 0 and "agents:     3" in m.stdout
    # A closed pipe (ozomapf ... | head -1) ends quietly.
    head = subprocess.run(f"'{exe}' solve snake | head -1", shell=True, capture_output=True, text=True, timeout=60)
    assert head.stdout == "{\n" and "Traceback" not in head.stderr
