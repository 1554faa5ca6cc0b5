"""The child process of one solve of the server (started by ozomapf.server.solver): its memory is
capped (RLIMIT_AS) before ozomapf is imported, its CPU time too, so that a huge or failing solve
ends this process only, never the server.

Reads one JSON request on stdin: ``{"toml", "semantics", "preset", "time_limit_s", "memory_mib"}``.
Writes one JSON line on stdout, ``{"cost": N, "makespan": N}`` followed by the show's JSON text,
or ``{"error": {"status", "kind", "message", "line"}}``.
"""

from __future__ import annotations

import json
import resource
import sys


def _cap(what: int, value: int) -> None:
    _, hard = resource.getrlimit(what)
    if hard != resource.RLIM_INFINITY:
        value = min(value, hard)
    resource.setrlimit(what, (value, value if hard == resource.RLIM_INFINITY else hard))


def main() -> int:
    request = json.loads(sys.stdin.read())
    _cap(resource.RLIMIT_AS, int(request["memory_mib"]) << 20)
    _cap(resource.RLIMIT_CORE, 0)
    _cap(resource.RLIMIT_CPU, int(request["time_limit_s"]) + 10)

    from .errors import ApiError
    from .instances import parse_toml, solve_show

    try:
        instance = parse_toml(request["toml"])
        solved = solve_show(instance, request["semantics"], request["preset"], float(request["time_limit_s"]))
    except ApiError as e:
        error = {"status": e.status, "kind": e.kind, "message": e.message, "line": e.line}
        sys.stdout.write(json.dumps({"error": error}) + "\n")
        return 0
    except MemoryError:
        sys.stdout.write(json.dumps({"error": {"status": 0, "kind": "memory"}}) + "\n")
        return 0
    sys.stdout.write(json.dumps({"cost": solved.cost, "makespan": solved.makespan}) + "\n")
    sys.stdout.write(solved.show_json)
    return 0


if __name__ == "__main__":
    sys.exit(main())
