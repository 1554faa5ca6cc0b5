"""What a strategy search varies: the display profile's keys that change what the robots see and
do (docs/profile.md) and the plan choice. A :class:`Strategy` is one point of that space; Optuna
proposes it through :func:`suggest`, and the defaults (the paper's prototype, the solver's plan)
are the first trial.

The animation speed ``tile_mm / step_s`` must lie strictly between the blue and the red speed (the
show compiler refuses anything else), so the speeds are searched relative to it: red is
``anim + red_margin``, blue ``anim - blue_margin``, black a fraction of the way from blue to red."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from .choice import PlanChoice

TILE_MM = 52.0
#: The U-turn code forms: the cycles of colours the display shows (the firmware reads a cycle of
#: at least two of red, yellow, cyan, green and magenta).
UTURN_FORMS: dict[str, list[list[int]]] = {
    "prototype": [[255, 0, 0], [255, 255, 0], [0, 255, 255], [255, 255, 0]],
    "red_cyan": [[255, 0, 0], [0, 255, 255]],
    "red_green_magenta": [[255, 0, 0], [0, 255, 0], [255, 0, 255]],
}

#: The defaults as search parameters (the prototype: 1.62 s, red 37, black 30, blue 23, other 21).
DEFAULT_PARAMS: dict[str, Any] = {
    "step_s": 1.62,
    "trail_s": 1.2,
    "red_margin_mm_s": 37.0 - TILE_MM / 1.62,
    "blue_margin_mm_s": TILE_MM / 1.62 - 23.0,
    "black_fraction": (30.0 - 23.0) / 14.0,
    "speed_other_mm_s": 21.0,
    "bars_per_tile": 3,
    "uturn_form": "prototype",
    "uturn_period_s": 0.042,
    "uturn_radius_mm": 6.5,
    "uturn_repeat": 0,
    "uturn_repeat_after_s": 0.3,
    "uturn_repeat_gap_s": 0.1,
    "wait_turn": "corner",
    "stop_lead_mm": 0.0,
    "flash": True,
    "flash_s": 0.3,
    "uturn_weight": 0.0,
    "turn_wait_weight": 0.0,
    "close_pass_weight": 0.0,
}


@dataclass(frozen=True)
class Strategy:
    """One point of the search space: the search parameters (``DEFAULT_PARAMS``' keys)."""

    params: dict[str, Any] = field(default_factory=lambda: dict(DEFAULT_PARAMS))

    def profile(self) -> dict[str, Any]:
        """The display profile's keys, by section (docs/profile.md)."""
        p = self.params
        anim = TILE_MM / p["step_s"]
        red = anim + p["red_margin_mm_s"]
        blue = anim - p["blue_margin_mm_s"]
        black = blue + p["black_fraction"] * (red - blue)
        return {
            "name": "strategy",
            "timing": {"step_s": p["step_s"], "trail_s": p["trail_s"]},
            "bars": {"per_tile": int(p["bars_per_tile"])},
            "uturn": {
                "radius_mm": p["uturn_radius_mm"],
                "period_s": p["uturn_period_s"],
                "colors": UTURN_FORMS[p["uturn_form"]],
                "repeat": int(p["uturn_repeat"]),
                "repeat_after_s": p["uturn_repeat_after_s"],
                "repeat_gap_s": p["uturn_repeat_gap_s"],
            },
            "path": {"wait_turn": p["wait_turn"], "stop_lead_mm": p["stop_lead_mm"]},
            "robot": {
                "speed_red_mm_s": red,
                "speed_black_mm_s": black,
                "speed_blue_mm_s": blue,
                "speed_other_mm_s": p["speed_other_mm_s"],
            },
            "start": {"flash": bool(p["flash"]), "flash_s": p["flash_s"]},
        }

    def plan_choice(self) -> PlanChoice:
        p = self.params
        return PlanChoice(float(p["uturn_weight"]), float(p["turn_wait_weight"]), float(p["close_pass_weight"]))

    @property
    def flash(self) -> bool:
        return bool(self.params["flash"])


#: Kept at their defaults, not searched: fewer bars per tile failed most runs in a probe (29 of 56
#: with 2 bars against 51 with 3; ordering and swap lost their bars' timing).
FIXED: tuple[str, ...] = ("bars_per_tile",)


def suggest(trial: Any) -> Strategy:
    """The strategy an Optuna trial proposes (define-by-run; the same names and ranges always);
    the keys of :data:`FIXED` at their defaults."""
    p: dict[str, Any] = {
        "step_s": trial.suggest_float("step_s", 1.5, 1.8),
        "trail_s": trial.suggest_float("trail_s", 0.9, 1.45),
        "red_margin_mm_s": trial.suggest_float("red_margin_mm_s", 2.5, 10.0),
        "blue_margin_mm_s": trial.suggest_float("blue_margin_mm_s", 5.0, 13.0),
        "black_fraction": trial.suggest_float("black_fraction", 0.3, 0.8),
        "speed_other_mm_s": trial.suggest_float("speed_other_mm_s", 16.0, 36.0),
        "uturn_form": trial.suggest_categorical("uturn_form", list(UTURN_FORMS)),
        "uturn_period_s": trial.suggest_float("uturn_period_s", 0.03, 0.06),
        "uturn_radius_mm": trial.suggest_float("uturn_radius_mm", 5.5, 8.0),
        "uturn_repeat": trial.suggest_int("uturn_repeat", 0, 6),
        "uturn_repeat_after_s": trial.suggest_float("uturn_repeat_after_s", 0.2, 0.8),
        "uturn_repeat_gap_s": trial.suggest_float("uturn_repeat_gap_s", 0.05, 0.2),
        "wait_turn": trial.suggest_categorical("wait_turn", ["corner", "arc"]),
        "stop_lead_mm": trial.suggest_float("stop_lead_mm", 0.0, 6.0),
        "flash": trial.suggest_categorical("flash", [True, False]),
        "flash_s": trial.suggest_float("flash_s", 0.2, 0.4),
        "uturn_weight": trial.suggest_float("uturn_weight", 0.0, 1.0),
        "turn_wait_weight": trial.suggest_float("turn_wait_weight", 0.0, 1.0),
        "close_pass_weight": trial.suggest_float("close_pass_weight", 0.0, 1.0),
    }
    return Strategy({**DEFAULT_PARAMS, **p})
