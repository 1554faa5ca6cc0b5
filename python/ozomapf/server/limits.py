"""The server's limits, one set for every way in (docs/server.md "Limits"): the editor's JSON, TOML
and other instance texts in request bodies, and the instance file the server is started on.
The command line is not capped this way (it has the solver's own time and memory limits).

Each check raises `ApiError` with a 4xx status and a message naming the limit.
"""

from __future__ import annotations

import json
import math
import re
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
#: Requests whose JSON is parsed and handled at once (the rest wait their turn with their bodies as
#: text): a 1 MiB body of small objects is some 25 MB of Python objects.
MAX_REQUESTS_HANDLED = 4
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


def _float(text: str) -> float:
    value = float(text)
    if not math.isfinite(value) or abs(value) > MAX_JSON_FLOAT:
        raise _NumberOutOfRange(f"the number {text[:24]} is out of range (at most {MAX_JSON_FLOAT:g} in size)")
    return value


def _constant(text: str) -> Any:
    raise _NumberOutOfRange(f"{text} is not a JSON number")


# The checks on the text run at C speed (a Python hook per number or a walk of the parsed value
# takes seconds for a 1 MiB body of small items on a busy machine).
_STRING = re.compile(rb'"[^"\\]*(?:\\.[^"\\]*)*"')
_INT_DIGITS = len(str(MAX_JSON_INT))
_DIGITS = re.compile(rb"\d{%d,}" % _INT_DIGITS)
_BRACKETS = bytes.maketrans(b"{}", b"[]")
_NOT_BRACKETS = bytes(c for c in range(256) if c not in b"[]{}")


def parse_json(raw: bytes) -> Any:
    """A request body as JSON within the limits on nesting and numbers."""
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as e:
        raise ApiError(400, "bad_request", f"the request body is not JSON: {e}") from None
    bare = _STRING.sub(b'""', raw)
    edge = False
    for run in _DIGITS.finditer(bare):
        if not _whole_number(bare, run.start(), run.end()):
            continue
        if run.end() - run.start() > _INT_DIGITS:
            number = run.group().decode()
            shown = number if len(number) <= 24 else f"{number[:24]}..."
            raise ApiError(400, "bad_request", f"the number {shown} is out of range (at most {MAX_JSON_INT} in size)")
        edge = True
    try:
        value = json.loads(text, parse_float=_float, parse_constant=_constant)
    except _NumberOutOfRange as e:
        raise ApiError(400, "bad_request", str(e)) from None
    except RecursionError:
        raise ApiError(400, "bad_request", f"the JSON is nested deeper than {MAX_JSON_DEPTH} levels") from None
    except ValueError as e:
        raise ApiError(400, "bad_request", f"the request body is not JSON: {e}") from None
    if _deeper_than(bare, MAX_JSON_DEPTH):
        raise ApiError(400, "bad_request", f"the JSON is nested deeper than {MAX_JSON_DEPTH} levels")
    if edge and not _within_int_range(value):
        raise ApiError(400, "bad_request", f"a whole number is out of range (at most {MAX_JSON_INT} in size)")
    return value


def _whole_number(bare: bytes, start: int, end: int) -> bool:
    """Whether the digits at start:end are a whole number, not a fraction's or exponent's digits."""
    before = bare[start - 1 : start] if start > 0 else b""
    if before == b"-":
        before = bare[start - 2 : start - 1] if start > 1 else b""
    return before not in (b".", b"e", b"E", b"+", b"-") and bare[end : end + 1] not in (b".", b"e", b"E")


def _deeper_than(bare: bytes, depth: int) -> bool:
    """Whether valid JSON text (its strings emptied) nests lists and objects deeper than `depth`:
    with every bracket made `[` or `]`, each pass removes the innermost pairs, so a structure of
    depth d is gone after d passes."""
    brackets = bare.translate(_BRACKETS, _NOT_BRACKETS)
    for _ in range(depth):
        if not brackets:
            return False
        brackets = brackets.replace(b"[]", b"")
    return bool(brackets)


def _within_int_range(value: Any) -> bool:
    """Whole numbers of as many digits as MAX_JSON_INT may still be over it; few such numbers are
    sent, so only a body that has one is walked (no recursion: the depth is checked already)."""
    todo = [value]
    while todo:
        v = todo.pop()
        if isinstance(v, dict):
            todo.extend(v.values())
        elif isinstance(v, list):
            todo.extend(v)
        elif isinstance(v, int) and not isinstance(v, bool) and abs(v) > MAX_JSON_INT:
            return False
    return True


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
