"""Runs on a real Dask cluster (distributed.LocalCluster, worker processes): the same outcomes as
on threads here, for ``ozomapf experiment --scheduler local:2`` and for a strategy's evaluation."""

from __future__ import annotations

import json
from collections.abc import Callable, Iterator
from pathlib import Path

import pytest
from conftest import NOISY_TOML, Result

import ozomapf
from ozomapf import _core, twin
from ozomapf.strategy.evaluate import evaluate, load_problems
from ozomapf.strategy.space import DEFAULT_PARAMS, Strategy
from ozomapf.twin.dask_runner import DaskRunner, SchedulerError, ThreadRunner, parse_address

Cli = Callable[..., Result]


@pytest.fixture(scope="module")
def cluster() -> Iterator[DaskRunner]:
    runner = DaskRunner("local:2")
    try:
        yield runner
    finally:
        runner.close()


def test_experiment_on_a_local_cluster_prints_the_same_table(cli: Cli, tmp_path: Path) -> None:
    (tmp_path / "noisy.toml").write_text(NOISY_TOML)
    args = ("swap", "--semantics", "standard", "--runs", "16", "--seed", "14", "--noise", str(tmp_path / "noisy.toml"))
    args += ("--no-plot",)
    here = cli("experiment", *args, "--threads", "1", "--json", tmp_path / "a.json")
    dask = cli("experiment", *args, "--scheduler", "local:2", "--json", tmp_path / "b.json")
    assert here.code == 0 and dask.code == 0, dask.err
    assert here.out == dask.out
    a, b = (json.loads((tmp_path / f"{n}.json").read_text()) for n in "ab")
    assert a["rows"] == b["rows"] and a["failures"] == b["failures"]
    # Under this noise swap fails sometimes: the comparison compares outcomes of both kinds.
    assert 0 < a["rows"][0]["success"] < 16


def test_run_experiment_api_on_the_cluster(cluster: DaskRunner) -> None:
    plans = twin.build_plans([("ordering", ozomapf.load_instance("ordering"))], "both")
    noise = twin.resolve_noise("default")
    here = twin.run_experiment(plans, runs=5, seed=3, noise=noise, threads=2)
    there = twin.run_experiment(plans, runs=5, seed=3, noise=noise, runner=cluster)
    assert [p.failures for p in here.plans] == [p.failures for p in there.plans]
    assert [r.to_json() for r in here.rows()] == [r.to_json() for r in there.rows()]


def test_a_strategys_runs_are_the_same_on_threads_and_on_dask(cluster: DaskRunner) -> None:
    probs = load_problems([("swap", ozomapf.load_instance("swap"))], "standard")
    s = Strategy({**DEFAULT_PARAMS, "trail_s": 1.3, "uturn_weight": 1.0})
    noise = NOISY_TOML
    a = evaluate(s, probs, runs=6, seed=2, trial=7, noise_toml=noise, runner=ThreadRunner(1))
    b = evaluate(s, probs, runs=6, seed=2, trial=7, noise_toml=noise, runner=cluster)
    assert a.failures == b.failures and a.runs == 6
    c = evaluate(s, probs, runs=6, seed=2, trial=8, noise_toml=noise, runner=cluster)
    assert c.failures != a.failures  # another trial, other draws


def test_bad_scheduler_addresses_are_refused(cli: Cli) -> None:
    assert parse_address("local:3") == ("local", 3)
    assert parse_address("tcp://10.0.0.5:8786") == ("remote", "tcp://10.0.0.5:8786")
    for bad in ("local:0", "local:x", "10.0.0.5", "http://h:1"):
        with pytest.raises(SchedulerError):
            parse_address(bad)
    r = cli("experiment", "swap", "--runs", "1", "--no-plot", "--scheduler", "nowhere")
    assert r.code == 2 and "expected local:N or tcp://HOST:PORT" in r.err


def test_a_search_on_the_cluster_gives_the_same_trials(cluster: DaskRunner) -> None:
    from ozomapf.strategy.search import search

    probs = load_problems([("ordering", ozomapf.load_instance("ordering"))], "both")
    noise = _core.noise_preset("default")
    here = search(probs, trials=3, runs=2, seed=9, noise_toml=noise, runner=ThreadRunner(2))
    there = search(probs, trials=3, runs=2, seed=9, noise_toml=noise, runner=cluster)
    assert [(t.strategy.params, t.successes, t.runs) for t in here.trials] == [
        (t.strategy.params, t.successes, t.runs) for t in there.trials
    ]
    assert [e.failures for e in (t.evaluation for t in here.trials) if e] == [
        e.failures for e in (t.evaluation for t in there.trials) if e
    ]


def test_strategy_search_with_a_local_cluster_writes_the_same_profile(cli: Cli, tmp_path: Path) -> None:
    args = (
        "strategy",
        "search",
        "ordering",
        "--trials",
        "3",
        "--runs",
        "2",
        "--confirm",
        "2",
        "--confirm-runs",
        "2",
        "--report-runs",
        "1",
        "--no-plot",
    )
    a = cli(*args, "--threads", "2", "-o", tmp_path / "a.toml")
    b = cli(*args, "--scheduler", "local:2", "-o", tmp_path / "b.toml")
    assert a.code == 0 and b.code == 0, b.err
    assert "on Dask local:2" in b.err
    assert (tmp_path / "a.toml").read_text() == (tmp_path / "b.toml").read_text()
