"""``ozomapf edit``: the map editor page, served by the local web server."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

import ozomapf

from .common import EXIT_OK, CliError, add_command, add_instance_options, load_instance_from_args, note, port_int

DEFAULT_HOST = "127.0.0.1"
#: The display page's port too: a display opened from the editor finds its calibration again.
DEFAULT_PORT = 8737

EXAMPLES = """
  ozomapf edit                          an empty map (Save downloads a .toml file)
  ozomapf edit maps/room.toml           edit a native file: Save writes it back (atomically)
  ozomapf edit new-room.toml            a file that does not exist yet: Save creates it
  ozomapf edit snake                    start from a built-in instance (Save downloads)
  ozomapf edit maps/5x5_4a_rotation.ozomap --host 0.0.0.0   also reachable from the LAN (token URL)
"""


def register(subparsers: Any) -> None:
    p = add_command(
        subparsers,
        "edit",
        help="draw a map and its agents in the browser, save it as native TOML, solve it and show it",
        description="Starts the local web server on the map editor page: toggle blocked tiles and walls, place "
        "agents' starts and goals, resize, title; solve from the page and open the display page on the result. "
        "Save writes INSTANCE back when it is a native .toml file (atomically); otherwise it downloads a .toml "
        "file. Ctrl-C stops the server.",
        examples=EXAMPLES,
    )
    p.add_argument(
        "instance",
        metavar="INSTANCE",
        nargs="?",
        help="a built-in name or an instance file (native .toml, .ozomap/.mpf, MovingAI .map with --scen); "
        "a .toml file that does not exist yet is created on Save",
    )
    add_instance_options(p, instance=False)
    g = p.add_argument_group("server options")
    g.add_argument(
        "--host",
        default=DEFAULT_HOST,
        help="bind address; another than loopback (e.g. 0.0.0.0 to edit from a tablet) needs the printed token",
    )
    g.add_argument("--port", type=port_int, default=DEFAULT_PORT, help="port (0: any free port)")
    g.add_argument("--no-browser", action="store_true", help="do not open a browser")
    p.set_defaults(run=run)


def _source(args: argparse.Namespace) -> tuple[str | None, Path | None]:
    """The instance's native TOML (None: an empty map) and the file Save writes (None: download only)."""
    spec = args.instance
    if spec is None:
        return None, None
    path = Path(spec)
    if path.suffix.lower() == ".toml" and not path.exists():
        if not path.parent.is_dir():
            raise CliError(f"{spec}: the folder {path.parent} does not exist")
        note(f"{spec} does not exist yet: Save creates it")
        return None, path
    instance = load_instance_from_args(args)
    toml = ozomapf.write_instance(instance, "native")
    if path.suffix.lower() == ".toml" and path.is_file():
        return toml, path
    if path.exists():
        note(f"{spec} is not a native .toml file: Save downloads a .toml file instead of writing it")
    return toml, None


def run(args: argparse.Namespace) -> int:
    from ozomapf.server import ServerError, serve

    toml, path = _source(args)
    try:
        serve(
            "",
            instance_toml=toml,
            instance_path=path,
            host=args.host,
            port=args.port,
            open_browser=not args.no_browser,
            page="editor",
        )
    except ServerError as e:
        raise CliError(str(e)) from None
    return EXIT_OK
