"""Every optimal cost the tests assert is proven by an oracle that shares no code with ozomapf's CBS
(tests/optimal_costs.py lists them), and no test writes an optimal cost as a literal elsewhere.

The oracles are checked too: the SAT encoding agrees with the brute force (both semantics) and with
pymapf's CBS (standard) on random small instances, and every plan an oracle gives passes mapfcheck.
"""

from __future__ import annotations

import ast
import random
import re
from pathlib import Path

import mapfcheck
import oracle_sat
import pymapf
import pytest
from conftest import DATA
from optimal_costs import OPTIMA, ORACLES, SHORT_NAMES, Optimum, optimal_soc

import ozomapf

TESTS = Path(__file__).parent
Cell = tuple[int, int]
Edges = set[tuple[Cell, Cell]]


def load(o: Optimum) -> tuple[list[Cell], list[Cell], Edges]:
    if o.instance.endswith(".map"):
        assert o.scen is not None
        return mapfcheck.load_movingai(str(DATA / o.instance), str(DATA / o.scen), o.agents)
    return mapfcheck.load_ozomap(str(DATA / o.instance))


def pymapf_soc(starts: list[Cell], goals: list[Cell], edges: Edges) -> int:
    """pymapf's CBS on the graph (its nodes are our cells); the plan is checked by mapfcheck."""
    graph = pymapf.ExplicitGraph.undirected(sorted((a, b) for a, b in edges if a < b))
    agents = [pymapf.Agent(f"a{i}", s, g) for i, (s, g) in enumerate(zip(starts, goals, strict=True))]
    sol = pymapf.ConflictBasedSearch(max_expansions=10**6).solve(pymapf.MAPFProblem(graph, agents))
    assert sol is not None, "pymapf found no plan"
    horizon = max(len(p) for p in sol.paths.values())
    steps = [[sol.position_at(f"a{i}", t) for i in range(len(starts))] for t in range(horizon)]
    verdict = mapfcheck.check(starts, goals, edges, steps, "standard")
    assert verdict == ("ok", sol.sum_of_costs, horizon - 1), verdict
    return int(sol.sum_of_costs)


def sat_soc(starts: list[Cell], goals: list[Cell], edges: Edges, semantics: str) -> int:
    got = oracle_sat.optimal_soc(starts, goals, edges, semantics)
    verdict = mapfcheck.check(starts, goals, edges, got.steps, semantics)
    assert verdict[:2] == ("ok", got.soc), verdict
    return got.soc


#: The paper's own plans (boOX SMT-CBS++), one per paper map and semantics.
PAPER_PLANS = TESTS.parent / "crates" / "ozomapf-core" / "data" / "paper-plans"


def read_boox(path: Path, starts: list[Cell], width: int) -> list[list[Cell]]:
    """A boOX solution (``agent # from ---> to (step)`` lines, agents from 1, vertex ``y * W + x``) as
    mapfcheck's steps: every agent's cell at t = 0, 1, ...; a move that does not start where its
    agent stands is an error."""
    moves: dict[int, list[tuple[int, int, int]]] = {}
    for line in path.read_text().splitlines():
        m = re.fullmatch(r"\s*(\d+)\s*#\s*(\d+)\s*--->\s*(\d+)\s*\((\d+)\)\s*", line)
        if m:
            a, u, v, t = map(int, m.groups())
            moves.setdefault(t, []).append((a - 1, u, v))
    assert moves, f"{path}: no moves"
    steps = [list(starts)]
    for t in range(max(moves) + 1):
        now = list(steps[-1])
        for a, u, v in moves.get(t, []):
            assert now[a] == (u % width, u // width), f"{path}: agent {a + 1} is not at {u} at step {t}"
            now[a] = (v % width, v // width)
        steps.append(now)
    return steps


def boox_soc(o: Optimum, starts: list[Cell], goals: list[Cell], edges: Edges) -> int:
    short = next(k for k, v in SHORT_NAMES.items() if v == o.instance)
    width = int(o.instance.split("x")[0])
    steps = read_boox(PAPER_PLANS / f"{short}-{o.semantics}.boox", starts, width)
    verdict = mapfcheck.check(starts, goals, edges, steps, o.semantics)
    assert verdict[0] == "ok", verdict
    return int(verdict[1])


def test_every_optimum_names_an_oracle_that_applies() -> None:
    for o in OPTIMA:
        assert o.oracles, f"{o.instance} {o.semantics}: {o.soc} has no oracle"
        assert set(o.oracles) <= set(ORACLES), o
        assert o.semantics == "standard" or "pymapf" not in o.oracles, f"pymapf is standard semantics only: {o}"
        assert "boox" not in o.oracles or o.instance in SHORT_NAMES.values(), f"boOX plans are of the paper's maps: {o}"
    assert len({(o.instance, o.semantics, o.agents) for o in OPTIMA}) == len(OPTIMA)


@pytest.mark.parametrize(
    ("o", "oracle"), [(o, k) for o in OPTIMA for k in o.oracles], ids=lambda v: getattr(v, "instance", v)
)
def test_optimum_agrees_with_its_oracle(o: Optimum, oracle: str) -> None:
    starts, goals, edges = load(o)
    if oracle == "sic":
        got = mapfcheck.sum_of_individual_costs(starts, goals, edges)
    elif oracle == "pymapf":
        got = pymapf_soc(starts, goals, edges)
    elif oracle == "sat":
        got = sat_soc(starts, goals, edges, o.semantics)
    elif oracle == "boox":
        got = boox_soc(o, starts, goals, edges)
    else:
        inst = ozomapf.load_instance(str(DATA / o.instance))
        got = ozomapf._core.optimal_cost_brute_force(inst, o.semantics, 3_000_000)
    assert got == o.soc, f"{o.instance} {o.semantics}: {oracle} says {got}, the table {o.soc}"


def test_optimum_lookup_by_short_name() -> None:
    assert optimal_soc("snake", "m2u") == optimal_soc("10x2_6a_snake.ozomap", "m2u")
    with pytest.raises(KeyError, match="no proven optimum"):
        optimal_soc("snake", "rotation")


def random_grid(rng: random.Random) -> tuple[ozomapf.Instance, list[Cell], list[Cell], Edges]:
    """A small grid with blocked tiles and 2 or 3 agents, as ozomapf and as mapfcheck see it."""
    w, h = rng.choice([(3, 3), (4, 3), (4, 4), (5, 2)])
    cells = [(x, y) for y in range(h) for x in range(w)]
    blocked = set(rng.sample(cells, rng.randint(0, 3)))
    free = [c for c in cells if c not in blocked]
    k = rng.randint(2, 3)
    starts, goals = rng.sample(free, k), rng.sample(free, k)
    edges = {
        ((x, y), (x + dx, y + dy))
        for (x, y) in free
        for dx, dy in ((1, 0), (-1, 0), (0, 1), (0, -1))
        if (x + dx, y + dy) in free
    }
    agents = [(f"a{i}", s, g) for i, (s, g) in enumerate(zip(starts, goals, strict=True))]
    return ozomapf.Instance(w, h, agents, blocked=sorted(blocked)), starts, goals, edges


def test_sat_oracle_agrees_with_the_brute_force_and_pymapf_on_random_grids() -> None:
    rng = random.Random(20261217)
    compared = {"standard": 0, "m2u": 0}
    differing = 0  # instances where the two semantics' optima differ: the encodings are told apart
    for _ in range(60):
        inst, starts, goals, edges = random_grid(rng)
        if any(mapfcheck.sum_of_individual_costs([s], [g], edges) >= 10**9 for s, g in zip(starts, goals, strict=True)):
            continue  # an unreachable goal
        best = {}
        for semantics in ("standard", "m2u"):
            brute = ozomapf._core.optimal_cost_brute_force(inst, semantics, 2_000_000)
            assert isinstance(brute, int) or brute == "infeasible", brute
            if brute == "infeasible":
                with pytest.raises(ValueError):
                    oracle_sat.optimal_soc(starts, goals, edges, semantics, max_delta=12)
                continue
            best[semantics] = sat_soc(starts, goals, edges, semantics)
            assert best[semantics] == brute, (inst, semantics)
            if semantics == "m2u":
                # 1-robustness forbids exactly what m2u forbids beyond standard: the same optimum.
                robust = oracle_sat.optimal_soc(starts, goals, edges, "standard", k_robust=1)
                assert robust.soc == brute, inst
            compared[semantics] += 1
        if "standard" in best:
            assert pymapf_soc(starts, goals, edges) == best["standard"], inst
        differing += best.get("m2u", 0) > best.get("standard", 0)
    assert min(compared.values()) >= 30 and differing >= 5, (compared, differing)


# The convention's scan: where a test could write an optimal cost as a literal.
COST_WORDS = re.compile(r"sum-of-costs|sum_of_costs|\bsoc\b|\bcost\b|\.cost\b|\.soc\b")
COST_IN_TEXT = re.compile(r"(sum-of-costs |soc=|\"sum_of_costs\": ?)\d+")
HAND_MADE = "# hand-made plan"  # a line's marker: the cost of a plan the test wrote itself, not an optimum
RUST_MARKERS = ("// hand-made plan", "// not an optimum")  # the same in Rust, or a count that is no optimum
EXEMPT = {"optimal_costs.py", "test_oracles.py", "mapfcheck.py", "oracle_sat.py"}


def cost_literals(path: Path) -> list[str]:
    """Lines of `path` that write a cost as a literal: an integer (3 or more; 0, 1 and 2 are exit
    codes and flags) in an assert that speaks of costs, or a text with "sum-of-costs N" or "soc=N"."""
    text = path.read_text()
    lines = text.splitlines()
    found: list[str] = []

    def marked(node: ast.AST) -> bool:
        start, end = node.lineno, getattr(node, "end_lineno", node.lineno) or node.lineno
        return any(HAND_MADE in lines[i - 1] for i in range(start, end + 1))

    for node in ast.walk(ast.parse(text)):
        if isinstance(node, ast.Constant) and isinstance(node.value, str) and COST_IN_TEXT.search(node.value):
            if not marked(node):
                found.append(f"{path.name}:{node.lineno}: {node.value.strip()!r}")
        elif isinstance(node, ast.Assert) and COST_WORDS.search(ast.unparse(node)) and not marked(node):
            for c in ast.walk(node):
                if isinstance(c, ast.Constant) and type(c.value) is int and c.value >= 3:
                    found.append(f"{path.name}:{c.lineno}: {c.value} in {ast.unparse(node)[:80]}")
    return found


def test_no_optimal_cost_is_written_outside_the_table() -> None:
    files = [p for p in sorted(TESTS.rglob("*.py")) if p.name not in EXEMPT]
    assert len(files) > 20
    found = [line for p in files for line in cost_literals(p)]
    assert not found, "take optimal costs from tests/optimal_costs.py (or mark a hand-made plan):\n" + "\n".join(found)


def test_the_scan_finds_a_literal_cost(tmp_path: Path) -> None:
    bad = tmp_path / "test_bad.py"
    bad.write_text(
        'def test_a(r, v):\n    assert "sum-of-costs 49" in r.out\n    assert v.soc == 99\n'
        "    assert v.soc == 7  # hand-made plan\n"
    )
    assert sorted(f.split(":")[1] for f in cost_literals(bad)) == ["2", "3"]


RUST_COST_WORDS = re.compile(r"sum_of_costs|\bsoc\b|\bcost\b|stated_cost|optimum|lower_bound")
RUST_ASSERT = re.compile(r"\b(?:prop_)?assert(?:_eq|_ne)?!\(")
RUST_STRING = re.compile(r'"(?:\\.|[^"\\])*"')
RUST_INT = re.compile(r"(?<![\w.])(\d[\d_]*)(?![\w.])")


def rust_macro_body(text: str, start: int) -> str:
    """The text of the assert macro whose `(` ends at `start`, to its matching `)` (strings skipped)."""
    depth, j = 1, start
    while depth and j < len(text):
        if text[j] == '"':
            j += 1
            while j < len(text) and text[j] != '"':
                j += 2 if text[j] == "\\" else 1
        elif text[j] in "()":
            depth += 1 if text[j] == "(" else -1
        j += 1
    return text[start:j]


def rust_cost_literals(path: Path) -> list[str]:
    """Assert macros of a Rust test that speak of costs and hold an integer literal of 3 or more
    (outside their message strings), unless their lines, or the line above, carry one of RUST_MARKERS."""
    text = path.read_text()
    lines = text.splitlines()
    found: list[str] = []
    for m in RUST_ASSERT.finditer(text):
        body = RUST_STRING.sub('""', rust_macro_body(text, m.end()))
        first = text.count("\n", 0, m.start())
        last = first + body.count("\n")
        marked = any(k in lines[i] for i in range(max(first - 1, 0), last + 1) for k in RUST_MARKERS)
        if marked or not RUST_COST_WORDS.search(body):
            continue
        numbers = [n for n in RUST_INT.findall(body) if int(n.replace("_", "")) >= 3]
        if numbers:
            found.append(f"{path}:{first + 1}: {numbers} in {body[:80]!r}")
    return found


def rust_test_files() -> list[Path]:
    crates = TESTS.parent / "crates"
    return sorted(p for p in crates.rglob("*.rs") if "tests" in p.relative_to(crates).parts[1:] or p.name == "tests.rs")


def test_no_optimal_cost_is_written_in_the_rust_tests() -> None:
    files = rust_test_files()
    assert len(files) > 20
    found = [line for p in files for line in rust_cost_literals(p)]
    assert not found, "Rust tests: take optima from tests/optimal_costs.py (or mark the line):\n" + "\n".join(found)


def test_the_rust_scan_finds_a_literal_cost(tmp_path: Path) -> None:
    bad = tmp_path / "bad.rs"
    bad.write_text(
        '#[test]\nfn a() {\n    assert_eq!(cost, 49, "the {cost} of 7");\n'
        "    assert_eq!(\n        v.sum_of_costs,\n        99\n    );\n"
        "    assert_eq!(v.sum_of_costs, 7); // hand-made plan\n    assert_eq!(v.makespan, 12);\n}\n"
    )
    assert [f.split(":")[1] for f in rust_cost_literals(bad)] == ["3", "4"]
