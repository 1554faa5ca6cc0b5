"""The server's limits, one set for every way in (docs/server.md "Limits"): the editor's JSON, TOML
and other instance texts in request bodies, and the instance file the server is started on.
The command line is not capped this way (it has the solver's own time and memory limits).

Each check raises `ApiError` with a 4xx status and a message naming the limit.
"""

from __future__ import annotations

import json
import math
from typing import Any

from .errors import ApiError

# -- what an instance may be ------------------------------------------------------------------
MAX_GRID_SIDE = 200
MAX_AGENTS = 500

# -- request bodies -----------------------------------------------------------------------------
MAX_BODY_BYTES = 1024 * 1024
MAX_STATE_BYTES = 16 * 1024
#: A body declared or sent beyond its limit is read and dropped up to this many bytes before the
#: 413 answer, so that the client sees the answer rather than a reset; beyond it the connection closes.
MAX_DRAINED_BYTES = 16 * 1024 * 1024
MAX_JSON_DEPTH = 16
#: Numbers in JSON bodies: whole numbers within JavaScript's safe range, finite decimals within +-1e15.
MAX_JSON_INT = 2**53 - 1
MAX_JSON_FLOAT = 1e15

# -- solving (a child process per solve: ozomapf.server.solver) ----------------------------------
SOLVE_TIME_LIMIT_S = 30.0
#: Added to the solve's time limit for the child's start, validation and show compilation; then it is killed.
SOLVE_GRACE_S = 15.0
SOLVE_MEMORY_MIB = 1024
MAX_WAITING_SOLVES = 4

# -- connections (ozomapf.server.protocol) -------------------------------------------------------
#: From a connection's first byte of a request (or its opening) until the request is fully received.
REQUEST_TIMEOUT_S = 10.0
#: An idle keep-alive connection between requests.
IDLE_TIMEOUT_S = 5.0
#: A client that takes no data of an answer for this long is cut off.
WRITE_STALL_TIMEOUT_S = 30.0
#: Open connections; one more closes the oldest connection that is still sending or idle.
MAX_CONNECTIONS = 200
MAX_EVENT_LISTENERS = 64
MAX_HEADER_BYTES = 16 * 1024


class _NumberOutOfRange(ValueError):
    pass


def _int(text: str) -> int:
    if len(text.lstrip("-")) > 16 or abs(int(text)) > MAX_JSON_INT:
        raise _NumberOutOfRange(f"the number {text[:24]}{'...' if len(text) > 24 else ''} is out of range")
    return int(text)


def _float(text: str) -> float:
    value = float(text)
    if not math.isfinite(value) or abs(value) > MAX_JSON_FLOAT:
        raise _NumberOutOfRange(f"the number {text[:24]} is out of range")
    return value


def _constant(text: str) -> Any:
    raise _NumberOutOfRange(f"{text} is not a JSON number")


def parse_json(raw: bytes) -> Any:
    """A request body as JSON within the limits on nesting and numbers."""
    try:
        value = json.loads(raw.decode("utf-8"), parse_int=_int, parse_float=_float, parse_constant=_constant)
    except _NumberOutOfRange as e:
        raise ApiError(400, "bad_request", f"{e} (at most {MAX_JSON_INT} in size)") from None
    except RecursionError:
        raise ApiError(400, "bad_request", f"the JSON is nested deeper than {MAX_JSON_DEPTH} levels") from None
    except (UnicodeDecodeError, json.JSONDecodeError) as e:
        raise ApiError(400, "bad_request", f"the request body is not JSON: {e}") from None
    if _depth(value) > MAX_JSON_DEPTH:
        raise ApiError(400, "bad_request", f"the JSON is nested deeper than {MAX_JSON_DEPTH} levels")
    return value


def _depth(value: Any) -> int:
    """How deep lists and objects nest (a scalar: 0), without recursion."""
    deepest = 0
    todo: list[tuple[Any, int]] = [(value, 1)]
    while todo:
        v, d = todo.pop()
        children = v.values() if isinstance(v, dict) else v if isinstance(v, list) else None
        if children is None:
            continue
        deepest = max(deepest, d)
        if d <= MAX_JSON_DEPTH:
            todo.extend((c, d + 1) for c in children)
    return deepest


def check_side(value: Any, key: str) -> int:
    if not isinstance(value, int) or isinstance(value, bool) or not 1 <= value <= MAX_GRID_SIDE:
        raise ApiError(400, "bad_request", f"'{key}' must be a whole number from 1 to {MAX_GRID_SIDE}")
    return value


def check_instance(instance: Any, source: str = "the instance") -> Any:
    """An instance from any text or file, within the map size and agent count (413 if not)."""
    if instance.width > MAX_GRID_SIDE or instance.height > MAX_GRID_SIDE:
        raise ApiError(
            413,
            "too_large",
            f"{source}: the map is {instance.width}x{instance.height}; "
            f"the server takes maps of at most {MAX_GRID_SIDE}x{MAX_GRID_SIDE} (the command line has no such limit)",
        )
    if len(instance.agents) > MAX_AGENTS:
        raise ApiError(
            413,
            "too_large",
            f"{source}: {len(instance.agents)} agents; the server takes at most {MAX_AGENTS} "
            "(the command line has no such limit)",
        )
    return instance
