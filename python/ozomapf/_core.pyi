"""Typed stubs of the Rust module ``ozomapf._core`` (crates/ozomapf-py), checked in CI with
``python -m mypy.stubtest ozomapf._core``. Tiles are ``(x, y)``: x = column, y = row, origin
top-left."""

from collections.abc import Callable, Sequence
from typing import Any, Protocol, final

_XY = tuple[int, int]

__version__: str
DEFAULT_MEMORY_LIMIT_MIB: int
__all__ = [
    "DEFAULT_MEMORY_LIMIT_MIB",
    "Agent",
    "InputError",
    "Instance",
    "Monitor",
    "Plan",
    "PlanCosts",
    "ProgramView",
    "SolveOutcome",
    "Violation",
    "__version__",
    "arena_blind_tiles",
    "arena_gap_crossings",
    "builtin",
    "builtin_names",
    "camera_model",
    "check_ozocode",
    "compile_show",
    "desync_study",
    "detect_instance_format",
    "detect_plan_format",
    "format_names",
    "instance_to_json",
    "interpret_program",
    "load_instance",
    "noise_preset",
    "optimal_cost_brute_force",
    "plan_headings",
    "primitive_placements",
    "primitive_programs",
    "read_instance",
    "read_plan",
    "reflex_program",
    "run_experiment",
    "run_experiment_closed_loop",
    "sample_show",
    "simulate_show",
    "simulate_show_closed_loop",
    "simulate_show_closed_loop_source",
    "simulate_show_controlled",
    "solve",
    "solve_rotations",
    "validate",
    "validate_rotations",
    "write_instance",
    "write_plan",
    "write_scen",
]

class InputError(ValueError):
    """Input that cannot be read: ``str(e)`` is ``source:line: message``."""

    source: str
    line: int | None
    message: str

@final
class Agent:
    def __new__(cls, name: str, start: _XY, goal: _XY) -> Agent: ...
    @property
    def name(self) -> str: ...
    @property
    def start(self) -> _XY: ...
    @property
    def goal(self) -> _XY: ...
    def __eq__(self, other: object, /) -> bool: ...
    def __ne__(self, other: object, /) -> bool: ...

@final
class Instance:
    def __new__(
        cls,
        width: int,
        height: int,
        agents: list[tuple[str, _XY, _XY]],
        blocked: list[_XY] = ...,
        walls: list[tuple[_XY, _XY]] = ...,
        title: str = ...,
    ) -> Instance: ...
    @property
    def width(self) -> int: ...
    @property
    def height(self) -> int: ...
    @property
    def title(self) -> str: ...
    @property
    def agents(self) -> list[Agent]: ...
    @property
    def blocked(self) -> list[_XY]: ...
    @property
    def walls(self) -> list[tuple[_XY, _XY]]: ...
    @property
    def edges(self) -> list[tuple[_XY, _XY]]: ...
    @property
    def num_free(self) -> int: ...
    def individual_costs(self) -> list[int | None]: ...
    def problem(self) -> str | None: ...
    def __eq__(self, other: object, /) -> bool: ...
    def __ne__(self, other: object, /) -> bool: ...

@final
class Plan:
    def __new__(
        cls, paths: list[list[_XY]], names: list[str | None] | None = None, semantics: str | None = None
    ) -> Plan: ...
    @property
    def paths(self) -> list[list[_XY]]: ...
    @property
    def names(self) -> list[str | None]: ...
    @property
    def semantics(self) -> str | None: ...
    @property
    def stated_cost(self) -> int | None: ...
    @property
    def stated_makespan(self) -> int | None: ...
    @property
    def objective(self) -> str | None: ...
    @property
    def solver(self) -> dict[str, Any] | None: ...
    @property
    def horizon(self) -> int: ...
    def __len__(self) -> int: ...
    def __eq__(self, other: object, /) -> bool: ...
    def __ne__(self, other: object, /) -> bool: ...

@final
class PlanCosts:
    @property
    def sum_of_costs(self) -> int: ...
    @property
    def makespan(self) -> int: ...
    @property
    def costs(self) -> list[int]: ...
    @property
    def notes(self) -> list[str]: ...

@final
class Violation:
    @property
    def kind(self) -> str: ...
    @property
    def agents(self) -> list[int]: ...
    @property
    def time(self) -> int | None: ...
    @property
    def cells(self) -> list[_XY]: ...
    @property
    def message(self) -> str: ...

def validate(
    instance: Instance, plan: Plan, semantics: str = "standard", k_robust: int = 0
) -> PlanCosts | Violation: ...

@final
class SolveOutcome:
    @property
    def solved(self) -> bool: ...
    @property
    def plan(self) -> Plan | None: ...
    @property
    def cost(self) -> int | None: ...
    @property
    def reason(self) -> str | None: ...
    @property
    def agent(self) -> int | None: ...
    @property
    def message(self) -> str | None: ...
    @property
    def lower_bound(self) -> int: ...
    @property
    def stats(self) -> dict[str, int | float]: ...

def solve(
    instance: Instance,
    semantics: str = "standard",
    time_limit_s: float | None = None,
    seed: int = 0,
    *,
    suboptimality: float = 1.0,
    objective: str = "soc",
    k_robust: int = 0,
    heuristic: str = "cg",
    targets: bool = True,
    symmetry: bool = True,
    memory_limit_mib: int = ...,
    solver: str = "cbs",
) -> SolveOutcome: ...
def optimal_cost_brute_force(
    instance: Instance, semantics: str = "standard", max_states: int = 1000000
) -> int | str | None: ...
def load_instance(
    spec: str,
    size: tuple[int, int] | None = None,
    scen: tuple[str, str] | None = None,
    agents: int | None = None,
) -> Instance: ...
def read_instance(
    text: str,
    source: str,
    format: str | None = None,
    size: tuple[int, int] | None = None,
    scen: tuple[str, str] | None = None,
    agents: int | None = None,
) -> Instance: ...
def detect_instance_format(text: str, source: str) -> str | None: ...
def write_instance(instance: Instance, format: str) -> str: ...
def write_scen(instance: Instance, map_file_name: str) -> str: ...
def read_plan(text: str, source: str, instance: Instance | None = None) -> tuple[Plan, str, Instance | None]: ...
def detect_plan_format(text: str) -> str | None: ...
def write_plan(plan: Plan, instance: Instance, format: str) -> str: ...
def builtin_names() -> list[str]: ...
def builtin(name: str) -> Instance | None: ...
def instance_to_json(instance: Instance) -> Any: ...
def format_names() -> tuple[list[str], list[str]]: ...

# show.rs (the show compiler, docs/show.md)
def compile_show(
    instance: Instance,
    plan: Plan,
    profile_toml: str | None = None,
    preset: str | None = None,
    allow_invalid: bool = False,
) -> str: ...
def sample_show(show_json: str, t_s: float) -> str: ...
def arena_gap_crossings(show_json: str, layout_json: str) -> str: ...
def arena_blind_tiles(layout_json: str, width: int, height: int, tile_mm: float) -> list[tuple[int, int]]: ...

# sim.rs (the digital twin, docs/twin.md)
def noise_preset(name: str) -> str: ...
def simulate_show(
    show_json: str,
    program_ozocode: str | None = None,
    noise_toml: str | None = None,
    seed: int = 0,
    run_index: int = 0,
    record_trace: bool = False,
    layout_json: str | None = None,
) -> str: ...
def run_experiment(
    show_json: str,
    program_ozocode: str | None = None,
    noise_toml: str | None = None,
    seed: int = 0,
    runs: int = 32,
    threads: int = 0,
    layout_json: str | None = None,
) -> str: ...

# closed_loop.rs (closed-loop execution, docs/closed-loop.md)
def camera_model(name: str) -> str: ...
def simulate_show_closed_loop(
    show_json: str,
    program_ozocode: str | None = None,
    noise_toml: str | None = None,
    seed: int = 0,
    run_index: int = 0,
    record_trace: bool = False,
    camera_toml: str | None = None,
    camera_source: str = "camera",
) -> str: ...
def run_experiment_closed_loop(
    show_json: str,
    program_ozocode: str | None = None,
    noise_toml: str | None = None,
    seed: int = 0,
    runs: int = 32,
    threads: int = 0,
    camera_toml: str | None = None,
    camera_source: str = "camera",
) -> str: ...

_ObservationRow = tuple[int, float, float | None, float | None, float | None, bool]

# closed_loop_source.rs (the closed loop's frames from Python: the full camera pipeline)
def simulate_show_closed_loop_source(
    show_json: str,
    frame_fn: Callable[[float, list[tuple[float, float, float]], list[float]], Sequence[_ObservationRow]],
    frame_rate_hz: float = 30.0,
    latency_s: float = 0.0,
    program_ozocode: str | None = None,
    noise_toml: str | None = None,
    seed: int = 0,
    run_index: int = 0,
    record_trace: bool = False,
) -> str: ...

@final
class Monitor:
    def __new__(cls, show_json: str) -> Monitor: ...
    def observe(self, t_s: float, observations: Sequence[_ObservationRow]) -> str: ...
    def show_time(self, agent: int, t_s: float) -> float: ...
    def time_maps(self) -> str: ...
    def all_ended(self) -> bool: ...

# controlled.rs (robots driven by Python controllers: the .py form of a program in the twin)
@final
class ProgramView:
    def surface_color(self) -> str: ...
    def way_available(self, direction: str) -> bool: ...
    def set_line_follow_speed(self, speed_mm_s: float) -> None: ...
    def choose_direction(self, direction: str) -> None: ...

class _Controller(Protocol):
    def step(self, view: ProgramView, /) -> tuple[Any, ...]: ...

def simulate_show_controlled(
    show_json: str,
    controllers: Sequence[_Controller],
    noise_toml: str | None = None,
    seed: int = 0,
    run_index: int = 0,
    record_trace: bool = False,
) -> str: ...

# program.rs (robot programs, docs/programs.md; rotation-aware planning)
def reflex_program(
    format: str = "ozocode",
    profile_toml: str | None = None,
    preset: str | None = None,
    wait_for_flash: bool = False,
    wheel_track_mm: float = 23.0,
    robot_name: str | None = None,
) -> str: ...
def primitive_programs(
    instance: Instance, plan: Plan, timing_toml: str | None = None, format: str = "ozocode"
) -> list[tuple[str, str]]: ...
def primitive_placements(
    instance: Instance, plan: Plan, timing_toml: str | None = None
) -> list[tuple[str, tuple[int, int], str]]: ...
def solve_rotations(
    instance: Instance,
    semantics: str = "standard",
    start_heading: str | None = None,
    time_limit_s: float | None = None,
    seed: int = 0,
) -> SolveOutcome: ...
def validate_rotations(
    instance: Instance, plan: Plan, semantics: str = "standard", start_heading: str | None = None
) -> PlanCosts | Violation: ...
def plan_headings(plan: Plan) -> list[list[str]] | None: ...
def interpret_program(
    ozocode: str, colors: list[str], segments: int, max_actions: int = 100
) -> list[tuple[str, float, str]]: ...
def check_ozocode(text: str) -> list[tuple[int, int, str]]: ...
def desync_study(
    instance: Instance,
    plan: Plan,
    timing_toml: str | None = None,
    noise_toml: str | None = None,
    seed: int = 0,
    runs: int = 1,
    calibrate: bool = True,
) -> str: ...
