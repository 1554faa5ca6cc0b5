"""Runs the Python form of an Ozobot program in the twin, through a stand-in for Ozobot's
``ozobot-evo`` API.

``ozomapf program reflex -o reflex.py`` (and ``program primitives --format py``) write programs
for Ozobot's Python runtime: ``async`` code that does ``from ozobot.evo import EvoHandle``,
``from ozobot.linefollower import Direction, NamedColor`` and drives the robot with
``await evo.follow_line(direction)``, ``evo.data.line_following_speed.write(v)``,
``evo.data.surface_color.read()``, ``evo.rotate``, ``evo.move``, ``evo.set_velocity`` and
``asyncio.sleep``. :class:`EvoProgram` runs such a file as one simulated robot's controller: the
twin (``ozomapf._core.simulate_show_controlled``) asks it for the robot's next action whenever the
last one has completed, exactly as it asks the interpreter of an ``.ozocode`` program, so the two
forms of one program give the same run.

This is the fallback for when Ozobot's library cannot run (it needs Python 3.13; see
:mod:`.evo_library`, which runs the program through the real ``ozobot-evo`` and says which of
the two ran). How: the file is executed as the main module, as the editor does, with
``ozobot.evo`` and ``ozobot.linefollower`` resolved to the stand-ins below and an ``asyncio``
whose ``run`` hands over the coroutine the program starts (``asyncio.run(main())``) to be
driven by hand. Like the editor's web runtime, ``EvoHandle`` needs the robot's name. Every API
call that takes time in the world awaits a request; the coroutine then yields that request to
:meth:`EvoProgram.step`, which returns it to the twin as the robot's action, and resumes the
coroutine with the action's result at the next step (``follow_line`` returns the ways at the
intersection reached, as the real one does). Calls that take no time (reading the colour,
setting the speed) are answered at once from the twin's view of the robot. Only the names the
published API 0.3.2 has are provided; a program that uses another gets an ``AttributeError``
naming it.

The program is the user's own code and runs with this process's rights, as it would on their
computer with the real library.
"""

from __future__ import annotations

import asyncio
import builtins
import enum
import math
import traceback
import types
from collections.abc import Coroutine, Generator
from pathlib import Path
from typing import Any

#: The Evo's wheel track, mm (the twin's RobotParams.track_mm): the API's angular speed in
#: degrees per second is a wheel speed of ``angular * pi * track / 360`` mm/s.
TRACK_MM = 23.0


class Direction(enum.Flag):
    """``ozobot.linefollower.Direction``."""

    BACKWARD = enum.auto()
    LEFT = enum.auto()
    RIGHT = enum.auto()
    STRAIGHT = enum.auto()


_WAY_NAMES = {
    Direction.STRAIGHT: "forward",
    Direction.LEFT: "left",
    Direction.RIGHT: "right",
    Direction.BACKWARD: "backward",
}


class Color:
    """A colour the sensor reads; the five the API names are :class:`NamedColor`'s members."""

    def __init__(self, name: str) -> None:
        self.name = name

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Color) and other.name == self.name

    def __hash__(self) -> int:
        return hash(self.name)

    def __repr__(self) -> str:
        return f"Color({self.name!r})"


class NamedColor:
    """``ozobot.linefollower.NamedColor``: the API names these five colours only."""

    BLACK = Color("black")
    BLUE = Color("blue")
    GREEN = Color("green")
    RED = Color("red")
    WHITE = Color("white")


class Sample:
    """A reading: ``.value``."""

    def __init__(self, value: Any) -> None:
        self.value = value


class _Request:
    """An action that takes time in the world: awaiting it hands it to the driver."""

    def __init__(self, action: tuple[Any, ...]) -> None:
        self.action = action

    def __await__(self) -> Generator[_Request, Any, Any]:
        return (yield self)


class _Region:
    def __init__(self, robot: _StandInEvo, what: str) -> None:
        self._robot, self._what = robot, what

    async def read(self) -> Sample:
        if self._what != "surface_color":
            raise AttributeError(f"the twin's stand-in cannot read {self._what}")
        return Sample(Color(self._robot.view().surface_color()))

    async def write(self, value: float) -> None:
        if self._what != "line_following_speed":
            raise AttributeError(f"the twin's stand-in cannot write {self._what}")
        self._robot.view().set_line_follow_speed(float(value))


class _Memory:
    def __init__(self, robot: _StandInEvo) -> None:
        self.surface_color = _Region(robot, "surface_color")
        self.line_following_speed = _Region(robot, "line_following_speed")


class _StandInEvo:
    """``ozobot.evo.Evo``, on a twin robot."""

    def __init__(self) -> None:
        self._view: Any = None
        self.data = _Memory(self)

    def __getattr__(self, name: str) -> Any:
        raise AttributeError(
            f"the twin's stand-in for ozobot-evo has no Evo.{name} (it runs follow_line, move, rotate, "
            "set_velocity(0, 0, 0), data.surface_color.read() and data.line_following_speed.write())"
        )

    def view(self) -> Any:
        if self._view is None:
            raise RuntimeError("the program used the robot before it was started")
        return self._view

    async def follow_line(self, direction: Direction = Direction.STRAIGHT) -> Direction:
        """Follows the line to the next intersection or line end; the ways found there."""
        self.view().choose_direction(_direction_name(direction))
        await _Request(("follow_line",))
        view = self.view()
        ways = Direction(0)
        for d, name in _WAY_NAMES.items():
            if view.way_available(name):
                ways |= d
        return ways

    async def set_velocity(self, linear_mmps: float, angular_degps: float, duration_s: float = 0.0) -> None:
        if (linear_mmps, angular_degps, duration_s) != (0, 0, 0):
            raise NotImplementedError("the twin's stand-in runs set_velocity(0, 0, 0) (stop) only")
        await _Request(("stop",))

    async def move(self, distance_mm: float, speed_mmps: float) -> None:
        await _Request(("move", float(distance_mm), float(speed_mmps)))

    async def rotate(self, angle_deg: float, angular_speed_degps: float) -> None:
        wheel_mm_s = float(angular_speed_degps) * math.pi * TRACK_MM / 360.0
        await _Request(("rotate", float(angle_deg), wheel_mm_s))


def _direction_name(d: Direction) -> str:
    name = _WAY_NAMES.get(d)
    if name is None:
        raise ValueError(f"follow_line takes one direction, not {d!r}")
    return name


class MissingRobotSelectorError(Exception):
    """``ozobot.linefollower.driver.web.exceptions.MissingRobotSelectorError``: the editor's web
    runtime opens a robot by its name only."""


class _EvoHandle:
    """``ozobot.evo.EvoHandle``: ``async with EvoHandle(name=...) as evo`` gives the robot."""

    robot: _StandInEvo

    def __init__(self, *, address: str | None = None, id: str | None = None, name: str | None = None) -> None:
        self.address, self.id, self.name = address, id, name

    async def __aenter__(self) -> _StandInEvo:
        if not self.name:
            raise MissingRobotSelectorError("Cannot select robot, selector parameter missing: name")
        if self.address is not None or self.id is not None:
            raise ValueError("the editor's web runtime selects a robot by name only")
        return self.robot

    async def __aexit__(self, *exc: object) -> None:
        return None


async def _sleep(t_s: float, result: Any = None) -> Any:
    await _Request(("delay", float(t_s)))
    return result


class ProgramError(ValueError):
    """The Python program cannot be run: ``str(e)`` is ``file:line: problem``."""


def _program_error(filename: str, e: BaseException) -> ProgramError:
    """``e`` raised by the program, as ``file:line: Kind: message`` at the program's own line."""
    line = getattr(e, "lineno", None) if isinstance(e, SyntaxError) else None
    for frame in traceback.extract_tb(e.__traceback__):
        if frame.filename == filename:
            line = frame.lineno
    where = f"{filename}:{line}" if line is not None else filename
    return ProgramError(f"{where}: {type(e).__name__}: {e}")


class EvoProgram:
    """One robot's controller running a Python program (its source text) through the stand-in.

    ``step(view)`` is what the twin calls (``ozomapf._core.simulate_show_controlled``): it gives
    the next action as a tuple. An error in the program is a :class:`ProgramError` naming the
    program's file and line (the twin raises it once the run is over).
    """

    def __init__(self, source: str, filename: str = "<program>") -> None:
        self.filename = filename
        self.robot = _StandInEvo()
        handle = type("EvoHandle", (_EvoHandle,), {"robot": self.robot})
        evo_mod = types.ModuleType("ozobot.evo")
        evo_mod.EvoHandle = handle  # type: ignore[attr-defined]
        lf_mod = types.ModuleType("ozobot.linefollower")
        lf_mod.Direction = Direction  # type: ignore[attr-defined]
        lf_mod.NamedColor = NamedColor  # type: ignore[attr-defined]
        # The program's `asyncio`: the stand-in's sleep, and a `run` that hands the coroutine to
        # this controller instead of running it (the program starts itself with
        # `asyncio.run(main())` at module level, as in the editor; nothing else is patched).
        started: list[Coroutine[Any, Any, Any]] = []
        shim = types.ModuleType("asyncio")
        shim.__dict__.update(vars(asyncio))
        shim.sleep = _sleep  # type: ignore[attr-defined]
        shim.run = lambda main, **_: started.append(main)  # type: ignore[attr-defined]
        stand_ins = {
            "ozobot": types.ModuleType("ozobot"),
            "ozobot.evo": evo_mod,
            "ozobot.linefollower": lf_mod,
            "asyncio": shim,
        }
        real_import = builtins.__import__

        def import_(name: str, globals: Any = None, locals: Any = None, fromlist: Any = (), level: int = 0) -> Any:
            if name in stand_ins:
                return stand_ins[name if fromlist else name.split(".")[0]]
            return real_import(name, globals, locals, fromlist, level)

        namespace: dict[str, Any] = {
            "__name__": "__main__",
            "__file__": filename,
            "__builtins__": {**vars(builtins), "__import__": import_},
        }
        try:
            exec(compile(source, filename, "exec"), namespace)
        except Exception as e:
            raise _program_error(filename, e) from e
        if not started:
            raise ProgramError(
                f"{filename}: the program starts nothing (an ozobot-evo program ends with asyncio.run(main()))"
            )
        self._coroutine: Coroutine[Any, Any, Any] = started[0]
        self._done = False

    @classmethod
    def from_file(cls, path: str | Path) -> EvoProgram:
        p = Path(path)
        return cls(p.read_text(encoding="utf-8"), str(p))

    def step(self, view: Any) -> tuple[Any, ...]:
        if self._done:
            return ("finished",)
        self.robot._view = view
        try:
            request = self._coroutine.send(None)
        except StopIteration:
            self._done = True
            return ("finished",)
        except Exception as e:
            self._done = True
            raise _program_error(self.filename, e) from e
        finally:
            self.robot._view = None
        if not isinstance(request, _Request):
            raise RuntimeError(
                f"{self.filename}: the program awaited {request!r}; in the twin only the robot's "
                "actions and asyncio.sleep take time"
            )
        return request.action
