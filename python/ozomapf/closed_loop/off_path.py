"""How far a physical run's tracked robots were from their planned paths (``ozomapf record
--tracked`` stores it with the trajectories, ``ozomapf report`` prints it; docs/closed-loop.md):
per robot, the distance of each tracked position from the nearest point of its path on the
display (the show's pieces: lines and arcs), in mm. Where the robots drove, not when: a robot that
lagged on its line is on its path."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import numpy.typing as npt


def piece_points(piece: dict[str, Any]) -> list[npt.NDArray[np.float64]]:
    """Points along one path piece of a show (a line's two ends; an arc every 4 degrees or less)."""
    if piece["kind"] == "line":
        return [np.array(piece["from"], float), np.array(piece["to"], float)]
    c = np.array(piece["center"], float)
    r = float(piece["radius_mm"])
    a0, sweep = float(piece["start_deg"]), float(piece["sweep_deg"])
    n = max(2, int(abs(sweep) / 4) + 2)
    out = []
    for i in range(n):
        a = math.radians(a0 + sweep * i / (n - 1))
        out.append(c + r * np.array([math.cos(a), math.sin(a)]))
    return out


def path_polyline(agent: dict[str, Any]) -> npt.NDArray[np.float64]:
    """The agent's path on the display as a polyline (N x 2, mm)."""
    pts: list[npt.NDArray[np.float64]] = []
    for piece in agent.get("path", []):
        for p in piece_points(piece):
            if not pts or float(np.hypot(*(p - pts[-1]))) > 1e-9:
                pts.append(np.asarray(p, dtype=np.float64))
    return np.array(pts, dtype=np.float64).reshape(-1, 2)


def distances_mm(polyline: npt.NDArray[np.float64], points: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
    """Each point's distance from the polyline."""
    if len(polyline) == 1:
        return np.asarray(np.hypot(*(points - polyline[0]).T), dtype=np.float64)
    a, b = polyline[:-1], polyline[1:]
    ab = b - a
    len2 = np.maximum((ab * ab).sum(axis=1), 1e-12)
    ap = points[:, None, :] - a[None, :, :]
    u = np.clip((ap * ab[None]).sum(axis=2) / len2[None], 0.0, 1.0)
    nearest = a[None] + u[..., None] * ab[None]
    return np.asarray(np.hypot(*(points[:, None, :] - nearest).transpose(2, 0, 1)).min(axis=1), dtype=np.float64)


def off_path(show: dict[str, Any], tracked: dict[str, Any]) -> list[dict[str, Any]]:
    """Per robot of ``tracked`` (``ozomapf.tracked/1``, the show's robots in order): its name, how
    many positions were tracked, and their median and largest distance from its planned path
    (None without a position)."""
    out: list[dict[str, Any]] = []
    for agent, robot in zip(show["agents"], tracked.get("robots", []), strict=False):
        samples = robot.get("samples", [])
        row: dict[str, Any] = {"name": robot.get("name"), "samples": len(samples), "median_mm": None, "max_mm": None}
        poly = path_polyline(agent)
        if samples and len(poly):
            d = distances_mm(poly, np.array([[s["x_mm"], s["y_mm"]] for s in samples], dtype=np.float64))
            row["median_mm"] = round(float(np.median(d)), 2)
            row["max_mm"] = round(float(d.max()), 2)
        out.append(row)
    return out


def summary(rows: list[dict[str, Any]]) -> str:
    """One line: the median over the robots' medians and the largest distance, with its robot."""
    seen = [r for r in rows if r.get("max_mm") is not None]
    if not seen:
        return "no tracked position"
    worst = max(seen, key=lambda r: r["max_mm"])
    med = float(np.median([r["median_mm"] for r in seen]))
    return f"off its planned path median {med:.1f} mm, at most {worst['max_mm']:.1f} mm ({worst['name']})"
