"""Every optimal sum of costs the tests assert, each with the oracles that prove it.

The convention (enforced by tests/test_oracles.py): a test that asserts a solver's sum of costs takes
the number from here (``optimal_soc``), never writes it as a literal; test_oracles.py checks every
entry against each oracle named beside it, and fails on an entry without one.

The oracles, none of which shares code with ozomapf's CBS:
- ``sic``: the sum of individual shortest paths (tests/mapfcheck.py's ``sum_of_individual_costs``),
  a lower bound; with a valid plan of that cost it is the optimum.
- ``pymapf``: pymapf 0.9.0's ConflictBasedSearch (the real package, the ``bench`` extra), standard
  semantics only; its plan is checked by mapfcheck.
- ``sat``: tests/oracle_sat.py, a time-expanded SAT encoding solved by python-sat; both semantics;
  its plan is checked by mapfcheck.
- ``brute-force``: ozomapf's joint-state brute force (crates/ozomapf-solve/src/brute_force.rs,
  written apart from CBS), where its state budget reaches.
- ``boox``: the paper's own plans, stored in crates/ozomapf-core/data/paper-plans/. They come from
  boOX 2-022's SMT-CBS++ (Surynek), the solver the paper's prototype ran, which was run once
  outside the repository (that folder's README). boOX proves its plans optimal under its own cost,
  which is this sum of costs plus one per agent (its log prints it). The test reads each plan with
  a parser of its own, checks it with mapfcheck and takes its sum of costs.
"""

from __future__ import annotations

from dataclasses import dataclass

ORACLES = ("sic", "pymapf", "sat", "brute-force", "boox")


@dataclass(frozen=True)
class Optimum:
    instance: str  # a file in tests/data: an .ozomap, or a MovingAI .map with scen and agents
    semantics: str
    soc: int
    oracles: tuple[str, ...]
    scen: str | None = None
    agents: int = 0


OPTIMA = [
    Optimum("10x2_6a_snake.ozomap", "standard", 84, ("sic", "pymapf", "sat", "boox")),
    Optimum("10x2_6a_snake.ozomap", "m2u", 99, ("sat", "boox")),
    Optimum("8x3_6a_swap.ozomap", "standard", 49, ("pymapf", "sat", "boox")),
    Optimum("8x3_6a_swap.ozomap", "m2u", 53, ("sat", "boox")),
    Optimum("5x3_3a_ordering.ozomap", "standard", 15, ("pymapf", "sat", "brute-force", "boox")),
    Optimum("5x3_3a_ordering.ozomap", "m2u", 21, ("sat", "brute-force", "boox")),
    Optimum("5x5_4a_rotation.ozomap", "standard", 32, ("sic", "pymapf", "sat", "brute-force", "boox")),
    Optimum("5x5_4a_rotation.ozomap", "m2u", 32, ("sic", "sat", "brute-force", "boox")),
    Optimum("3x3_2a.ozomap", "standard", 5, ("pymapf", "sat", "brute-force")),
    Optimum("3x3_2a.ozomap", "m2u", 6, ("sat", "brute-force")),
    Optimum("empty-8-8.map", "standard", 46, ("sic", "pymapf"), scen="empty-8-8-even-1.scen", agents=8),
    Optimum("empty-8-8.map", "standard", 74, ("pymapf", "sat"), scen="empty-8-8-even-1.scen", agents=16),
]

# The short names the command line knows for the paper's maps.
SHORT_NAMES = {
    "snake": "10x2_6a_snake.ozomap",
    "swap": "8x3_6a_swap.ozomap",
    "ordering": "5x3_3a_ordering.ozomap",
    "rotation": "5x5_4a_rotation.ozomap",
}


def optimal_soc(instance: str, semantics: str, agents: int = 0) -> int:
    """The proven optimal sum of costs of ``instance`` (a file name in tests/data or a short name)."""
    name = SHORT_NAMES.get(instance, instance)
    for o in OPTIMA:
        if (o.instance, o.semantics, o.agents) == (name, semantics, agents):
            return o.soc
    raise KeyError(f"no proven optimum for {instance} {semantics} {agents or ''} in tests/optimal_costs.py")
