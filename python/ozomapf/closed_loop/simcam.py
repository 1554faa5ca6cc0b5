"""The simulated camera: what a camera above the display sees during a twin run.

The display plane (its frame from the show's own sampling, ``_core.sample_show``, drawn here
with OpenCV in display mm: map, segments, bars, U-turn codes, the start flash, the fiducials the
page shows when tracking) is projected through a pinhole camera at its pose; the robots are
cylinders whose tops carry their marker stickers ``marker_height_mm`` above the display; then lens
distortion, an optional hand over one robot, exposure, lens blur and sensor noise. Frames are taken
every ``1 / fps`` s of plan time; each reaches the tracker ``latency_s`` after it was taken.
Settings: :class:`SimCameraSpec` (TOML, keys as its fields; docs/closed-loop.md)."""

from __future__ import annotations

import itertools
import json
import math
import tomllib
from collections.abc import Iterator
from dataclasses import dataclass, fields, replace
from functools import cache
from typing import Any

import cv2
import numpy as np
import numpy.typing as npt

from .. import _core
from . import markers
from .camera_model import Array, CameraFileError, Intrinsics, Pose, rotation
from .off_path import piece_points
from .truth import Truth

Image = npt.NDArray[np.uint8]
TEX_PX_PER_MM = 3.0
SCREEN_MARGIN_MM = 45.0  # the screen's visible area beyond the map (white), then its bezel
BEZEL_MM = 12.0
BODY_BGR = (45, 45, 45)
TOP_BGR = (80, 80, 80)
HAND_BGR = (120, 150, 205)
TABLE_BGR = (95, 110, 125)
NOISE_BANK = 8
STICKER_PX_PER_MM = 8.0


@dataclass(frozen=True)
class SimCameraSpec:
    width_px: int = 1280
    height_px: int = 720
    hfov_deg: float = 62.0
    #: Height of the camera above the display; 0: just high enough to see the screen.
    height_mm: float = 0.0
    yaw_deg: float = 1.5
    pitch_deg: float = 4.0
    roll_deg: float = -3.0
    k1: float = -0.06
    k2: float = 0.01
    blur_sigma_px: float = 0.8
    noise_sigma: float = 3.0  # 8-bit levels
    exposure: float = 0.9  # gain on the scene's brightness
    fps: float = 30.0
    latency_s: float = 0.05
    marker_height_mm: float = markers.ROBOT_MARKER_HEIGHT_MM
    #: A hand over robot ``hand_agent`` from ``hand_from_s`` until ``hand_until_s`` (agent -1: none).
    hand_agent: int = 0
    hand_from_s: float = 4.0
    hand_until_s: float = 5.0
    seed: int = 0

    @staticmethod
    def from_toml(text: str, source: str) -> SimCameraSpec:
        try:
            d = tomllib.loads(text)
        except tomllib.TOMLDecodeError as e:
            raise CameraFileError(f"{source}: not TOML: {e}") from None
        d = d.get("camera", d)
        known = {f.name: f for f in fields(SimCameraSpec)}
        values: dict[str, Any] = {}
        for k, v in d.items():
            if k not in known:
                raise CameraFileError(f"{source}: unknown key '{k}' (known: {', '.join(known)})")
            kind = int if known[k].type == "int" else float
            if not isinstance(v, int | float) or isinstance(v, bool):
                raise CameraFileError(f"{source}: {k} must be a number (got {v!r})")
            values[k] = kind(v)
        spec = replace(SimCameraSpec(), **values)
        if spec.fps <= 0 or spec.width_px < 64 or spec.height_px < 64 or not 10 <= spec.hfov_deg <= 150:
            raise CameraFileError(f"{source}: fps > 0, width_px and height_px >= 64, hfov_deg 10..150")
        return spec

    def to_toml(self) -> str:
        return "[camera]\n" + "".join(f"{f.name} = {getattr(self, f.name)!r}\n" for f in fields(self))


def _bgr(rgb: list[int] | tuple[int, int, int]) -> tuple[int, int, int]:
    return (int(rgb[2]), int(rgb[1]), int(rgb[0]))


class SimCamera:
    """Renders frames of one show and one run's truth."""

    def __init__(
        self,
        show_json: str,
        truth: Truth,
        spec: SimCameraSpec | None = None,
        time_maps: list[list[list[float]]] | None = None,
    ) -> None:
        """``time_maps``: a closed-loop run's per-robot time maps (``[[wall_t_s, show_t_s], ...]``,
        docs/closed-loop.md): each robot's segment is drawn at its own show time, as the page does."""
        self.spec = spec or SimCameraSpec()
        self.show_json = show_json
        self.time_maps = time_maps
        #: Each robot's show time now, set from outside (the full pipeline, ``pipeline.py``);
        #: when set it replaces ``time_maps``.
        self.show_times: list[float] | None = None
        self.show = json.loads(show_json)
        self.truth = truth
        s = self.spec
        d = self.show["display"]
        self.width_mm, self.height_mm = float(d["width_mm"]), float(d["height_mm"])
        fx = s.width_px / 2 / math.tan(math.radians(s.hfov_deg) / 2)
        self.intrinsics = Intrinsics(
            s.width_px, s.height_px, fx, fx, s.width_px / 2 - 0.5, s.height_px / 2 - 0.5, (s.k1, s.k2, 0.0, 0.0, 0.0)
        )
        cam_h = s.height_mm or self._height_to_see(fx)
        self.pose = Pose.looking_at(
            (self.width_mm / 2, self.height_mm / 2), cam_h, rotation(s.yaw_deg, s.pitch_deg, s.roll_deg)
        )
        self.k = self.intrinsics.matrix
        # The texture: the display plane and its surroundings at TEX_PX_PER_MM.
        m = SCREEN_MARGIN_MM + BEZEL_MM + 40.0
        self.tex_origin = (-m, -m)
        self.tex_size = (int((self.width_mm + 2 * m) * TEX_PX_PER_MM), int((self.height_mm + 2 * m) * TEX_PX_PER_MM))
        tex_to_world = np.array([[1 / TEX_PX_PER_MM, 0, -m], [0, 1 / TEX_PX_PER_MM, -m], [0, 0, 1]])
        self.tex_to_img = self.pose.plane_homography(self.k, 0.0) @ tex_to_world
        self.static = self._static_layer()
        # Lens distortion: for every (distorted) output pixel, the ideal pixel it shows.
        grid = np.mgrid[0 : s.height_px, 0 : s.width_px].astype(np.float32)
        pts = np.stack([grid[1].ravel(), grid[0].ravel()], axis=1).reshape(-1, 1, 2)
        ideal = cv2.undistortPoints(pts, self.k, self.intrinsics.dist_array, P=self.k).reshape(
            s.height_px, s.width_px, 2
        )
        self._map1, self._map2 = cv2.convertMaps(
            np.ascontiguousarray(ideal[..., 0]), np.ascontiguousarray(ideal[..., 1]), cv2.CV_16SC2
        )
        self._rng = np.random.default_rng(s.seed)
        self._bank: list[npt.NDArray[np.int16]] | None = None
        self.hand_mask: npt.NDArray[np.uint8] | None = None

    def _height_to_see(self, fx: float) -> float:
        s = self.spec
        half_w = self.width_mm / 2 + SCREEN_MARGIN_MM + 10.0
        half_h = self.height_mm / 2 + SCREEN_MARGIN_MM + 10.0
        return 1.3 * max(half_w * fx / (s.width_px / 2), half_h * fx / (s.height_px / 2))

    # --- the display plane -------------------------------------------------------------------------
    def _tex(self, p: tuple[float, float] | list[float] | Array) -> tuple[float, float]:
        return ((p[0] - self.tex_origin[0]) * TEX_PX_PER_MM, (p[1] - self.tex_origin[1]) * TEX_PX_PER_MM)

    def _rect(self, img: Image, r: list[float], bgr: tuple[int, int, int], width_mm: float | None = None) -> None:
        x, y, w, h = r
        pts = np.array([self._tex((x, y)), self._tex((x + w, y)), self._tex((x + w, y + h)), self._tex((x, y + h))])
        self._poly(img, pts, bgr, closed_width_mm=width_mm)

    def _poly(self, img: Image, pts: Array, bgr: tuple[int, int, int], closed_width_mm: float | None = None) -> None:
        shift = 4
        ipts = np.round(pts * (1 << shift)).astype(np.int32).reshape(-1, 1, 2)
        if closed_width_mm is None:
            cv2.fillPoly(img, [ipts], bgr, cv2.LINE_AA, shift)
        else:
            th = max(1, round(closed_width_mm * TEX_PX_PER_MM))
            cv2.polylines(img, [ipts], True, bgr, th, cv2.LINE_AA, shift)

    def _band(self, img: Image, a: Array, b: Array, width_mm: float, bgr: tuple[int, int, int]) -> None:
        """A straight band from ``a`` to ``b`` (mm) with butt ends."""
        d = b - a
        n = float(np.hypot(*d))
        if n < 1e-9:
            return
        off = np.array([-d[1], d[0]]) / n * width_mm / 2
        quad = np.array([self._tex(a + off), self._tex(b + off), self._tex(b - off), self._tex(a - off)])
        self._poly(img, quad, bgr)

    def _static_layer(self) -> Image:
        w, h = self.tex_size
        img = np.empty((h, w, 3), np.uint8)
        img[:] = TABLE_BGR
        outer = SCREEN_MARGIN_MM + BEZEL_MM
        self._rect(img, [-outer, -outer, self.width_mm + 2 * outer, self.height_mm + 2 * outer], (20, 20, 20))
        m = SCREEN_MARGIN_MM
        self._rect(img, [-m, -m, self.width_mm + 2 * m, self.height_mm + 2 * m], (255, 255, 255))
        mp = self.show["map"]
        self._rect(img, mp["background"]["rect"], _bgr(mp["background"]["rgb"]))
        for f in mp.get("fills", []):
            self._rect(img, f["rect"], _bgr(f["rgb"]))
        if mp.get("borders"):
            for r in mp["borders"]["rects"]:
                self._rect(img, r, _bgr(mp["borders"]["rgb"]), mp["borders"]["width_mm"])
        if mp.get("walls"):
            for a, b in mp["walls"]["lines"]:
                self._band(
                    img, np.array(a, float), np.array(b, float), mp["walls"]["width_mm"], _bgr(mp["walls"]["rgb"])
                )
        if mp.get("perimeter"):
            self._rect(img, mp["perimeter"]["rect"], _bgr(mp["perimeter"]["rgb"]), mp["perimeter"]["width_mm"])
        for f in markers.fiducials(self.width_mm, self.height_mm):
            self._cells(img, f.corners_mm, markers.marker_cells(f.marker_id))
        return img

    def _cells(self, img: Image, corners_mm: Array, cells: npt.NDArray[np.uint8]) -> None:
        n = cells.shape[0]
        tl, tr, _, bl = corners_mm
        ux, uy = (tr - tl) / n, (bl - tl) / n
        for r in range(n):
            for c in range(n):
                if cells[r, c] == 0:
                    p = tl + c * ux + r * uy
                    quad = np.array([self._tex(p), self._tex(p + ux), self._tex(p + ux + uy), self._tex(p + uy)])
                    cv2.fillConvexPoly(img, np.round(quad).astype(np.int32), (0, 0, 0), cv2.LINE_8)

    def display_layer(self, t_s: float) -> Image:
        """The display plane at plan time ``t_s``: the page's frame as the show's rule samples it."""
        frame = json.loads(_core.sample_show(self.show_json, t_s))
        taus = self.show_times
        if taus is None and self.time_maps is not None and t_s >= 0.0:
            taus = [mapped_time(tm, t_s) for tm in self.time_maps]
        if taus is not None:
            # Each robot's segment at its own show time (one sample per distinct time).
            samples: dict[float, list[dict[str, Any]]] = {}
            agents = []
            for i, tau in enumerate(round(x, 6) for x in taus):
                if tau not in samples:
                    samples[tau] = json.loads(_core.sample_show(self.show_json, tau))["agents"]
                agents.append(samples[tau][i])
            frame["agents"] = agents
        img = self.static.copy()
        if frame.get("flash"):
            self._rect(img, [0.0, 0.0, self.width_mm, self.height_mm], _bgr(frame["flash"]))
            return img
        line_mm = float(self.show["display"]["line_mm"])
        for agent in frame["agents"]:
            items = [(p["order"], "piece", p) for p in agent.get("pieces", [])]
            items += [(b["order"], "bar", b) for b in agent.get("bars", [])]
            items += [(u["order"], "uturn", u) for u in agent.get("uturns", [])]
            for _, kind, it in sorted(items, key=lambda x: x[0]):
                bgr = _bgr(it["rgb"])
                if kind == "piece":
                    pts = piece_points(it)
                    for a, b in itertools.pairwise(pts):
                        self._band(img, a, b, line_mm, bgr)
                elif kind == "bar":
                    ang = math.radians(it["angle_deg"])
                    d = np.array([math.cos(ang), math.sin(ang)]) * it["width_mm"] / 2
                    at = np.array(it["at"], float)
                    self._band(img, at - d, at + d, it["thickness_mm"], bgr)
                else:
                    c = self._tex(it["at"])
                    r = it["radius_mm"] * TEX_PX_PER_MM
                    cv2.circle(img, (round(c[0] * 16), round(c[1] * 16)), round(r * 16), bgr, -1, cv2.LINE_AA, 4)
        return img

    # --- the camera ---------------------------------------------------------------------------------
    def project(self, world: Array) -> Array:
        """World points (N x 3, mm) -> ideal (undistorted) pixels."""
        cam = world @ self.pose.r.T + self.pose.t
        px = cam @ self.k.T
        out: Array = px[:, :2] / px[:, 2:3]
        return out

    def _robot(self, img: Image, agent: int, t_s: float) -> None:
        x, y, heading = self.truth.pose(agent, t_s)
        r, h = self.truth.radius_mm, self.spec.marker_height_mm
        ang = np.linspace(0, 2 * math.pi, 48, endpoint=False)
        circle = np.column_stack([x + r * np.cos(ang), y + r * np.sin(ang)])
        base = self.project(np.column_stack([circle, np.zeros(len(ang))]))
        top = self.project(np.column_stack([circle, np.full(len(ang), -h)]))
        hull = cv2.convexHull(np.vstack([base, top]).astype(np.float32))
        cv2.fillConvexPoly(img, np.round(hull * 16).astype(np.int32), BODY_BGR, cv2.LINE_AA, 4)
        cv2.fillConvexPoly(img, np.round(top * 16).astype(np.int32).reshape(-1, 1, 2), TOP_BGR, cv2.LINE_AA, 4)
        # The sticker (white, the marker's cells), its top edge towards the heading, drawn by warping
        # a flat picture of it onto the plane of the robots' tops (cells drawn one by one with
        # antialiasing would leave light seams between them).
        self._sticker(img, agent, x, y, heading, h)

    def _sticker(self, img: Image, agent: int, x: float, y: float, heading: float, h: float) -> None:
        patch = _sticker_patch(agent)
        size = markers.ROBOT_STICKER_MM
        a = math.radians(heading)
        u = np.array([math.cos(a), math.sin(a)])  # the marker's up
        right = np.array([-u[1], u[0]])
        # patch px -> world (on the tops' plane): origin at the sticker's top-left corner
        origin = np.array([x, y]) + u * size / 2 - right * size / 2
        scale = 1.0 / STICKER_PX_PER_MM
        patch_to_plane = np.array(
            [[right[0] * scale, -u[0] * scale, origin[0]], [right[1] * scale, -u[1] * scale, origin[1]], [0, 0, 1]]
        )
        hmat = self.pose.plane_homography(self.k, -h) @ patch_to_plane
        n = patch.shape[0]
        corners = cv2.perspectiveTransform(np.array([[[0, 0]], [[n, 0]], [[n, n]], [[0, n]]], np.float64), hmat)
        x0, y0 = np.floor(corners.reshape(4, 2).min(axis=0)).astype(int) - 1
        x1, y1 = np.ceil(corners.reshape(4, 2).max(axis=0)).astype(int) + 1
        x0, y0 = max(x0, 0), max(y0, 0)
        x1, y1 = min(x1, img.shape[1]), min(y1, img.shape[0])
        if x1 <= x0 or y1 <= y0:
            return
        shift = np.array([[1, 0, -x0], [0, 1, -y0], [0, 0, 1]], np.float64)
        roi_h = shift @ hmat
        size_px = (int(x1 - x0), int(y1 - y0))
        warped = cv2.warpPerspective(patch, roi_h, size_px, flags=cv2.INTER_LINEAR)
        mask = cv2.warpPerspective(np.full(patch.shape[:2], 255, np.uint8), roi_h, size_px, flags=cv2.INTER_LINEAR)
        alpha = (mask.astype(np.float32) / 255.0)[..., None]
        roi = img[y0:y1, x0:x1]
        roi[:] = (warped * alpha + roi * (1 - alpha)).astype(np.uint8)

    def _hand_active(self, t_s: float) -> bool:
        s = self.spec
        return 0 <= s.hand_agent < len(self.truth.names) and s.hand_from_s <= t_s < s.hand_until_s

    def _hand(self, img: Image, t_s: float) -> None:
        """A hand 120 mm above the display over robot ``hand_agent``, its arm reaching in from the
        image's bottom edge; what it covers is kept in ``hand_mask`` (ideal pixels)."""
        self.hand_mask = None
        if not self._hand_active(t_s):
            return
        x, y, _ = self.truth.pose(self.spec.hand_agent, t_s)
        c = self.project(np.array([[x, y, -120.0]]))[0]
        e = self.project(np.array([[x + 1.0, y, -120.0]]))[0]
        ppm = float(np.hypot(*(e - c)))
        mask = np.zeros(img.shape[:2], np.uint8)
        palm = (round(c[0]), round(c[1] + 12 * ppm))
        cv2.ellipse(mask, palm, (round(24 * ppm), round(30 * ppm)), 10, 0, 360, 255, -1, cv2.LINE_AA)
        for i in range(4):
            ang = math.radians(-120 + 20 * i)
            tip = (round(palm[0] + 55 * ppm * math.cos(ang)), round(palm[1] + 55 * ppm * math.sin(ang)))
            cv2.line(mask, palm, tip, 255, max(1, round(11 * ppm)), cv2.LINE_AA)
        cv2.line(mask, palm, (palm[0] + round(40 * ppm), img.shape[0] + 200), 255, round(50 * ppm), cv2.LINE_AA)
        alpha = (mask.astype(np.float32) / 255.0)[..., None]
        img[:] = (np.array(HAND_BGR, np.float32) * alpha + img * (1 - alpha)).astype(np.uint8)
        self.hand_mask = mask

    def hand_over(self, agent: int, t_s: float) -> bool:
        """Whether the hand of the last frame rendered (at ``t_s``) covers any of robot ``agent``'s sticker."""
        if self.hand_mask is None or not self._hand_active(t_s):
            return False
        x, y, _ = self.truth.pose(agent, t_s)
        r = markers.ROBOT_STICKER_MM / 2
        pts = self.project(
            np.array([[x + dx, y + dy, -self.spec.marker_height_mm] for dx in (-r, r) for dy in (-r, r)])
        )
        h, w = self.hand_mask.shape
        return any(0 <= v < h and 0 <= u < w and self.hand_mask[int(v), int(u)] > 0 for u, v in pts)

    def render(self, t_s: float) -> Image:
        """The camera's frame taken at plan time ``t_s`` (BGR, uint8)."""
        s = self.spec
        plane = self.display_layer(t_s)
        ideal: Image = np.asarray(
            cv2.warpPerspective(
                plane, self.tex_to_img, (s.width_px, s.height_px), flags=cv2.INTER_LINEAR, borderValue=TABLE_BGR
            ),
            dtype=np.uint8,
        )
        for agent in range(len(self.truth.names)):
            self._robot(ideal, agent, t_s)
        self._hand(ideal, t_s)
        img = cv2.remap(ideal, self._map1, self._map2, cv2.INTER_LINEAR, borderValue=TABLE_BGR)
        if s.blur_sigma_px > 0:
            img = cv2.GaussianBlur(img, (0, 0), s.blur_sigma_px)
        exposed = cv2.convertScaleAbs(img, alpha=s.exposure)
        if s.noise_sigma > 0:
            bank = self._noise_bank()
            exposed = cv2.add(exposed, bank[int(self._rng.integers(len(bank)))], dtype=cv2.CV_8U)
        result: Image = np.asarray(exposed, dtype=np.uint8)
        return result

    def _noise_bank(self) -> list[npt.NDArray[np.int16]]:
        """Sensor noise: a few frames of Gaussian noise drawn once, one picked at random per frame
        (drawing 2.7 million numbers per frame would cost more than the rest of the rendering)."""
        if self._bank is None:
            s = self.spec
            shape = (s.height_px, s.width_px, 3)
            self._bank = [
                np.round(self._rng.standard_normal(shape, dtype=np.float32) * s.noise_sigma).astype(np.int16)
                for _ in range(NOISE_BANK)
            ]
        return self._bank

    def frame_times(self, start_s: float = 0.0, end_s: float | None = None) -> Iterator[float]:
        end = self.truth.end_s if end_s is None else end_s
        k = 0
        while (t := start_s + k / self.spec.fps) <= end + 1e-9:
            yield t
            k += 1


def mapped_time(time_map: list[list[float]], t_s: float) -> float:
    """A time map's show time at wall time ``t_s`` (piecewise linear; before its first keyframe
    ``t_s`` itself, after its last the last show time)."""
    if not time_map or t_s <= time_map[0][0]:
        return t_s
    for (w0, s0), (w1, s1) in itertools.pairwise(time_map):
        if t_s <= w1:
            return s0 if w1 <= w0 else s0 + (s1 - s0) * (t_s - w0) / (w1 - w0)
    return time_map[-1][1]


@cache
def _sticker_patch(agent: int) -> Image:
    """A robot's sticker at STICKER_PX_PER_MM: white, the marker centred, row 0 at its top."""
    n = round(markers.ROBOT_STICKER_MM * STICKER_PX_PER_MM)
    patch = np.full((n, n, 3), 255, np.uint8)
    cells = markers.marker_cells(markers.robot_marker_id(agent))
    side = round(markers.ROBOT_MARKER_MM * STICKER_PX_PER_MM)
    big = cv2.resize(cells * 255, (side, side), interpolation=cv2.INTER_NEAREST)
    o = (n - side) // 2
    patch[o : o + side, o : o + side] = big[..., None]
    return patch
