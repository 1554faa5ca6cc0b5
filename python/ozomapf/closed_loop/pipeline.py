"""The full camera pipeline in the twin's closed loop (docs/closed-loop.md, "The error model
against the full pipeline"): every frame the simulated camera renders (the display with each
robot's segment at its own show time, the robots' bodies and stickers, perspective, distortion,
blur, noise) is read by the tracker, and its observations go to the twin's execution monitor,
``latency_s`` after the frame was taken. The camera's error model (``error_model.toml``) stands in
for this in bulk runs; ``bench/closed_loop_pipeline.py`` compares the two. Slow: the rendering and
tracking take some 25 ms per frame."""

from __future__ import annotations

import dataclasses
from pathlib import Path

from .. import _core
from ..twin.closed_loop import observation_rows
from ..twin.noise import NoiseSpec
from ..twin.run import RunResult, parse_result, robot_names
from .measure import ErrorModel
from .simcam import SimCamera, SimCameraSpec
from .tracker import Tracker

ERROR_MODEL = Path(__file__).with_name("error_model.toml")


class _Now:
    """The robots' true poses at the frame being rendered (what ``SimCamera`` reads of a
    ``Truth``), set by the closed loop before each frame."""

    def __init__(self, names: list[str], radius_mm: float) -> None:
        self.names = names
        self.radius_mm = radius_mm
        self.poses: list[tuple[float, float, float]] = [(0.0, 0.0, 0.0)] * len(names)

    @property
    def end_s(self) -> float:
        return 0.0

    def pose(self, agent: int, t_s: float) -> tuple[float, float, float]:
        return self.poses[agent]


def simulate_full_pipeline(
    show_json: str,
    *,
    noise: NoiseSpec,
    seed: int = 0,
    run_index: int = 0,
    spec: SimCameraSpec | None = None,
    program: str | None = None,
    trace: bool = False,
) -> RunResult:
    """One closed-loop run whose monitor sees the simulated camera's rendered frames through the
    tracker (given the camera's intrinsics, as ``camera calibrate`` would give them). ``spec``:
    the simulated camera (default: the default camera without its hand, which the error model
    leaves out too); frames at its ``fps``, reaching the monitor after the error model's latency
    (the camera's own plus the tracker's measured median time per frame)."""
    import json

    spec = spec or dataclasses.replace(SimCameraSpec(), hand_agent=-1)
    latency_s = ErrorModel.from_toml(ERROR_MODEL.read_text(encoding="utf-8"), str(ERROR_MODEL)).latency_s
    names = robot_names(json.loads(show_json))
    now = _Now(names, 15.0)
    cam = SimCamera(show_json, now, spec)  # type: ignore[arg-type]  # duck-types Truth
    tracker = Tracker(cam.width_mm, cam.height_mm, len(names), cam.intrinsics, cam.spec.marker_height_mm)

    def frame(
        t_s: float, poses: list[tuple[float, float, float]], show_t_s: list[float]
    ) -> list[tuple[int, float, float | None, float | None, float | None, bool]]:
        now.poses = poses
        cam.show_times = show_t_s
        return observation_rows(tracker.observe(cam.render(t_s), t_s))

    text: str = _core.simulate_show_closed_loop_source(
        show_json, frame, spec.fps, latency_s, program, noise.toml, seed, run_index, trace
    )
    return parse_result(text, names)
