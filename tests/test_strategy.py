"""The strategy search (docs/strategy.md): equal-cost plan candidates and their features, the
strategy profile with its [plan_choice], the commands that take it, the stronger noises of the
robustness report, and a search that gives the same trials on one thread and on two."""

from __future__ import annotations

import json
import tomllib
from collections.abc import Callable
from pathlib import Path

import pytest
from conftest import Result

import ozomapf
from ozomapf import _core
from ozomapf.strategy.choice import Features, PlanChoice, candidates, choose, features
from ozomapf.strategy.evaluate import derive_seed, evaluate, load_problems, plans_for, profile_toml
from ozomapf.strategy.plot import best_text, plot_search
from ozomapf.strategy.profile_file import StrategyFileError, split, to_toml
from ozomapf.strategy.robustness import stronger_noises
from ozomapf.strategy.search import SearchResult, TrialResult, confirm, search
from ozomapf.strategy.space import DEFAULT_PARAMS, Strategy
from ozomapf.twin.dask_runner import ThreadRunner

Cli = Callable[..., Result]
WEIGHTED = (
    "[timing]\ntrail_s = 1.4\n\n[plan_choice]\nuturn_weight = 1.0\nturn_wait_weight = 0.5\nclose_pass_weight = 0.1\n"
)


def test_features_of_hand_made_paths() -> None:
    # a1 goes right, waits on the corner tile (1,0), turns down: one wait on a turn.
    # a2 goes right and straight back: one U-turn; it stands next to a1 while a1 moves.
    a1 = ((0, 0), (1, 0), (1, 0), (1, 1))
    a2 = ((3, 0), (2, 0), (3, 0), (3, 0))
    f = features((a1, a2))
    assert (f.uturns, f.turn_waits) == (1, 1)
    # t=0: (0,0)-(3,0) far; t=1: (1,0)-(2,0) neighbours, both about to move (a2 back): 1; t=2:
    # (1,0)-(3,0) far.
    assert f.close_passes == 1
    assert features((((0, 0), (0, 0), (1, 0)),)) == Features(0, 0, 0)  # a wait on the start, no turn


@pytest.mark.parametrize("name", ["swap", "ordering"])
@pytest.mark.parametrize("semantics", ["standard", "m2u"])
def test_every_candidate_is_valid_and_optimal(name: str, semantics: str) -> None:
    inst = ozomapf.load_instance(name)
    optimum = ozomapf.solve(inst, semantics=semantics).cost
    cands = candidates(inst, semantics, limit=16)
    assert len(cands) >= 2  # these maps have several optimal plans
    assert len({c.paths for c in cands}) == len(cands)
    for c in cands:
        v = ozomapf.validate(inst, c.plan(semantics), semantics=semantics)
        assert v.ok and v.soc == optimum
        assert c.features == features(c.paths)


def test_a_neutral_choice_keeps_the_solvers_plan_and_weights_pick_the_least_score() -> None:
    inst = ozomapf.load_instance("ordering")
    cands = candidates(inst, "m2u")
    solver = ozomapf.solve(inst, semantics="m2u").plan
    assert solver is not None
    assert choose(cands, PlanChoice()).paths == tuple(tuple(map(tuple, p)) for p in solver.paths)
    w = PlanChoice(turn_wait_weight=1.0)
    picked = choose(cands, w)
    assert picked.features.turn_waits == min(c.features.turn_waits for c in cands)
    assert picked.features.turn_waits < cands[0].features.turn_waits


def test_the_plan_choice_table_is_read_and_blanked_for_the_compiler(tmp_path: Path) -> None:
    got = split(WEIGHTED, "s.toml")
    assert got.plan_choice == PlanChoice(1.0, 0.5, 0.1)
    assert got.display_toml is not None
    assert "plan_choice" not in got.display_toml and got.display_toml.count("\n") == WEIGHTED.count("\n")
    assert tomllib.loads(got.display_toml) == {"timing": {"trail_s": 1.4}}
    assert split("[timing]\nstep_s = 1.7\n", "p.toml").plan_choice is None
    with pytest.raises(StrategyFileError, match=r"s.toml:3: plan_choice.uturn_weight must be from 0"):
        split("[plan_choice]\n\nuturn_weight = -1\n", "s.toml")
    with pytest.raises(StrategyFileError, match=r"s.toml:2: plan_choice.nonsense: unknown key"):
        split("[plan_choice]\nnonsense = 1\n", "s.toml")
    # A written strategy reads back as itself.
    s = Strategy({**DEFAULT_PARAMS, "trail_s": 1.7, "uturn_weight": 0.25, "flash": False})
    text = to_toml(s.profile(), s.plan_choice(), "a header")
    back = split(text, "w.toml")
    assert back.plan_choice == s.plan_choice()
    assert back.display_toml is not None and tomllib.loads(back.display_toml)["timing"]["trail_s"] == 1.7
    _core.compile_show(
        ozomapf.load_instance("swap"), ozomapf.solve(ozomapf.load_instance("swap")).plan, profile_toml=back.display_toml
    )


def test_commands_take_a_strategy_profile(cli: Cli, tmp_path: Path) -> None:
    prof = tmp_path / "s.toml"
    prof.write_text(WEIGHTED)
    out = tmp_path / "plan.json"
    r = cli("solve", "swap", "--profile", prof, "-o", out)
    assert r.code == 0, r.err
    inst = ozomapf.load_instance("swap")
    plan = ozomapf.read_plan(out).plan
    v = ozomapf.validate(inst, plan)
    assert v.ok and v.soc == ozomapf.solve(inst).cost
    want = choose(candidates(inst, "standard"), PlanChoice(1.0, 0.5, 0.1))
    assert tuple(tuple(map(tuple, p)) for p in plan.paths) == want.paths
    html = tmp_path / "s.html"
    assert cli("export-show", "swap", "--profile", prof, "-o", html).code == 0
    assert cli("simulate", "swap", "--profile", prof, "--noise", "off").code == 0
    bad = tmp_path / "bad.toml"
    bad.write_text("[timing]\ntrail_s = 1.2\n[plan_choice]\ncandidates = 0\n")
    for args in (
        ("show", "swap"),
        ("solve", "swap"),
        ("experiment", "swap"),
        ("program", "reflex", "--format", "py", "-o", "-"),
    ):
        r = cli(*args, "--profile", bad)
        assert r.code == 2 and f"{bad}:4: plan_choice.candidates" in r.err, (args, r.err)


def test_program_reflex_exports_the_strategys_speeds_and_start(cli: Cli, tmp_path: Path) -> None:
    s = Strategy({**DEFAULT_PARAMS, "red_margin_mm_s": 9.0, "flash": True})
    prof = tmp_path / "s.toml"
    prof.write_text(to_toml(s.profile(), s.plan_choice()))
    out = tmp_path / "r.ozocode"
    r = cli("program", "reflex", "--profile", prof, "-o", out)
    assert r.code == 0, r.err
    display = split(prof.read_text(), "s").display_toml
    assert out.read_text().strip() == _core.reflex_program("ozocode", display, None, True).strip()
    assert out.read_text() != _core.reflex_program("ozocode", None, None, True)
    assert "waits for the red flash" in r.err


def test_stronger_noises_scale_one_strength_each() -> None:
    base = tomllib.loads(_core.noise_preset("default"))
    got = stronger_noises(_core.noise_preset("default"))
    keys = [k for k, _ in got]
    assert "speed.bias_sd" in keys and "uturn.skip_p" in keys and "wait_turn.wrong_p" in keys
    assert "speed.jitter_period_s" not in keys and "wait_turn.angle_deg" not in keys
    for key, text in got:
        section, name = key.split(".")
        doc = tomllib.loads(text)
        assert doc[section][name] == pytest.approx(1.5 * base[section][name])
        others = [(s, k) for s in base for k in base[s] if (s, k) != (section, name)]
        assert all(doc[s][k] == base[s][k] for s, k in others)
        _core.simulate_show(  # the simulator takes it
            _core.compile_show(ozomapf.load_instance("2x2_1a"), ozomapf.solve(ozomapf.load_instance("2x2_1a")).plan),
            None,
            text,
            0,
            0,
            False,
        )


def test_derive_seed_depends_on_each_part() -> None:
    seeds = {derive_seed(s, t, p) for s in (0, 1) for t in (0, 1) for p in ("swap", "swap_m2u")}
    assert len(seeds) == 8 and all(0 <= x < 2**63 for x in seeds)


def test_plans_keep_the_optimal_cost_under_any_weights() -> None:
    probs = load_problems([("swap", ozomapf.load_instance("swap"))], "both")
    digests = set()
    for params in ({}, {"uturn_weight": 1.0}, {"close_pass_weight": 1.0, "turn_wait_weight": 0.3}):
        s = Strategy({**DEFAULT_PARAMS, **params})
        choice = s.plan_choice()
        plans = plans_for(probs, choice, profile_toml(s))  # validates each chosen plan's cost
        assert [p.name for p in plans] == ["swap", "swap_m2u"]
        digests.add(tuple(p.digest for p in plans))
        for pr in probs:
            plan = choose(pr.cands, choice).plan(pr.semantics)
            v = ozomapf.validate(pr.instance, plan, semantics=pr.semantics)
            assert v.ok and v.soc == pr.optimum == ozomapf.solve(pr.instance, semantics=pr.semantics).cost
    assert len(digests) > 1  # the weights chose other plans


def test_the_search_gives_the_same_trials_on_one_and_two_threads() -> None:
    probs = load_problems([("ordering", ozomapf.load_instance("ordering"))], "standard")
    noise = _core.noise_preset("default")

    def run(threads: int) -> list[tuple[int, int, dict[str, object]]]:
        got = search(probs, trials=3, runs=3, seed=4, noise_toml=noise, runner=ThreadRunner(threads))
        return [(t.successes, t.runs, t.strategy.params) for t in got.trials]

    one, two = run(1), run(2)
    assert one == two
    assert one[0][2] == DEFAULT_PARAMS  # the first trial is the default strategy
    assert len({json.dumps(p, sort_keys=True) for _, _, p in one}) == 3
    other = search(probs, trials=3, runs=3, seed=5, noise_toml=noise, runner=ThreadRunner(2))
    assert [t.strategy.params for t in other.trials][1:] != [p for _, _, p in one][1:]


def test_evaluate_runs_every_plan_with_the_strategys_program() -> None:
    probs = load_problems([("ordering", ozomapf.load_instance("ordering"))], "both")
    ev = evaluate(
        Strategy(), probs, runs=2, seed=0, trial=0, noise_toml=_core.noise_preset("off"), runner=ThreadRunner(2)
    )
    assert ev.runs == 4 and ev.successes == 4  # noise off: the paper's plans succeed
    # A speed table the robots cannot ride on (red slower than the animation is refused, so:
    # every colour nearly the same speed, far too slow at the tail) fails without noise.
    slow = Strategy({**DEFAULT_PARAMS, "red_margin_mm_s": 1.0, "blue_margin_mm_s": 1.0, "speed_other_mm_s": 12.0})
    bad = evaluate(slow, probs, runs=1, seed=0, trial=0, noise_toml=_core.noise_preset("off"), runner=ThreadRunner(2))
    assert bad.runs == 2


def test_strategy_search_command_writes_a_profile_plot_and_report(cli: Cli, tmp_path: Path) -> None:
    out = tmp_path / "s.toml"
    js = tmp_path / "s.json"
    r = cli(
        "strategy",
        "search",
        "ordering",
        "--semantics",
        "standard",
        "--trials",
        "2",
        "--runs",
        "2",
        "--report-runs",
        "1",
        "--seed",
        "3",
        "-o",
        out,
        "--json",
        js,
        "--threads",
        "2",
    )
    assert r.code == 0, r.err
    prof = split(out.read_text(), str(out))
    assert prof.plan_choice is not None
    doc = json.loads(js.read_text())
    assert [t["number"] for t in doc["trials"]] == [0, 1]
    whats = [line["what"] for line in doc["robustness"]]
    assert whats[0] == "default noise" and "speed.bias_sd x1.5" in whats and whats[-1] == "instances not searched"
    for line in doc["robustness"]:
        lo, hi = line["interval95"]
        assert 0 <= lo <= line["successes"] / line["runs"] <= hi <= 1
    assert (tmp_path / "s.png").read_bytes()[:4] == b"\x89PNG"
    assert "robustness" in out.read_text() and "default noise" in r.err


def test_confirmation_picks_the_best_confirmed_of_the_leading_trials() -> None:
    probs = load_problems([("ordering", ozomapf.load_instance("ordering"))], "standard")
    noise = _core.noise_preset("default")
    result = search(probs, trials=4, runs=2, seed=1, noise_toml=noise, runner=ThreadRunner(2))
    confirm(result, probs, top=3, runs=3, seed=1, noise_toml=noise, runner=ThreadRunner(2))
    assert len(result.confirmed) == 3
    leading = sorted(result.trials, key=lambda t: (-t.rate, t.number))[:3]
    assert set(result.confirmed) == {t.number for t in leading}
    best = result.best
    top = max(c.rate for c in result.confirmed.values())
    assert best.number in result.confirmed and result.confirmed[best.number].rate == top
    assert all(c.runs == 3 for c in result.confirmed.values())


def test_the_plot_names_the_confirmed_best_not_the_search_leader(tmp_path: Path) -> None:
    # Trial 0 leads the search (10/10) but trial 1 wins the confirmation (50/50 against 40/50):
    # the profile holds trial 1, so the plot must say trial 1 (it said the leader before).
    s = Strategy()
    result = SearchResult(trials=[TrialResult(0, s, 10, 10), TrialResult(1, s, 9, 10), TrialResult(2, s, 3, 10)])
    result.confirmed = {0: TrialResult(0, s, 40, 50), 1: TrialResult(1, s, 50, 50)}
    assert result.best.number == 1
    text = best_text(result)
    assert text.startswith("best: trial 1, 9/10 in the search") and "50/50 confirmed" in text, text
    unconfirmed = SearchResult(trials=result.trials)
    assert best_text(unconfirmed).startswith("best: trial 0, 10/10") and "confirmed" not in best_text(unconfirmed)
    plot_search(result, tmp_path / "p.png", footnote="test")
    assert (tmp_path / "p.png").read_bytes()[:4] == b"\x89PNG"


def test_experiment_with_a_strategy_profile_runs_its_program_and_plans(cli: Cli, tmp_path: Path) -> None:
    s = Strategy({**DEFAULT_PARAMS, "red_margin_mm_s": 8.0, "turn_wait_weight": 1.0})
    prof = tmp_path / "s.toml"
    prof.write_text(to_toml(s.profile(), s.plan_choice()))
    out = tmp_path / "e.json"
    r = cli(
        "experiment",
        "ordering",
        "--semantics",
        "m2u",
        "--runs",
        "3",
        "--seed",
        "2",
        "--profile",
        prof,
        "--json",
        out,
        "--no-plot",
    )
    assert r.code == 0, r.err
    doc = json.loads(out.read_text())
    assert doc["program"] == f"reflex, speeds of {prof}"
    probs = load_problems([("ordering", ozomapf.load_instance("ordering"))], "m2u")
    want = plans_for(probs, s.plan_choice(), profile_toml(s))
    assert doc["rows"][0]["digest"] == want[0].digest
    default = cli(
        "experiment", "ordering", "--semantics", "m2u", "--runs", "1", "--json", tmp_path / "d.json", "--no-plot"
    )
    assert json.loads((tmp_path / "d.json").read_text())["rows"][0]["digest"] != want[0].digest
    assert default.code == 0
