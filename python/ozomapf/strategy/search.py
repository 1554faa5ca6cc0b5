"""The search: Optuna's TPE sampler, seeded, proposing one strategy at a time (trials evaluated
one after the other, so the sampler sees the same history on any runner); the first trial is the
default strategy. The runs inside a trial are what runs in parallel."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

from ozomapf.twin.dask_runner import Runner

from .evaluate import Evaluation, Problem, evaluate
from .space import DEFAULT_PARAMS, FIXED, Strategy, suggest


@dataclass
class TrialResult:
    number: int
    strategy: Strategy
    successes: int
    runs: int
    error: str | None = None
    evaluation: Evaluation | None = None

    @property
    def rate(self) -> float:
        return self.successes / self.runs if self.runs else 0.0


@dataclass
class SearchResult:
    trials: list[TrialResult] = field(default_factory=list)
    #: The leading trials run again on fresh seeds (``confirm/N``), by trial number.
    confirmed: dict[int, TrialResult] = field(default_factory=dict)

    @property
    def leader(self) -> TrialResult:
        """The trial with the most successes in the search (the earliest among equals)."""
        return max(self.trials, key=lambda t: (t.rate, -t.number))

    @property
    def best(self) -> TrialResult:
        """The confirmed trial with the most confirmation successes (then the search's rate, then
        the earliest); without confirmation, :attr:`leader`."""
        if not self.confirmed:
            return self.leader
        by_number = {t.number: t for t in self.trials}
        number = max(self.confirmed, key=lambda n: (self.confirmed[n].rate, by_number[n].rate, -n))
        return by_number[number]

    @property
    def best_shown(self) -> TrialResult:
        """What is shown of :attr:`best` (the profile's header, the plot): its confirmation runs
        where it was confirmed, else its search runs."""
        best = self.best
        return self.confirmed.get(best.number, best)


def confirm(
    result: SearchResult,
    problems: Sequence[Problem],
    *,
    top: int,
    runs: int,
    seed: int,
    noise_toml: str | None,
    runner: Runner,
    on_trial: Callable[[TrialResult], None] | None = None,
) -> None:
    """Runs the ``top`` leading trials again, ``runs`` runs per plan on fresh seeds, so that the
    best is not merely the luckiest of many close trials (the search's rates are noisy)."""
    leading = sorted((t for t in result.trials if t.error is None), key=lambda t: (-t.rate, t.number))[:top]
    for t in leading:
        ev = evaluate(
            t.strategy,
            problems,
            runs=runs,
            seed=seed,
            trial=f"confirm/{t.number}",
            noise_toml=noise_toml,
            runner=runner,
        )
        done = TrialResult(t.number, t.strategy, ev.successes, ev.runs, evaluation=ev)
        result.confirmed[t.number] = done
        if on_trial is not None:
            on_trial(done)


def search(
    problems: Sequence[Problem],
    *,
    trials: int,
    runs: int,
    seed: int,
    noise_toml: str | None,
    runner: Runner,
    on_trial: Callable[[TrialResult, SearchResult], None] | None = None,
) -> SearchResult:
    """``trials`` strategies, each run ``runs`` times per plan; the sampler seeded by ``seed``."""
    import optuna

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    sampler = optuna.samplers.TPESampler(seed=seed)
    study = optuna.create_study(direction="maximize", sampler=sampler)
    study.enqueue_trial({k: v for k, v in DEFAULT_PARAMS.items() if k not in FIXED})
    result = SearchResult()
    for _ in range(trials):
        trial: Any = study.ask()
        strategy = suggest(trial)
        try:
            ev = evaluate(
                strategy, problems, runs=runs, seed=seed, trial=trial.number, noise_toml=noise_toml, runner=runner
            )
        except ValueError as e:
            # A profile the show compiler refuses (e.g. a code that does not fit): a trial of no success.
            done = TrialResult(trial.number, strategy, 0, 0, error=str(e))
            study.tell(trial, 0.0)
        else:
            done = TrialResult(trial.number, strategy, ev.successes, ev.runs, evaluation=ev)
            study.tell(trial, done.rate)
        result.trials.append(done)
        if on_trial is not None:
            on_trial(done, result)
    return result
