"""Runs the Python form of a program in the twin through Ozobot's own library, ``ozobot-evo``.

``ozobot-evo`` 0.3.2 needs Python 3.13 or newer, ozomapf runs on 3.11: each twin robot's
program runs in a child process of the environment ``scripts/evo-env`` makes, under the real
library and its web driver (see :mod:`.evo_child`, the editor's side of the web runtime played
by the twin), and :class:`LibraryProgram` is that robot's controller in the twin
(``ozomapf._core.simulate_show_controlled`` calls ``step(view)`` for the next action, as it
calls the ``.ozocode`` interpreter): it relays what the program asks (the surface colour, the
ways at the intersection reached, the line-following speed and direction it sets) to ``view``
and hands back the robot action the program awaits.

:func:`python_controllers` picks the runtime: the real library when its environment is there
(``$OZOMAPF_EVO_PYTHON``, else ``scripts/evo-env``'s default place), else the project's
stand-in (:mod:`.evo_standin`), and says which one ran. ``OZOMAPF_EVO_PYTHON=standin`` asks
for the stand-in.
"""

from __future__ import annotations

import json
import os
import subprocess
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any, Protocol

from .evo_standin import EvoProgram, ProgramError

#: Where the child script lives (run by path: it is not imported on Python 3.11).
CHILD_SCRIPT = Path(__file__).with_name("evo_child.py")
#: The library version the environment pins (scripts/evo-env).
LIBRARY = "ozobot-evo 0.3.2"
STANDIN = "the project's stand-in for ozobot-evo (python/ozomapf/twin/evo_standin.py)"


def default_env_dir() -> Path:
    """Where ``scripts/evo-env`` puts the environment (``$OZOMAPF_EVO_ENV`` overrides)."""
    if os.environ.get("OZOMAPF_EVO_ENV"):
        return Path(os.environ["OZOMAPF_EVO_ENV"])
    cache = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(cache) / "ozomapf" / "evo-env"


def evo_python() -> Path | None:
    """The Python 3.13 interpreter that has Ozobot's library, or ``None``."""
    chosen = os.environ.get("OZOMAPF_EVO_PYTHON")
    if chosen == "standin":
        return None
    path = Path(chosen) if chosen else default_env_dir() / "bin" / "python"
    return path if path.exists() else None


class LibraryProgram:
    """One robot's controller: the Python program run through ``ozobot-evo`` in a child process.

    The child starts at once; ``step(view)`` resumes it until it awaits the robot's next action
    and returns that action. An error of the program is a :class:`ProgramError`
    (``file:line: Kind: message``). :meth:`close` ends the child (the twin may stop asking
    before the program ends).
    """

    def __init__(self, source: str, filename: str, python: Path) -> None:
        self.filename = filename
        self.robot_name: str | None = None
        self._started = False
        self._done = False
        try:
            self._proc = subprocess.Popen(
                [str(python), "-I", str(CHILD_SCRIPT)],
                stdin=subprocess.PIPE,
                stdout=subprocess.PIPE,
                text=True,
                encoding="utf-8",
                bufsize=1,
            )
        except OSError as e:
            raise ProgramError(f"{filename}: cannot start {python} for ozobot-evo: {e}") from None
        self._send({"source": source, "filename": filename})

    def _send(self, msg: dict[str, Any]) -> None:
        assert self._proc.stdin is not None
        self._proc.stdin.write(json.dumps(msg) + "\n")
        self._proc.stdin.flush()

    def _receive(self) -> dict[str, Any]:
        assert self._proc.stdout is not None
        line = self._proc.stdout.readline()
        if not line:
            self._proc.wait()
            raise ProgramError(f"{self.filename}: the ozobot-evo runtime ended (exit {self._proc.returncode})")
        msg: dict[str, Any] = json.loads(line)
        return msg

    def step(self, view: Any) -> tuple[Any, ...]:
        if self._done:
            return ("finished",)
        if self._started:
            self._send({"resume": {d: view.way_available(d) for d in ("forward", "left", "right", "backward")}})
        self._started = True
        while True:
            msg = self._receive()
            if "ask" in msg:
                self._send({"answer": self._answer(view, msg)})
            elif "tell" in msg:
                self._take(view, msg)
            elif "action" in msg:
                return tuple(msg["action"])
            elif "finished" in msg:
                self._done = True
                self.close()
                return ("finished",)
            else:
                self._done = True
                self.close()
                raise ProgramError(str(msg.get("error", msg)))

    def _answer(self, view: Any, msg: dict[str, Any]) -> Any:
        if msg["ask"] == "surface_color":
            return view.surface_color()
        raise ProgramError(f"{self.filename}: the ozobot-evo runtime asked for {msg['ask']!r}")

    def _take(self, view: Any, msg: dict[str, Any]) -> None:
        what = msg["tell"]
        if what == "set_speed":
            view.set_line_follow_speed(float(msg["mm_s"]))
        elif what == "choose":
            view.choose_direction(str(msg["direction"]))
        elif what == "opened":
            self.robot_name = str(msg["name"])
        else:
            raise ProgramError(f"{self.filename}: the ozobot-evo runtime told {what!r}")

    def close(self) -> None:
        if self._proc.poll() is None:
            for f in (self._proc.stdin, self._proc.stdout):
                if f is not None:
                    f.close()
            try:
                self._proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self._proc.kill()
                self._proc.wait()


class Controller(Protocol):
    def step(self, view: Any) -> tuple[Any, ...]: ...


def runtime_name() -> str:
    """What runs a Python program now: the library (with its interpreter) or the stand-in."""
    python = evo_python()
    return f"{LIBRARY} (Python 3.13 at {python})" if python is not None else STANDIN


@contextmanager
def python_controllers(source: str, filename: str, count: int) -> Iterator[tuple[list[Controller], str]]:
    """``count`` controllers running the program ``source`` (named ``filename`` in errors), and
    which runtime runs them (:func:`runtime_name`); the children end with the block."""
    python = evo_python()
    if python is None:
        yield [EvoProgram(source, filename) for _ in range(count)], STANDIN
        return
    controllers: list[LibraryProgram] = []
    try:
        for _ in range(count):
            controllers.append(LibraryProgram(source, filename, python))
        yield list(controllers), runtime_name()
    finally:
        for c in controllers:
            c.close()
