"""The Python 3.13 side of a twin robot driven by a Python program through Ozobot's own library.

Run as a script by :mod:`ozomapf.twin.evo_library` (never imported by ozomapf, which runs on
Python 3.11): ``python3.13 evo_child.py`` in the environment ``scripts/evo-env`` makes, where
``ozobot-evo`` 0.3.2, ``ozobot-linefollower``, ``ozobot-web`` and pydantic are installed. Only
the standard library is imported here; the robot program imports Ozobot's packages itself.

The program runs as the Ozobot editor runs Python (its web runtime, Pyodide): as the main
module, its own ``asyncio.run(main())`` starting it. Everything between the program and the
robot is Ozobot's code: ``EvoHandle(name=...)`` opens the driver the library's ``get_driver()``
gives in the editor, ``ozobot.evo.driver.web.EvoWebDriver`` (off Pyodide 0.3.2's
``get_driver()`` raises ``NotImplementedError``, so the handle module's ``get_driver`` is pointed
at the web driver, the one thing changed in the library); the web driver turns every call into
the web runtime's remote calls, ``_ozo._rpcCoroutine(robot_name, method, args)``, and validates
the answers with its own pydantic models. This file is that ``_ozo`` module: where the editor's
JavaScript would drive a robot over Bluetooth, it drives one twin robot, over a pipe to the
twin (the parent process, Python 3.11), one action at a time.

The pipe: JSON lines, the first from the parent ``{"source", "filename"}``. The child asks
``{"ask": "surface_color"}`` and gets ``{"answer": name}``; it tells the firmware's settings
without waiting, ``{"tell": "set_speed", "mm_s"}``, ``{"tell": "choose", "direction"}`` (and
``{"tell": "opened", "name"}``, the robot's name the program opened); an action that takes time
in the world is ``{"action": [...]}`` (the twin's controller tuple: ``follow_line``, ``stop``,
``move``, ``rotate``, ``delay``) and the child waits for ``{"resume": ways}``, sent when the
twin has completed it, with the ways at the robot's place then (``{"forward": bool, ...}``).
The end is ``{"finished": true}`` or ``{"error": "file:line: Kind: message"}``.
The program's own output goes to standard error (standard output carries the pipe).

Time: the program's event loop runs on the twin's clock. Its timers (``asyncio.sleep``) are
real asyncio timers; when nothing but a timer is left to do, the loop's selector asks the twin
for a delay of exactly the time to that timer (to the nanosecond), and the loop's clock moves
on by it. The robot's actions run one at a time, in the order the program awaits them.
"""

from __future__ import annotations

import asyncio
import contextlib
import json
import math
import os
import selectors
import sys
import traceback
import types
from typing import Any

#: The Evo's wheel track, mm (the twin's RobotParams.track_mm, and ozobot-evo's geometry).
TRACK_MM = 23.0

_COLORS = {"black": "Black", "red": "Red", "green": "Green", "blue": "Blue", "white": "White"}
_WEB_WAYS = {"Straight": "forward", "Left": "left", "Right": "right", "Backward": "backward"}


class TwinUnsupportedError(Exception):
    """The program asked the robot for something the twin does not model."""


class ProgramWaitsForeverError(Exception):
    """The program waits with no timer and no robot action to end the wait."""


class TwinGone(BaseException):
    """The twin closed the pipe: the run is over (a failure, or every robot done)."""


class Pipe:
    def __init__(self, rfile: Any, wfile: Any) -> None:
        self._r, self._w = rfile, wfile

    def send(self, msg: dict[str, Any]) -> None:
        self._w.write(json.dumps(msg) + "\n")
        self._w.flush()

    def receive(self) -> dict[str, Any]:
        line = self._r.readline()
        if not line:
            raise TwinGone()
        msg: dict[str, Any] = json.loads(line)
        return msg


def _round(x: float) -> float:
    """Undoes the float noise of the web protocol's unit changes (mm <-> m, deg <-> rad)."""
    return round(x, 9)


class Bridge:
    """The editor's side of the web runtime, for one twin robot."""

    def __init__(self, pipe: Pipe) -> None:
        self.pipe = pipe
        self.now_s = 0.0
        self.robot_name: str | None = None
        self.speed_mm_s: float | None = None
        self._waiters: list[asyncio.Future[Any]] = []
        self.ways: dict[str, bool] = {}

    def ask(self, what: str) -> Any:
        """What the robot's sensors give now (the twin answers from its view of the robot)."""
        self.pipe.send({"ask": what})
        return self.pipe.receive()["answer"]

    def tell(self, what: str, **args: Any) -> None:
        """A setting for the robot's firmware; it takes no time, and no answer is awaited."""
        self.pipe.send({"tell": what, **args})

    def act(self, *action: Any) -> None:
        """An action that takes time; returns when the twin has completed it, with the ways at
        the place the robot then is (``self.ways``)."""
        self.pipe.send({"action": list(action)})
        msg = self.pipe.receive()
        if "resume" not in msg:
            raise RuntimeError(f"unexpected message from the twin: {msg}")
        self.ways = msg["resume"]

    def delay(self, t_s: float) -> None:
        self.act("delay", _round(t_s))
        self.now_s += t_s

    def _timestamp(self) -> int:
        return int(self.now_s * 1000)

    async def rpc(self, object_name: str, func_name: str, args: Any) -> Any:
        """``_ozo._rpcCoroutine``: one remote call of the web runtime on robot ``object_name``."""
        if self.robot_name is None:
            self.tell("opened", name=object_name)
            self.robot_name = object_name
        elif object_name != self.robot_name:
            raise TwinUnsupportedError(
                f"the twin runs one robot per program; this one drives {self.robot_name!r} and {object_name!r}"
            )
        args = list(args)
        if func_name == "memory.intersection.wait":
            fut: asyncio.Future[Any] = asyncio.get_running_loop().create_future()
            self._waiters.append(fut)
            try:
                return await fut
            finally:
                if fut in self._waiters:
                    self._waiters.remove(fut)
        handler = _HANDLERS.get(func_name)
        if handler is None:
            raise TwinUnsupportedError(
                f"the twin does not model the robot's {func_name!r} (it runs follow_line, move, rotate, "
                "set_velocity(0, 0, 0), data.surface_color.read() and data.line_following_speed)"
            )
        return handler(self, *args)

    def line_navigation(self, direction: str, follow: bool) -> None:
        if not follow:
            raise TwinUnsupportedError("the twin does not model face_line_direction (turning without following)")
        self.tell("choose", direction=_WEB_WAYS[direction])
        self.act("follow_line")
        event: dict[str, Any] = {"intersection": {web: bool(self.ways[name]) for web, name in _WEB_WAYS.items()}}
        event["timestamp"] = self._timestamp()
        for fut in self._waiters:
            if not fut.done():
                fut.set_result([event])

    def move(self, distance_m: float, speed_m_s: float) -> None:
        self.act("move", _round(distance_m * 1000), _round(speed_m_s * 1000))

    def rotate(self, angle_rad: float, speed_rad_s: float) -> None:
        deg_s = math.degrees(speed_rad_s)
        self.act("rotate", _round(math.degrees(angle_rad)), _round(deg_s * math.pi * TRACK_MM / 360.0))

    def velocity(self, linear_m_s: float, angular_rad_s: float, duration_ms: int) -> None:
        if (linear_m_s, angular_rad_s, duration_ms) != (0, 0, 0):
            raise TwinUnsupportedError("the twin runs set_velocity(0, 0, 0) (stop) only")
        self.act("stop")

    def surface_color(self) -> dict[str, Any]:
        name = self.ask("surface_color")
        return {"color": _COLORS.get(name), "timestamp": self._timestamp()}

    def write_speed(self, speed_m_s: float) -> None:
        self.speed_mm_s = _round(float(speed_m_s) * 1000)
        self.tell("set_speed", mm_s=self.speed_mm_s)

    def read_speed(self) -> float:
        if self.speed_mm_s is None:
            raise TwinUnsupportedError("the twin cannot read the line-following speed before the program sets it")
        return self.speed_mm_s / 1000


_HANDLERS: dict[str, Any] = {
    "lineNavigation": Bridge.line_navigation,
    "move": Bridge.move,
    "rotate": Bridge.rotate,
    "velocity": Bridge.velocity,
    "memory.surfaceColor.read": Bridge.surface_color,
    "memory.lineFollowingSpeed.write": Bridge.write_speed,
    "memory.lineFollowingSpeed.read": Bridge.read_speed,
}


class TwinClockSelector(selectors.BaseSelector):
    """The event loop's selector on the twin's clock: waiting for a timer is a delay action."""

    def __init__(self, bridge: Bridge) -> None:
        self._inner = selectors.DefaultSelector()
        self._bridge = bridge

    def register(self, fileobj: Any, events: int, data: Any = None) -> selectors.SelectorKey:
        return self._inner.register(fileobj, events, data)

    def unregister(self, fileobj: Any) -> selectors.SelectorKey:
        return self._inner.unregister(fileobj)

    def modify(self, fileobj: Any, events: int, data: Any = None) -> selectors.SelectorKey:
        return self._inner.modify(fileobj, events, data)

    def select(self, timeout: float | None = None) -> list[tuple[selectors.SelectorKey, int]]:
        if timeout is None:
            raise ProgramWaitsForeverError("the program waits, and no timer or robot action can end the wait")
        if timeout > 0:
            self._bridge.delay(timeout)
        return self._inner.select(0)

    def close(self) -> None:
        self._inner.close()

    def get_map(self) -> Any:
        return self._inner.get_map()


def _install(bridge: Bridge) -> None:
    """The web runtime as the editor has it, on the twin."""
    ozo = types.ModuleType("_ozo")
    ozo._rpcCoroutine = bridge.rpc  # type: ignore[attr-defined]
    sys.modules["_ozo"] = ozo
    import ozobot.evo.api.handle as handle
    from ozobot.evo.driver.web import EvoWebDriver

    handle.get_driver = lambda: EvoWebDriver  # type: ignore[assignment]

    class TwinLoop(asyncio.SelectorEventLoop):
        def __init__(self) -> None:
            super().__init__(TwinClockSelector(bridge))

        def time(self) -> float:
            return bridge.now_s

    class TwinPolicy(asyncio.DefaultEventLoopPolicy):
        def new_event_loop(self) -> asyncio.AbstractEventLoop:
            return TwinLoop()

    asyncio.set_event_loop_policy(TwinPolicy())


def describe_error(filename: str, e: BaseException) -> str:
    """``file:line: Kind: message``, the line the program's own (innermost) one."""
    line = e.lineno if isinstance(e, SyntaxError) and e.filename == filename else None
    for frame in traceback.extract_tb(e.__traceback__):
        if frame.filename == filename:
            line = frame.lineno
    inner = e
    while isinstance(inner, BaseExceptionGroup) and len(inner.exceptions) == 1:
        inner = inner.exceptions[0]
        for frame in traceback.extract_tb(inner.__traceback__):
            if frame.filename == filename:
                line = frame.lineno
    where = f"{filename}:{line}" if line is not None else filename
    return f"{where}: {type(inner).__name__}: {inner}"


def main() -> None:
    pipe = Pipe(sys.stdin, os.fdopen(os.dup(1), "w", encoding="utf-8"))
    os.dup2(2, 1)  # the program's print() goes to standard error
    sys.stdout = sys.stderr
    first = pipe.receive()
    source, filename = str(first["source"]), str(first["filename"])
    bridge = Bridge(pipe)
    try:
        _install(bridge)
        code = compile(source, filename, "exec")
        sys.argv = [filename]
        exec(code, {"__name__": "__main__", "__file__": filename, "__builtins__": __builtins__})
    except TwinGone:
        return
    except SystemExit as e:
        if e.code not in (None, 0):
            _last_word(pipe, {"error": f"{filename}: SystemExit: {e.code}"})
            return
    except BaseException as e:
        if isinstance(e, BaseExceptionGroup) and e.subgroup(TwinGone) is not None:
            return
        _last_word(pipe, {"error": describe_error(filename, e)})
        return
    _last_word(pipe, {"finished": True})


def _last_word(pipe: Pipe, msg: dict[str, Any]) -> None:
    with contextlib.suppress(OSError):  # the twin may have stopped listening
        pipe.send(msg)


if __name__ == "__main__":
    main()
