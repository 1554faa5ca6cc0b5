"""The live loop of ``ozomapf show MAP --track CAMERA``: frames from OpenCV's capture (a device
index, a video file or a stream URL), the tracker, the execution monitor (when this build has
one: ``ozomapf.twin.closed_loop.Monitor``, over ``ozomapf._core.Monitor``; docs/closed-loop.md), and
the page told through the server's events (``poses``, ``holds``), and, before the run, the
robots seen on their start tiles checked on the readiness list (``placement.py``).

Plan time of a frame: for a file, ``start_s + index / fps`` (a video of ``ozomapf camera
simulate`` starts at plan time 0); for a live camera, the page's own clock as it last reported
it (``/api/state``: ``t_s`` plus the report's age while running)."""

from __future__ import annotations

import itertools
import json
import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from ..twin.closed_loop import Monitor

if TYPE_CHECKING:
    from .placement import PlacementWatch
    from .tracker import PoseObservation, Tracker

Image = npt.NDArray[np.uint8]
TRACKED_SCHEMA = "ozomapf.tracked/1"


class CameraSourceError(ValueError):
    """A camera, file or URL that OpenCV cannot open or read."""


@dataclass
class CaptureSource:
    """``cv2.VideoCapture`` on a device index (``0``), a file or a URL."""

    spec: str
    capture: Any
    is_file: bool
    fps: float

    @staticmethod
    def open(spec: str) -> CaptureSource:
        import cv2

        is_file = False
        if spec.isdigit():
            cap = cv2.VideoCapture(int(spec))
        elif "://" in spec:
            cap = cv2.VideoCapture(spec)
        else:
            p = Path(spec)
            if not p.is_file():
                raise CameraSourceError(f"{spec}: no such video file (give a file, a device index like 0, or a URL)")
            cap = cv2.VideoCapture(str(p))
            is_file = True
        if not cap.isOpened():
            raise CameraSourceError(f"{spec}: OpenCV cannot open it as a camera or video")
        fps = float(cap.get(cv2.CAP_PROP_FPS) or 0.0)
        return CaptureSource(spec, cap, is_file, fps if fps > 0 else 30.0)

    def read(self) -> Image | None:
        ok, img = self.capture.read()
        return img if ok else None

    def close(self) -> None:
        self.capture.release()


def find_monitor(show_json: str) -> Monitor | None:
    """The execution monitor of this build (``ozomapf._core.Monitor``), or None."""
    from .. import _core

    return Monitor(show_json) if getattr(_core, "Monitor", None) is not None else None


@dataclass
class Trajectories:
    """Each robot's tracked poses (visible ones), in the trace's shape (``robots[].samples[]``)."""

    names: list[str]
    samples: list[list[dict[str, float]]] = field(default_factory=list)
    frames: int = 0

    def __post_init__(self) -> None:
        if not self.samples:
            self.samples = [[] for _ in self.names]

    def add(self, obs: list[PoseObservation]) -> None:
        self.frames += 1
        for o in obs:
            if o.visible:
                self.samples[o.agent].append(
                    {
                        "t_s": round(o.t_s, 4),
                        "x_mm": round(o.x_mm, 3),
                        "y_mm": round(o.y_mm, 3),
                        "heading_deg": round(o.heading_deg, 2),
                    }
                )

    def to_json(self) -> dict[str, Any]:
        return {
            "schema": TRACKED_SCHEMA,
            "frames": self.frames,
            "robots": [{"name": n, "samples": s} for n, s in zip(self.names, self.samples, strict=True)],
        }


@dataclass
class Step:
    observations: list[PoseObservation]
    holds: Any
    reaction_s: float  # wall time from the frame's arrival to the holds published


class LiveLoop:
    """One frame at a time: track, feed the monitor, publish."""

    def __init__(
        self,
        tracker: Tracker,
        names: list[str],
        monitor: Monitor | None = None,
        publish: Callable[[str, Any], object] | None = None,
        placement: PlacementWatch | None = None,
    ) -> None:
        self.tracker = tracker
        self.placement = placement
        self.monitor = monitor
        self.publish = publish
        self.trajectories = Trajectories(names)
        self.reactions_s: list[float] = []
        self.last_holds: Any = None

    def step(self, image: Image, t_s: float, at_s: float | None = None) -> Step:
        """One frame taken at plan time ``t_s``; ``at_s``: when, on a clock that runs before the
        run too (the placement's dwell; default ``t_s``)."""
        t0 = time.perf_counter()
        obs = self.tracker.observe(image, t_s)
        if self.placement is not None:
            self.placement.observe(obs, t_s, t_s if at_s is None else at_s)
        poses = [o.to_json() for o in obs]
        holds = self.monitor.observe(t_s, obs) if self.monitor is not None and math.isfinite(t_s) else None
        if self.publish is not None:
            self.publish("poses", {"t_s": t_s, "poses": poses})
            if holds is not None and holds != self.last_holds:
                self.publish("holds", holds)
        self.last_holds = holds
        reaction = time.perf_counter() - t0
        self.reactions_s.append(reaction)
        self.trajectories.add(obs)
        return Step(obs, holds, reaction)


def page_time(snapshot: dict[str, Any]) -> float | None:
    """The page's plan time now, from the server's last display state (``display_snapshot``)."""
    state = snapshot.get("display") or {}
    t = state.get("t_s")
    if not isinstance(t, int | float) or not math.isfinite(t):
        return None
    age = snapshot.get("age_s") or 0.0
    speed = state.get("speed") or 1.0
    return float(t) + (float(age) * float(speed) if state.get("running") else 0.0)


def run_source(
    loop: LiveLoop,
    source: CaptureSource,
    *,
    start_s: float = 0.0,
    clock: Callable[[], float | None] | None = None,
    record: Any | None = None,
    stop: Callable[[], bool] | None = None,
) -> int:
    """Feeds ``source``'s frames to ``loop`` until it ends (a file) or ``stop()``; returns the
    number of frames. ``record`` (a ``cv2.VideoWriter``) keeps the frames when asked."""
    n = 0
    while stop is None or not stop():
        img = source.read()
        if img is None:
            break
        if record is not None:
            record.write(img)
        if source.is_file or clock is None:
            t = at = start_s + n / source.fps
        else:
            got = clock()
            t, at = (got if got is not None else math.nan), time.monotonic()
        loop.step(img, t, at)
        n += 1
    return n


def check_tracked(doc: Any, source: str, show: dict[str, Any]) -> dict[str, Any]:
    """``doc`` as tracked trajectories of ``show``'s robots, or a ValueError naming ``source``."""
    if not isinstance(doc, dict) or doc.get("schema") != TRACKED_SCHEMA:
        raise ValueError(f"{source}: not tracked trajectories ({TRACKED_SCHEMA}, from 'ozomapf show --track-log')")
    names = [str(a.get("name", i)) for i, a in enumerate(show.get("agents", []))]
    robots = doc.get("robots")
    if not isinstance(robots, list) or [r.get("name") for r in robots if isinstance(r, dict)] != names:
        raise ValueError(f"{source}: its robots are not the show's ({', '.join(names)})")
    for r in robots:
        for s in r.get("samples", []):
            if not all(isinstance(s.get(k), int | float) for k in ("t_s", "x_mm", "y_mm", "heading_deg")):
                raise ValueError(f"{source}: robot {r['name']}: a sample without t_s, x_mm, y_mm, heading_deg")
    return doc


def show_with_tracked(show_json: str, tracked: dict[str, Any], source: str) -> str:
    """The show with a physical run's tracked trajectories as its replay (the page's replay.js
    draws each robot where the camera saw it and a line to where the plan had it)."""
    show = json.loads(show_json)
    doc = check_tracked(tracked, source, show)
    samples = [s for r in doc["robots"] for s in r["samples"]]
    times = sorted({float(s["t_s"]) for s in samples})
    dt = min((b - a for a, b in itertools.pairwise(times) if b > a), default=1 / 30)
    show["replay"] = {
        "schema": "ozomapf.replay/1",
        "program": "physical run (tracked by the camera)",
        "noise": None,
        "outcome": None,
        "trace": {"dt_s": dt, "radius_mm": show["profile"]["robot"]["radius_mm"], "robots": doc["robots"]},
    }
    return json.dumps(show, separators=(",", ":"))
