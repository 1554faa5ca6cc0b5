"""An optimal sum-of-costs MAPF solver built on another principle than ozomapf's CBS: a time-expanded
SAT encoding (in the manner of MDD-SAT, Surynek et al. 2016) solved by python-sat's CaDiCaL.
It shares no code with ozomapf; it reads instances as tests/mapfcheck.py does (cells (x, y), an edge
set with both directions) and its plans are checked by mapfcheck.

Sum of costs: an agent's cost is the time of its last arrival at its goal. With the sum of the
agents' shortest distances SIC, the encoding for an extra cost delta asks for a plan of horizon
T = max distance + delta in which at most delta agent-steps are spent beyond each agent's distance;
the first delta = 0, 1, 2, ... that is satisfiable gives the optimum SIC + delta (every plan of cost
SIC + delta has each agent's cost at most its distance + delta <= T, so the horizon loses none).

Semantics, as mapfcheck states them: both forbid two agents on one tile; standard also forbids two
agents swapping tiles along an edge; m2u (move to unoccupied) forbids moving onto a tile occupied one
step before. K-robustness (Atzmon et al. 2018), as ozomapf's validator states it: no agent on a tile
another agent stood on within the last K steps.
"""

from __future__ import annotations

import itertools
from collections import deque
from dataclasses import dataclass

from pysat.card import CardEnc, EncType
from pysat.solvers import Solver

Cell = tuple[int, int]


@dataclass(frozen=True)
class SatOptimum:
    soc: int
    steps: list[list[Cell]]  # steps[t][i]: agent i's cell at time t (mapfcheck's plan form)


def _distances(source: Cell, nbr: dict[Cell, list[Cell]]) -> dict[Cell, int]:
    dist = {source: 0}
    queue = deque([source])
    while queue:
        u = queue.popleft()
        for v in nbr.get(u, ()):
            if v not in dist:
                dist[v] = dist[u] + 1
                queue.append(v)
    return dist


def optimal_soc(
    starts: list[Cell],
    goals: list[Cell],
    edges: set[tuple[Cell, Cell]],
    semantics: str,
    max_delta: int = 60,
    k_robust: int = 0,
) -> SatOptimum:
    """The optimal sum of costs and a plan of that cost; ValueError if none within max_delta."""
    if semantics not in ("standard", "m2u"):
        raise ValueError(f"unknown semantics {semantics}")
    nbr: dict[Cell, list[Cell]] = {}
    for a, b in edges:
        nbr.setdefault(a, []).append(b)
    cells = sorted({c for e in edges for c in e} | set(starts) | set(goals))
    from_start = [_distances(s, nbr) for s in starts]
    to_goal = [_distances(g, nbr) for g in goals]
    dist = [d.get(g) for d, g in zip(from_start, goals, strict=True)]
    if any(d is None for d in dist):
        raise ValueError("an agent cannot reach its goal")
    lengths = [int(d or 0) for d in dist]
    for delta in range(max_delta + 1):
        found = _solve_delta(starts, goals, cells, nbr, from_start, to_goal, lengths, delta, semantics, k_robust)
        if found is not None:
            return SatOptimum(sum(lengths) + delta, found)
    raise ValueError(f"no plan within {max_delta} above the sum of individual costs")


def _solve_delta(starts, goals, cells, nbr, from_start, to_goal, dist, delta, semantics, k_robust):
    n = len(starts)
    horizon = max(dist, default=0) + delta
    var: dict[tuple[int, Cell, int], int] = {}
    top = itertools.count(1)
    for i in range(n):
        budget = dist[i] + delta  # agent i's cost is at most this
        for t in range(horizon + 1):
            for v in cells:
                if from_start[i].get(v, horizon + 1) <= t and to_goal[i].get(v, horizon + 1) <= max(budget - t, 0):
                    var[i, v, t] = next(top)
    clauses: list[list[int]] = []
    at: dict[tuple[int, int], list[tuple[Cell, int]]] = {}
    for (i, v, t), x in var.items():
        at.setdefault((i, t), []).append((v, x))
    for i in range(n):
        clauses.append([var[i, starts[i], 0]])
        clauses.append([var[i, goals[i], horizon]])
        for t in range(horizon + 1):
            here = [x for _, x in at.get((i, t), [])]
            clauses.append(here)  # somewhere (empty: unsatisfiable)
            clauses.extend([-a, -b] for a, b in itertools.combinations(here, 2))
            if t == horizon:
                continue
            for v, x in at.get((i, t), []):
                nxt = [var[i, u, t + 1] for u in [v, *nbr.get(v, [])] if (i, u, t + 1) in var]
                clauses.append([-x, *nxt])
    by_cell: dict[tuple[Cell, int], list[tuple[int, int]]] = {}
    for (i, v, t), x in var.items():
        by_cell.setdefault((v, t), []).append((i, x))
    for (v, t), xs in by_cell.items():
        clauses.extend([-a, -b] for (_, a), (_, b) in itertools.combinations(xs, 2))
        if semantics == "m2u":
            # Nobody enters v at t + 1 if another agent was on v at t.
            for i, x in by_cell.get((v, t + 1), []):
                clauses.extend([-x, -y] for j, y in xs if j != i)
        for d in range(1, k_robust + 1):
            # Nobody on v at t + d (d <= K) if another agent was on v at t.
            for i, x in by_cell.get((v, t + d), []):
                clauses.extend([-x, -y] for j, y in xs if j != i)
    if semantics == "standard":
        for (i, u, t), x in var.items():
            for v in nbr.get(u, []):
                y = var.get((i, v, t + 1))
                if y is None:
                    continue
                for j in range(n):
                    if j != i and (j, v, t) in var and (j, u, t + 1) in var:
                        clauses.append([-x, -y, -var[j, v, t], -var[j, u, t + 1]])
    # late[i, t] (t in dist_i .. horizon - 1) is implied by agent i being off its goal at t or later.
    late: list[int] = []
    for i in range(n):
        prev = None
        for t in range(horizon - 1, dist[i] - 1, -1):
            lt = next(top)
            late.append(lt)
            g = var.get((i, goals[i], t))
            clauses.append([lt] if g is None else [g, lt])
            if prev is not None:
                clauses.append([-prev, lt])
            prev = lt
    top_id = next(top)
    if late:
        card = CardEnc.atmost(lits=late, bound=delta, top_id=top_id, encoding=EncType.seqcounter)
        clauses.extend(card.clauses)
    with Solver(name="cadical153", bootstrap_with=clauses) as solver:
        if not solver.solve():
            return None
        model = {lit for lit in solver.get_model() or [] if lit > 0}
    steps = []
    for t in range(horizon + 1):
        steps.append([next(v for v, x in at[i, t] if x in model) for i in range(n)])
    return steps


def checked_optimum(path: str, semantics: str, k_robust: int = 0) -> int:
    """The optimal sum of costs of the .ozomap file `path`, its plan checked by mapfcheck (and for
    K-robustness by the check below): the form the tests use."""
    import mapfcheck

    starts, goals, edges = mapfcheck.load_ozomap(path)
    got = optimal_soc(starts, goals, edges, semantics, k_robust=k_robust)
    verdict = mapfcheck.check(starts, goals, edges, got.steps, semantics)
    assert verdict[:2] == ("ok", got.soc), verdict
    for t, step in enumerate(got.steps):
        for later in got.steps[t + 1 : t + 1 + k_robust]:
            assert all(later[i] != c for i in range(len(step)) for j, c in enumerate(step) if j != i), t
    return got.soc
