"""Solving for the server: each solve runs in a child process (ozomapf.server.solve_worker) with
the limits of ozomapf.server.limits (the solver's time limit, a wall-clock deadline, a memory
cap), one at a time. A solve that runs out of time or memory, or crashes, ends its child only;
the server answers 422 and serves the next request as before."""

from __future__ import annotations

import asyncio
import contextlib
import json
import os
import signal
import sys
from dataclasses import dataclass
from pathlib import Path

from . import limits
from .errors import ApiError

PACKAGE_ROOT = Path(__file__).resolve().parent.parent.parent


@dataclass(frozen=True)
class Solved:
    show_json: str
    cost: int
    makespan: int


def _child_env() -> dict[str, str]:
    env = dict(os.environ)
    path = env.get("PYTHONPATH")
    env["PYTHONPATH"] = f"{PACKAGE_ROOT}{os.pathsep}{path}" if path else str(PACKAGE_ROOT)
    # The Rust core's allocator reserves 1 GiB of address space up front by default: reserve in
    # small steps so that the address-space cap measures what the solve uses.
    env["MIMALLOC_ARENA_RESERVE"] = "64MiB"
    env["MALLOC_ARENA_MAX"] = "2"
    return env


async def solve(toml: str, semantics: str, preset: str | None) -> Solved:
    """Solves a native TOML instance (already checked against the limits) in a child process."""
    request = {
        "toml": toml,
        "semantics": semantics,
        "preset": preset,
        "time_limit_s": limits.SOLVE_TIME_LIMIT_S,
        "memory_mib": limits.SOLVE_MEMORY_MIB,
    }
    proc = await asyncio.create_subprocess_exec(
        sys.executable,
        "-P",
        "-m",
        "ozomapf.server.solve_worker",
        stdin=asyncio.subprocess.PIPE,
        stdout=asyncio.subprocess.PIPE,
        stderr=asyncio.subprocess.PIPE,
        env=_child_env(),
        start_new_session=True,  # Ctrl-C in the terminal stops the server, which ends the child
    )
    try:
        out, err = await asyncio.wait_for(
            proc.communicate(json.dumps(request).encode()), limits.SOLVE_TIME_LIMIT_S + limits.SOLVE_GRACE_S
        )
    except TimeoutError:
        raise ApiError(
            422, "no_plan", f"no plan within the server's time limit of {limits.SOLVE_TIME_LIMIT_S:g} s"
        ) from None
    finally:
        if proc.returncode is None:
            with contextlib.suppress(ProcessLookupError):
                proc.kill()
            await proc.wait()
    return _answer(proc.returncode or 0, out, err)


def _answer(code: int, out: bytes, err: bytes) -> Solved:
    head, _, show = out.partition(b"\n")
    try:
        meta = json.loads(head) if head else None
    except ValueError:
        meta = None
    error = meta.get("error") if isinstance(meta, dict) else None
    out_of_memory = (error is not None and error.get("kind") == "memory") or (
        meta is None and (b"memory allocation" in err or b"MemoryError" in err or code == -signal.SIGKILL)
    )
    if out_of_memory:
        memory = f"{limits.SOLVE_MEMORY_MIB} MiB"
        raise ApiError(422, "no_plan", f"the solve needed more than the server's {memory} of memory")
    if meta is None and code == -signal.SIGXCPU:
        raise ApiError(422, "no_plan", f"no plan within the server's time limit of {limits.SOLVE_TIME_LIMIT_S:g} s")
    if error is not None:
        raise ApiError(int(error["status"]), str(error["kind"]), str(error["message"]), line=error.get("line"))
    if not isinstance(meta, dict) or code != 0:
        raise ApiError(500, "internal", f"the solve ended without an answer (exit {code})")
    return Solved(show.decode(), int(meta["cost"]), int(meta["makespan"]))
