"""The camera's commands: printable markers and board that OpenCV reads back, calibration from
synthetic views of the board, a simulated camera's video tracked by ``ozomapf show --track``
against the twin's truth, and bad input."""

from __future__ import annotations

import itertools
import json
import math
import re
import xml.etree.ElementTree as ET
from pathlib import Path

import cv2
import numpy as np
import pytest

import ozomapf
from ozomapf.closed_loop import markers
from ozomapf.closed_loop.calibrate import board_points
from ozomapf.closed_loop.camera_model import Intrinsics, Pose, rotation
from ozomapf.closed_loop.simcam import mapped_time
from ozomapf.closed_loop.truth import Truth

PX_PER_MM = 8.0


def rasterize_svg(path: Path) -> np.ndarray:
    """The black rectangles of one of our SVG sheets, at PX_PER_MM (white elsewhere)."""
    root = ET.parse(path).getroot()
    _, _, w, h = (float(v) for v in root.get("viewBox").split())
    img = np.full((round(h * PX_PER_MM), round(w * PX_PER_MM)), 255, np.uint8)
    for el in root.iter("{http://www.w3.org/2000/svg}rect"):
        if el.get("fill") not in ("#000",):
            continue
        x, y = float(el.get("x")), float(el.get("y"))
        rw, rh = float(el.get("width")), float(el.get("height"))
        img[round(y * PX_PER_MM) : round((y + rh) * PX_PER_MM), round(x * PX_PER_MM) : round((x + rw) * PX_PER_MM)] = 0
    return img


def test_printed_markers_are_read_back_with_their_ids_and_size(cli, tmp_path) -> None:
    out = tmp_path / "markers.svg"
    r = cli("export-markers", "-o", out, "--count", "6")
    assert r.code == 0, r.err
    img = rasterize_svg(out)
    det = cv2.aruco.ArucoDetector(markers.dictionary(), cv2.aruco.DetectorParameters())
    corners, ids, _ = det.detectMarkers(img)
    assert sorted(ids.ravel().tolist()) == [0, 1, 2, 3, 4, 5]
    for c in corners:
        side_mm = float(np.linalg.norm(c[0][1] - c[0][0])) / PX_PER_MM
        assert abs(side_mm - markers.ROBOT_MARKER_MM) < 0.3
        # upright: the marker's top edge is the top of the sheet (the arrow's direction)
        assert abs(c[0][1][1] - c[0][0][1]) < 1.0 and c[0][1][0] > c[0][0][0]


def test_pdf_sheet_is_a4(cli, tmp_path) -> None:
    out = tmp_path / "markers.pdf"
    assert cli("export-markers", "-o", out).code == 0
    data = out.read_bytes()
    assert data.startswith(b"%PDF")
    box = re.search(rb"/MediaBox \[ 0 0 ([0-9.]+) ([0-9.]+) \]", data)
    assert box is not None
    w_mm, h_mm = (float(v) * 25.4 / 72 for v in box.groups())
    assert abs(w_mm - 210.0) < 0.01 and abs(h_mm - 297.0) < 0.01


def test_board_is_found_by_opencv(cli, tmp_path) -> None:
    out = tmp_path / "board.svg"
    assert cli("export-markers", "--board", "7x5", "--square-mm", "20", "-o", out).code == 0
    img = rasterize_svg(out)
    ok, corners = cv2.findChessboardCornersSB(img, (7, 5))
    assert ok
    step_mm = float(np.linalg.norm(corners[1][0] - corners[0][0])) / PX_PER_MM
    assert abs(step_mm - 20.0) < 0.2


def synthetic_views(tmp_path: Path, k: Intrinsics, cols: int, rows: int, square_mm: float) -> list[Path]:
    """The board seen by a pinhole camera ``k`` from several poses, as PNG files."""
    tex_ppm = 6.0
    margin = square_mm
    w_mm, h_mm = (cols + 1) * square_mm + 2 * margin, (rows + 1) * square_mm + 2 * margin
    tex = np.full((round(h_mm * tex_ppm), round(w_mm * tex_ppm)), 255, np.uint8)
    for r in range(rows + 1):
        for c in range(cols + 1):
            if (r + c) % 2 == 0:
                y0, x0 = round((margin + r * square_mm) * tex_ppm), round((margin + c * square_mm) * tex_ppm)
                tex[y0 : y0 + round(square_mm * tex_ppm), x0 : x0 + round(square_mm * tex_ppm)] = 0
    tex_to_board = np.array([[1 / tex_ppm, 0, -margin + square_mm], [0, 1 / tex_ppm, -margin + square_mm], [0, 0, 1]])
    # board mm (origin at the first inner corner) = tex mm - margin - one square
    tex_to_board[0, 2] = -(margin + square_mm)
    tex_to_board[1, 2] = -(margin + square_mm)
    centre = ((cols - 1) * square_mm / 2, (rows - 1) * square_mm / 2)
    paths = []
    poses = [
        (0, 0, 0, 500),
        (10, 25, 0, 550),
        (-15, -20, 10, 600),
        (30, 5, -25, 520),
        (-5, 15, 30, 480),
        (20, -30, -10, 650),
    ]
    for i, (yaw, pitch, roll, dist) in enumerate(poses):
        r = rotation(yaw, pitch, roll)
        c = np.array([centre[0], centre[1], 0.0]) - dist * (r.T @ np.array([0.0, 0.0, 1.0]))  # aimed at the board
        pose = Pose(r, -r @ c)
        hmat = pose.plane_homography(k.matrix, 0.0) @ tex_to_board
        img = cv2.warpPerspective(tex, hmat, (k.width_px, k.height_px), flags=cv2.INTER_LINEAR, borderValue=128)
        p = tmp_path / f"view{i}.png"
        cv2.imwrite(str(p), cv2.GaussianBlur(img, (0, 0), 0.7))
        paths.append(p)
    return paths


def test_calibrate_recovers_the_focal_length(cli, tmp_path) -> None:
    truth = Intrinsics(1280, 720, 900.0, 900.0, 639.5, 359.5)
    views = synthetic_views(tmp_path, truth, 9, 6, 25.0)
    out = tmp_path / "camera.toml"
    r = cli("camera", "calibrate", *views, "--board", "9x6", "--square-mm", "25", "-o", out)
    assert r.code == 0, r.err
    got = Intrinsics.load(out)
    assert abs(got.fx - 900.0) / 900.0 < 0.02
    assert abs(got.fy - 900.0) / 900.0 < 0.02
    assert abs(got.cx - 639.5) < 15 and abs(got.cy - 359.5) < 15
    assert got.rms_px is not None and got.rms_px < 0.5
    assert board_points(9, 6, 25.0).shape == (54, 3)


def test_calibrate_without_the_board_says_so(cli, tmp_path) -> None:
    blank = tmp_path / "blank.png"
    cv2.imwrite(str(blank), np.full((100, 100), 200, np.uint8))
    r = cli("camera", "calibrate", blank, blank, blank, "-o", tmp_path / "c.toml")
    assert r.code == 2
    assert "board (inner corners) was found in 0 of 3 frames" in r.err
    r = cli("camera", "calibrate", tmp_path / "none.png")
    assert r.code == 2 and "none.png: no such file" in r.err
    assert cli("camera", "calibrate", blank, "--board", "1x9").code == 2


def test_show_track_on_a_simulated_video_follows_the_twin(cli, tmp_path) -> None:
    plan_path = tmp_path / "plan.json"
    assert cli("solve", "ordering", "-o", plan_path).code == 0
    loaded = ozomapf.read_plan(plan_path)
    assert loaded.instance is not None
    assert ozomapf.validate(loaded.instance, loaded.plan, semantics="standard").ok
    video, truth_path, tracked = tmp_path / "run.mp4", tmp_path / "truth.json", tmp_path / "tracked.json"
    r = cli("camera", "simulate", plan_path, "-o", video, "--fps", "10", "--until", "6", "--truth", truth_path)
    assert r.code == 0, r.err
    assert "61 frames at 10 fps" in r.err
    r = cli(
        "show",
        plan_path,
        "--track",
        video,
        "--intrinsics",
        tmp_path / "run.camera.toml",
        "--track-log",
        tracked,
        "--no-browser",
        "--port",
        "0",
    )
    assert r.code == 0, r.err
    assert "tracked 61 frames" in r.err
    truth = Truth.from_trace(json.loads(truth_path.read_text())["trace"])
    doc = json.loads(tracked.read_text())
    assert doc["schema"] == "ozomapf.tracked/1" and doc["frames"] == 61
    errs = []
    for i, robot in enumerate(doc["robots"]):
        assert robot["name"] == truth.names[i]
        times = [s["t_s"] for s in robot["samples"]]
        outside_hand = [t for t in times if not 4.0 - 1e-6 <= t < 5.0 - 1e-6]
        assert len(outside_hand) >= 50  # of 51 frames outside the hand's second
        if i == 0:  # the hand is over robot 0 from 4 to 5 s (the simulated camera's default)
            assert len(times) == len(outside_hand)
        for s in robot["samples"]:
            x, y, _ = truth.pose(i, s["t_s"])
            errs.append(math.hypot(s["x_mm"] - x, s["y_mm"] - y))
    assert float(np.median(errs)) < 2.0
    assert max(errs) < 6.0


def test_show_track_on_a_closed_loop_video_holds_as_the_twin_did(cli, tmp_path) -> None:
    # A closed-loop twin run filmed by the simulated camera (each robot's segment at its own show
    # time); ozomapf show --track on that video: the monitor, fed by the tracker, decides the holds
    # the twin's own monitor decided, fed by its camera error model (here at the video's 30 fps,
    # without latency or dropouts, the tracker's noise).
    plan_path = tmp_path / "plan.json"
    assert cli("solve", "ordering", "-o", plan_path).code == 0
    loaded = ozomapf.read_plan(plan_path)
    assert loaded.instance is not None and ozomapf.validate(loaded.instance, loaded.plan).ok
    model = tmp_path / "model.toml"
    model.write_text(
        "pos_sigma_mm = 0.15\nheading_sigma_deg = 0.33\ndropout_rate = 0.0\nlatency_s = 0.0\nframe_rate_hz = 30.0\n"
    )
    video, truth_path, tracked = tmp_path / "run.mp4", tmp_path / "truth.json", tmp_path / "tracked.json"
    r = cli(
        "camera", "simulate", plan_path, "-o", video, "--closed-loop", "--error-model", model,
        "--no-hand", "--fps", "30", "--until", "10", "--truth", truth_path,
    )  # fmt: skip
    assert r.code == 0, r.err
    assert "301 frames at 30 fps" in r.err and "the run: success" in r.err
    r = cli(
        "show", plan_path, "--track", video, "--intrinsics", tmp_path / "run.camera.toml",
        "--track-log", tracked, "--no-browser", "--port", "0",
    )  # fmt: skip
    assert r.code == 0, r.err
    twin_maps = json.loads(truth_path.read_text())["trace"]["time_maps"]
    live_maps = json.loads(tracked.read_text())["time_maps"]
    assert len(twin_maps) == len(live_maps) == 3
    held_s = []
    for i, (tw, lv) in enumerate(zip(twin_maps, live_maps, strict=True)):
        times = [k / 30 for k in range(301)]
        gap = max(abs(mapped_time(tw, t) - mapped_time(lv, t)) for t in times)
        assert gap < 0.1, (i, gap, tw, lv)
        held_s.append(sum(t1 - t0 for (t0, a), (t1, b) in itertools.pairwise(tw) if a == b and t1 <= 10.0))
    # Not a run without holds: robot 2 waits more than a second for robot 1 (twin: 1.6 s).
    assert max(held_s) > 1.0, held_s


def test_show_track_bad_input(cli, tmp_path) -> None:
    r = cli("show", "snake", "--track", tmp_path / "none.mp4", "--no-browser", "--port", "0")
    assert r.code == 2 and "none.mp4: no such video file" in r.err
    bad = tmp_path / "camera.toml"
    bad.write_text("schema = 3\n")
    r = cli("show", "snake", "--track", tmp_path / "none.mp4", "--intrinsics", bad, "--no-browser", "--port", "0")
    assert r.code == 2 and "camera.toml: schema must be" in r.err
    r = cli("export-markers", "-o", tmp_path / "m.png")
    assert r.code == 2 and "must be .svg or .pdf" in r.err
    cam = tmp_path / "cam.toml"
    cam.write_text("[camera]\nfps = -1\n")
    r = cli("camera", "simulate", "snake", "-o", tmp_path / "v.mp4", "--camera", cam)
    assert r.code == 2 and "cam.toml: fps > 0" in r.err


def test_show_tracked_draws_the_tracked_run_as_its_replay(tmp_path) -> None:
    """The tracked trajectories become the show's replay (drawn by the page's replay.js) only
    when they are of the show's robots."""
    from ozomapf.closed_loop.live import show_with_tracked

    instance = ozomapf.load_instance("swap")
    plan = ozomapf.solve(instance, semantics="standard").plan
    assert plan is not None and ozomapf.validate(instance, plan, semantics="standard").ok
    show_json = ozomapf._core.compile_show(instance, plan)
    names = [a["name"] for a in json.loads(show_json)["agents"]]
    samples = [{"t_s": k / 10, "x_mm": 26.0 + k, "y_mm": 26.0, "heading_deg": 0.0} for k in range(5)]
    tracked = {
        "schema": "ozomapf.tracked/1",
        "frames": 5,
        "robots": [{"name": n, "samples": samples if i == 0 else []} for i, n in enumerate(names)],
    }
    show = json.loads(show_with_tracked(show_json, tracked, "t.json"))
    assert show["replay"]["trace"]["robots"] == tracked["robots"]
    assert show["replay"]["trace"]["dt_s"] == pytest.approx(0.1)
    wrong = {**tracked, "robots": tracked["robots"][:1]}
    with pytest.raises(ValueError, match=r"t\.json: its robots are not the show's"):
        show_with_tracked(show_json, wrong, "t.json")
    bad = {**tracked, "robots": [{"name": n, "samples": [{"t_s": 0}]} for n in names]}
    with pytest.raises(ValueError, match="a sample without"):
        show_with_tracked(show_json, bad, "t.json")


def test_record_video_keeps_every_frame_only_when_asked(cli, tmp_path) -> None:
    video = tmp_path / "run.mp4"
    r = cli("camera", "simulate", "snake", "-o", video, "--fps", "5", "--until", "1", "--no-hand")
    assert r.code == 0, r.err
    kept = tmp_path / "kept.mp4"
    r = cli("show", "snake", "--track", video, "--record-video", kept, "--no-browser", "--port", "0")
    assert r.code == 0, r.err
    assert "no --intrinsics" in r.err  # the parallax stays uncorrected, and the command says so
    cap = cv2.VideoCapture(str(kept))
    n = 0
    while cap.read()[0]:
        n += 1
    assert n == 6
    before = sorted(p.name for p in tmp_path.iterdir())
    assert cli("show", "snake", "--track", video, "--no-browser", "--port", "0").code == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == before  # nothing written unless asked


def test_live_plan_time_is_the_pages_clock() -> None:
    from ozomapf.closed_loop.live import page_time

    assert page_time({"display": None, "age_s": None}) is None
    assert page_time({"display": {"t_s": 3.0, "running": False, "speed": 1.0}, "age_s": 2.0}) == 3.0
    assert page_time({"display": {"t_s": 3.0, "running": True, "speed": 2.0}, "age_s": 0.25}) == 3.5
    assert page_time({"display": {"t_s": float("nan"), "running": True}, "age_s": 0.1}) is None


def test_a_camera_that_is_not_there(cli) -> None:
    r = cli("show", "snake", "--track", "63", "--no-browser", "--port", "0")
    assert r.code == 2 and "63: OpenCV cannot open it as a camera or video" in r.err
