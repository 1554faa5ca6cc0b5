"""The camera's commands (docs/closed-loop.md): ``export-markers`` (the robots' ArUco stickers
or a calibration chessboard, printable at 1:1), ``camera calibrate`` (intrinsics from views of
the board), ``camera simulate`` (a simulated camera's video of a twin run), ``camera measure``
(the tracker's error on simulated runs and the fitted error model), and the ``--track`` options
of ``ozomapf show``."""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path
from typing import Any

from .common import (
    EXIT_OK,
    CliError,
    add_command,
    finite_float,
    int_in,
    note,
    positive_float,
    seed_int,
    warn,
    write_file,
    write_output,
)

CAMERA_EXTRA = "the camera needs OpenCV: pip install 'ozomapf[camera]' (opencv-python-headless)"
FPS_SIM = int_in(1, 240)
COUNT = int_in(1, 46)


def _need_cv2() -> None:
    try:
        import cv2  # noqa: F401
    except ImportError:
        raise CliError(CAMERA_EXTRA) from None


def _board(text: str) -> tuple[int, int]:
    try:
        c, r = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{text}' is not COLSxROWS (inner corners, e.g. 9x6)") from None
    if c < 2 or r < 2 or c > 50 or r > 50:
        raise argparse.ArgumentTypeError(f"'{text}': 2 to 50 inner corners each way")
    return c, r


# -- export-markers --------------------------------------------------------------------------------


def run_export_markers(args: argparse.Namespace) -> int:
    out = Path(args.output)
    kind = out.suffix.lower()
    if kind not in (".svg", ".pdf"):
        raise CliError(f"{out}: the sheet must be .svg or .pdf")
    _need_cv2()
    from ozomapf.closed_loop import markers

    if args.board is not None:
        sheet = markers.board_sheet(args.board[0], args.board[1], args.square_mm)
        what = f"a {args.board[0]}x{args.board[1]} chessboard (inner corners) of {args.square_mm:g} mm squares"
    else:
        sheet = markers.markers_sheet(args.count)
        what = f"{args.count} robot markers ({markers.DICTIONARY_NAME}, {markers.ROBOT_MARKER_MM:g} mm)"
    if kind == ".svg":
        write_file(out, sheet.svg())
    else:
        try:
            sheet.pdf(str(out))
        except OSError as e:
            raise CliError(f"{out}: {e.strerror or e}") from None
    note(f"wrote {out}: {what}, {sheet.width_mm:g} x {sheet.height_mm:g} mm (print at 100 %, no fit-to-page)")
    return EXIT_OK


# -- camera calibrate ------------------------------------------------------------------------------


def run_calibrate(args: argparse.Namespace) -> int:
    _need_cv2()
    from ozomapf.closed_loop.calibrate import CalibrationError, calibrate, frames

    cols, rows = args.board
    try:
        cal = calibrate(frames(args.frames, args.every), cols, rows, args.square_mm)
    except CalibrationError as e:
        raise CliError(str(e)) from None
    k = cal.intrinsics
    write_output(args.output, k.to_toml())
    note(
        f"calibrated from {len(cal.used)} views ({len(cal.skipped)} without the board): fx {k.fx:.1f} fy {k.fy:.1f} "
        f"px, centre ({k.cx:.1f}, {k.cy:.1f}), reprojection error {k.rms_px:.3f} px"
    )
    return EXIT_OK


# -- camera simulate -------------------------------------------------------------------------------


def _sim_spec(args: argparse.Namespace) -> Any:
    from ozomapf.closed_loop.camera_model import CameraFileError
    from ozomapf.closed_loop.simcam import SimCameraSpec

    from .common import read_user_text

    spec = SimCameraSpec()
    if args.camera is not None:
        try:
            spec = SimCameraSpec.from_toml(read_user_text(args.camera, "camera settings (TOML)"), args.camera)
        except CameraFileError as e:
            raise CliError(str(e)) from None
    changes: dict[str, Any] = {}
    if args.fps is not None:
        changes["fps"] = float(args.fps)
    if args.no_hand:
        changes["hand_agent"] = -1
    if changes:
        import dataclasses

        spec = dataclasses.replace(spec, **changes)
    return spec


def _simulated_run(args: argparse.Namespace) -> tuple[Any, Any]:
    """The show the options name and one twin run of it with its trace."""
    from ozomapf import twin

    from .display import load_and_compile

    compiled = load_and_compile(args)
    try:
        noise = twin.resolve_noise(args.noise)
        if args.closed_loop:
            from ozomapf.twin import closed_loop

            camera = closed_loop.resolve_camera(args.error_model)
            result = closed_loop.simulate_closed_loop(
                compiled.show_json, noise=noise, seed=args.seed, run_index=args.run_index, trace=True, camera=camera
            )
        else:
            if args.error_model is not None:
                raise CliError("--error-model needs --closed-loop")
            result = twin.simulate(
                compiled.show_json, noise=noise, seed=args.seed, run_index=args.run_index, trace=True
            )
    except (twin.TwinUnavailable, ValueError) as e:
        raise CliError(f"simulation: {e}") from None
    return compiled, result


def run_simulate_camera(args: argparse.Namespace) -> int:
    _need_cv2()
    import cv2

    from ozomapf.closed_loop.simcam import SimCamera
    from ozomapf.closed_loop.truth import Truth

    out = Path(args.output)
    if out.suffix.lower() not in (".mp4", ".avi"):
        raise CliError(f"{out}: the video must be .mp4 or .avi")
    spec = _sim_spec(args)
    compiled, result = _simulated_run(args)
    truth = Truth.from_trace(result.trace)
    cam = SimCamera(compiled.show_json, truth, spec, time_maps=result.trace.get("time_maps"))
    fourcc = cv2.VideoWriter.fourcc(*("mp4v" if out.suffix.lower() == ".mp4" else "MJPG"))
    writer = cv2.VideoWriter(str(out), fourcc, spec.fps, (spec.width_px, spec.height_px))
    if not writer.isOpened():
        raise CliError(f"{out}: OpenCV cannot write this video here")
    end = truth.end_s if args.until is None else min(args.until, truth.end_s)
    n = 0
    try:
        for t in cam.frame_times(0.0, end):
            writer.write(cam.render(t))
            n += 1
    finally:
        writer.release()
    intr_path = Path(args.intrinsics_out) if args.intrinsics_out else out.with_suffix(".camera.toml")
    write_file(intr_path, cam.intrinsics.to_toml())
    if args.truth is not None:
        write_output(args.truth, json.dumps({"schema": "ozomapf.truth/1", "trace": result.trace}) + "\n")
    outcome = "success" if result.failure is None else f"failure: {result.failure.describe()}"
    note(
        f"wrote {out}: {n} frames at {spec.fps:g} fps, {spec.width_px}x{spec.height_px} px, plan time 0 to {end:.2f} s "
        f"(the run: {outcome}); the camera's intrinsics in {intr_path}"
    )
    return EXIT_OK


# -- camera measure --------------------------------------------------------------------------------


def run_measure(args: argparse.Namespace) -> int:
    _need_cv2()
    from ozomapf import twin
    from ozomapf.closed_loop.measure import ErrorModel, Measurement, measure_run
    from ozomapf.twin.plans import PAPER_MAPS, build_plans

    spec = _sim_spec(args)
    import ozomapf

    maps = args.maps or list(PAPER_MAPS)
    unknown = [m for m in maps if m not in ozomapf.builtin_names()]
    if unknown:
        raise CliError(f"{unknown[0]}: not a built-in map (known: {', '.join(ozomapf.builtin_names())})")
    plans = build_plans([(m, ozomapf.load_instance(m)) for m in maps], args.semantics)
    total = Measurement(frame_rate_hz=spec.fps, camera_latency_s=spec.latency_s)
    rows = []
    for plan in plans:
        per = Measurement(frame_rate_hz=spec.fps, camera_latency_s=spec.latency_s)
        for k in range(args.runs):
            result = twin.simulate(plan.show_json, noise="default", seed=args.seed, run_index=k, trace=True)
            assert result.trace is not None
            m = measure_run(plan.show_json, result.trace, spec, end_s=args.until)
            per.add(m)
        total.add(per)
        s = per.summary()
        rows.append({"plan": plan.name, **s})
        note(
            f"{plan.name:18} {s['frames']:5d} frames  position median {s['median_pos_err_mm']:.2f} mm "
            f"(p95 {s['p95_pos_err_mm']:.2f})  heading median {s['median_heading_err_deg']:.2f} deg "
            f"(p95 {s['p95_heading_err_deg']:.2f})  detected {100 * s['detection_rate']:.1f} %  "
            f"tracker {s['median_track_ms']:.1f} ms/frame"
        )
    model = ErrorModel.fit(total)
    s = total.summary()
    print(
        f"all: {s['frames']} frames at {spec.fps:g} fps: position error median {s['median_pos_err_mm']:.2f} mm, "
        f"heading median {s['median_heading_err_deg']:.2f} deg, detected {100 * s['detection_rate']:.2f} % "
        f"(under the hand {100 * s['detection_rate_under_hand']:.0f} %), tracker {s['median_track_ms']:.1f} ms "
        f"median per frame"
    )
    print(model.to_toml())
    if args.model_out is not None:
        comment = (
            f"Fitted by `ozomapf camera measure` on {s['runs']} runs ({', '.join(p.name for p in plans)}), "
            f"{s['frames']} frames of the default simulated camera"
        )
        write_output(args.model_out, model.to_toml(comment))
    if args.json is not None:
        doc = {
            "schema": "ozomapf.camera-measure/1",
            "camera": spec.to_toml(),
            "plans": rows,
            "all": s,
            "error_model": json.loads(json.dumps(model.__dict__)),
        }
        write_output(args.json, json.dumps(doc, indent=1, default=lambda v: None if v != v else v) + "\n")
    return EXIT_OK


# -- ozomapf show --track --------------------------------------------------------------------------


def add_track_options(p: argparse.ArgumentParser) -> None:
    """The --track options of ``ozomapf show`` (called from cli/display.py)."""
    g = p.add_argument_group("tracking (a camera above the display; needs the camera extra)")
    g.add_argument(
        "--track", metavar="CAMERA", help="track the robots: a camera's device index (0), a video file or a stream URL"
    )
    g.add_argument("--intrinsics", metavar="FILE", help="the camera's camera.toml (ozomapf camera calibrate)")
    g.add_argument("--track-log", metavar="FILE", help="write the tracked trajectories as JSON at the end")
    g.add_argument("--record-video", metavar="FILE", help="also keep the camera's frames as a video (.mp4)")
    g.add_argument(
        "--track-start", metavar="T", type=finite_float, default=0.0, help="a video file: plan time of its first frame"
    )
    g.add_argument(
        "--tracked",
        metavar="FILE",
        help="draw a physical run's tracked trajectories (--track-log) over the show: actual against planned",
    )
    g.add_argument(
        "--marker-height-mm",
        metavar="MM",
        type=positive_float,
        default=None,
        help="height of the robots' stickers above the display (default 30)",
    )


def with_tracked(show_json: str, path: str) -> str:
    """``ozomapf show PLAN --tracked FILE``: the show with the run's tracked trajectories as its replay."""
    from ozomapf.closed_loop import live

    from .common import read_user_text

    text = read_user_text(path, "tracked trajectories (JSON)")
    try:
        doc = json.loads(text)
    except json.JSONDecodeError as e:
        raise CliError(f"{path}: line {e.lineno}: not JSON: {e.msg}") from None
    try:
        return live.show_with_tracked(show_json, doc, path)
    except ValueError as e:
        raise CliError(str(e)) from None


def run_show_tracked(compiled: Any, args: argparse.Namespace) -> int:
    """``ozomapf show MAP --track CAMERA``: serve the page with its fiducials and track."""
    _need_cv2()
    import ozomapf
    from ozomapf.closed_loop import live, markers, placement
    from ozomapf.closed_loop.camera_model import CameraFileError, Intrinsics
    from ozomapf.closed_loop.tracker import Tracker
    from ozomapf.server import ServerError, start_server
    from ozomapf.server.run import _print_urls

    intr = None
    if args.intrinsics is not None:
        try:
            intr = Intrinsics.load(args.intrinsics)
        except CameraFileError as e:
            raise CliError(str(e)) from None
    else:
        warn(
            "no --intrinsics: the robots' height is not corrected for "
            "(about 5 % of their distance from the camera's foot), which can keep robots far from it "
            "from being seen on their start tiles"
        )
    show = json.loads(compiled.show_json)
    show["tracking"] = markers.tracking_block(show)
    show_json = json.dumps(show, separators=(",", ":"))
    names = [str(a.get("name", i)) for i, a in enumerate(show["agents"])]
    try:
        source = live.CaptureSource.open(args.track)
    except live.CameraSourceError as e:
        raise CliError(str(e)) from None
    height = args.marker_height_mm if args.marker_height_mm is not None else markers.ROBOT_MARKER_HEIGHT_MM
    try:
        tracker = Tracker(show["display"]["width_mm"], show["display"]["height_mm"], len(names), intr, height)
    except ValueError as e:
        raise CliError(str(e)) from None
    monitor = live.find_monitor(compiled.show_json)
    if monitor is None:
        warn("this build has no execution monitor (ozomapf._core.Monitor): tracking only, no holds")
    writer = None
    try:
        handle = start_server(
            show_json,
            instance_toml=ozomapf.write_instance(compiled.instance, "native"),
            host=args.host,
            port=args.port,
            quiet=True,
        )
    except ServerError as e:
        source.close()
        raise CliError(str(e)) from None
    try:
        _print_urls(handle, sys.stdout)
        if not args.no_browser:
            import webbrowser

            webbrowser.open(handle.url)
        watch = placement.watch_server(show, handle.app)
        loop = live.LiveLoop(tracker, names, monitor, publish=handle.app.hub.publish, placement=watch)
        if args.record_video is not None:
            writer = _video_writer(args.record_video, source)
        note(f"tracking {len(names)} robots from {args.track}" + (" (Ctrl-C stops)" if not source.is_file else ""))
        try:
            n = live.run_source(
                loop,
                source,
                start_s=args.track_start,
                clock=lambda: live.page_time(handle.app.state.display_snapshot()),
                record=writer,
            )
        except KeyboardInterrupt:
            n = loop.trajectories.frames
            note("tracking stopped")
    finally:
        source.close()
        if writer is not None:
            writer.release()
        handle.stop()
    seen = sum(len(s) for s in loop.trajectories.samples)
    react = sorted(loop.reactions_s)
    median_ms = 1000 * react[len(react) // 2] if react else math.nan
    note(
        f"tracked {n} frames: {seen} robot poses ({100 * seen / max(1, n * len(names)):.1f} % of robot-frames), "
        f"the camera located in {tracker.pose_updates} frames, frame-to-hold {median_ms:.1f} ms median; "
        f"{sum(watch.placed)} of {len(names)} robots seen placed on their start tiles before the start"
    )
    if args.track_log is not None:
        doc = loop.trajectories.to_json()
        if monitor is not None:
            doc["time_maps"] = monitor.time_maps()  # the monitor's holds (docs/closed-loop.md)
        write_output(args.track_log, json.dumps(doc, separators=(",", ":")) + "\n")
    return EXIT_OK


def _video_writer(path: str, source: Any) -> Any:
    import cv2

    first = source.read()
    if first is None:
        raise CliError(f"{source.spec}: no frame to record")
    h, w = first.shape[:2]
    writer = cv2.VideoWriter(path, cv2.VideoWriter.fourcc(*"mp4v"), source.fps, (w, h))
    if not writer.isOpened():
        raise CliError(f"{path}: OpenCV cannot write this video here")
    writer.write(first)
    return writer


# -- registration ----------------------------------------------------------------------------------


def register(subparsers: Any) -> None:
    from .display import _add_show_source

    p = add_command(
        subparsers,
        "export-markers",
        help="print the robots' ArUco stickers (or a calibration chessboard) at 1:1, SVG or PDF",
        description="Writes an A4 sheet of ArUco markers (DICT_4X4_50, 18 mm on 24 mm stickers): marker i goes on "
        "the top of the show's agent i (its order in the plan), the arrow towards the robot's front. With --board, "
        "a chessboard for 'ozomapf camera calibrate' instead.",
        examples="  ozomapf export-markers -o markers.pdf --count 6\n"
        "  ozomapf export-markers --board 9x6 --square-mm 25 -o board.pdf",
    )
    p.add_argument("-o", "--output", required=True, metavar="FILE", help="markers.svg or markers.pdf")
    p.add_argument("--count", type=COUNT, default=8, help="how many robot markers (agents 0..N-1; default 8)")
    p.add_argument("--board", type=_board, metavar="COLSxROWS", help="a chessboard with these inner corners instead")
    p.add_argument("--square-mm", type=positive_float, default=25.0, help="the board's square size (default 25)")
    p.set_defaults(run=run_export_markers)

    p = add_command(
        subparsers,
        "camera",
        help="the tracking camera: calibrate it, simulate it over a twin run, measure the tracker",
        description="The camera above the display that tracks the robots (docs/closed-loop.md).",
        examples="  ozomapf camera calibrate shots/*.png --board 9x6 --square-mm 25 -o camera.toml\n"
        "  ozomapf camera simulate snake -o run.mp4 --truth truth.json\n"
        "  ozomapf camera measure --runs 3 --model-out error_model.toml",
    )
    sub = p.add_subparsers(dest="camera_command", metavar="COMMAND", required=True)

    c = add_command(
        sub,
        "calibrate",
        help="camera intrinsics from views of a chessboard (writes camera.toml)",
        description="Finds the chessboard (ozomapf export-markers --board) in each frame (images, or videos "
        "sampled every --every seconds) and runs OpenCV's calibrateCamera. Give 10-20 views covering the image.",
        examples="  ozomapf camera calibrate shots/*.jpg --board 9x6 --square-mm 25 -o camera.toml\n"
        "  ozomapf camera calibrate sweep.mp4 --every 0.5 -o camera.toml",
    )
    c.add_argument("frames", nargs="+", metavar="FRAME", help="image files or videos")
    c.add_argument("--board", type=_board, default=(9, 6), metavar="COLSxROWS", help="inner corners (default 9x6)")
    c.add_argument("--square-mm", type=positive_float, default=25.0, help="square size as printed (default 25)")
    c.add_argument("--every", type=positive_float, default=0.5, metavar="S", help="a video: one frame every S s")
    c.add_argument("-o", "--output", metavar="FILE", help="camera.toml (default: standard output)")
    c.set_defaults(run=run_calibrate)

    c = add_command(
        sub,
        "simulate",
        help="a simulated camera's video of one twin run (and the camera's intrinsics)",
        description="Runs the digital twin once and films it with the simulated camera: the display's frames, the "
        "robots' bodies and stickers, perspective, lens distortion and blur, noise, exposure and a hand over a robot "
        "(--camera FILE.toml changes the settings, docs/closed-loop.md). The video starts at plan time 0. "
        "Writes the camera's intrinsics beside it (NAME.camera.toml) for 'ozomapf show --track VIDEO --intrinsics'.",
        examples="  ozomapf camera simulate snake -o run.mp4\n"
        "  ozomapf camera simulate ordering --seed 3 --fps 15 --until 10 -o run.mp4 --truth truth.json",
    )
    _add_show_source(c)
    c.add_argument("-o", "--output", required=True, metavar="FILE", help="the video (.mp4 or .avi)")
    _add_camera_options(c)
    c.add_argument("--until", type=positive_float, metavar="T", help="stop at plan time T (default: the run's end)")
    c.add_argument("--truth", metavar="FILE", help="also write the twin's trace (the truth) as JSON")
    c.add_argument("--intrinsics-out", metavar="FILE", help="where the intrinsics go (default NAME.camera.toml)")
    c.add_argument(
        "--closed-loop",
        action="store_true",
        help="film a closed-loop run: the twin's monitor holds the segments (drawn at each robot's own show "
        "time) by what its camera's error model sees",
    )
    c.add_argument(
        "--error-model",
        metavar="ideal|FILE.toml",
        help="with --closed-loop: the twin's camera error model (default: the default error model)",
    )
    c.set_defaults(run=run_simulate_camera)

    c = add_command(
        sub,
        "measure",
        help="the tracker's error on simulated camera frames, and the error model fitted from it",
        description="Films twin runs of the paper's plans with the simulated camera, tracks every frame and compares "
        "with the twin's truth: position and heading error, detection rate, the tracker's time per frame. Prints the "
        "fitted error model (docs/closed-loop.md).",
        examples="  ozomapf camera measure --runs 2\n"
        "  ozomapf camera measure snake swap --until 10 --model-out em.toml",
    )
    c.add_argument("maps", nargs="*", metavar="MAP", help="the paper's maps (default all four)")
    c.add_argument("--semantics", choices=["standard", "m2u", "both"], default="both", help="default both")
    c.add_argument("--runs", type=int_in(1, 1000), default=1, help="runs per plan (default 1)")
    c.add_argument("--until", type=positive_float, metavar="T", help="film each run up to plan time T")
    _add_camera_options(c)
    c.add_argument("--model-out", metavar="FILE", help="write the fitted error model (TOML)")
    c.add_argument("--json", metavar="FILE", help="write the measurements as JSON")
    c.set_defaults(run=run_measure)


def _add_camera_options(c: argparse.ArgumentParser) -> None:
    g = c.add_argument_group("camera and run options")
    g.add_argument("--camera", metavar="FILE", help="simulated camera settings (TOML, docs/closed-loop.md)")
    g.add_argument("--fps", type=FPS_SIM, help="frames per second (default 30)")
    g.add_argument("--no-hand", action="store_true", help="no hand over a robot")
    g.add_argument("--seed", type=seed_int, default=0, help="seed of the twin's noise")
    g.add_argument("--run-index", type=int_in(0, 2**31 - 1), default=0, help="the run's index (with the seed)")
    g.add_argument("--noise", metavar="off|default|FILE", default="default", help="the twin's noise (docs/twin.md)")
