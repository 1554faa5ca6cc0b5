"""``ozomapf convert``: plans and instances between formats."""

from __future__ import annotations

from pathlib import Path

import pytest
from conftest import DATA, run_cli
from optimal_costs import optimal_soc

import ozomapf


def trimmed(path: list[tuple[int, int]]) -> list[tuple[int, int]]:
    """A path without its trailing waits at the end (LaCAM pads every path to the makespan)."""
    while len(path) > 1 and path[-1] == path[-2]:
        path = path[:-1]
    return path


@pytest.fixture
def snake_json(tmp_path: Path) -> Path:
    out = tmp_path / "snake.json"
    assert run_cli("solve", "snake", "--semantics", "m2u", "-o", out).code == 0
    return out


@pytest.mark.parametrize("fmt", ["lacam", "cbsh", "boox"])
def test_plan_json_to_foreign_and_back(tmp_path: Path, snake_json: Path, fmt: str) -> None:
    foreign = tmp_path / f"plan.{fmt}.txt"
    r = run_cli("convert", snake_json, "-o", foreign, "--to", fmt)
    assert r.code == 0, r.err
    assert f"(json plan) -> {foreign} ({fmt} plan)" in r.err
    assert ozomapf._core.detect_plan_format(foreign.read_text()) == fmt
    back = tmp_path / "back.json"
    assert run_cli("convert", foreign, "--instance", "snake", "-o", back).code == 0
    inst = ozomapf.load_instance("snake")
    original = ozomapf.read_plan(snake_json).plan
    again = ozomapf.read_plan(back).plan
    assert [trimmed(p) for p in again.paths] == [trimmed(p) for p in original.paths]
    assert ozomapf.validate(inst, again, "m2u").soc == optimal_soc("snake", "m2u")


def test_foreign_plan_needs_an_instance(tmp_path: Path, snake_json: Path) -> None:
    lacam = tmp_path / "p.txt"
    assert run_cli("convert", snake_json, "-o", lacam, "--to", "lacam").code == 0
    r = run_cli("convert", lacam, "-o", tmp_path / "q.json")
    assert r.code == 2 and str(lacam) in r.err and "instance" in r.err
    assert not (tmp_path / "q.json").exists()


def test_txt_output_needs_to(tmp_path: Path, snake_json: Path) -> None:
    r = run_cli("convert", snake_json, "-o", tmp_path / "p.txt")
    assert r.code == 2 and "give --to FORMAT" in r.err


def test_instance_to_native_and_back(tmp_path: Path) -> None:
    out = tmp_path / "snake.toml"
    r = run_cli("convert", DATA / "10x2_6a_snake.ozomap", "-o", out)
    assert r.code == 0 and "(native)" in r.err
    assert out.read_text().lstrip().startswith("title")
    a, b = ozomapf.load_instance(out), ozomapf.load_instance("snake")
    assert (a.agents, a.walls, a.edges) == (b.agents, b.walls, b.edges)


def test_instance_to_ozomap_with_and_without_size_in_name(tmp_path: Path) -> None:
    named = tmp_path / "10x2_6a_mine.ozomap"
    assert run_cli("convert", "snake", "-o", named).code == 0
    assert ozomapf.load_instance(named).edges == ozomapf.load_instance("snake").edges
    unnamed = tmp_path / "mine.ozomap"
    r = run_cli("convert", "snake", "-o", unnamed)
    assert r.code == 0 and "read" in r.err and "--size 10x2" in r.err
    assert run_cli("info", unnamed).code == 2
    assert run_cli("info", unnamed, "--size", "10x2").code == 0


def test_movingai_map_writes_its_scen_beside_it(tmp_path: Path) -> None:
    out = tmp_path / "e8.map"
    r = run_cli("convert", DATA / "empty-8-8.map", "--scen", DATA / "empty-8-8-even-1.scen", "--agents", 8, "-o", out)
    assert r.code == 0, r.err
    scen = tmp_path / "e8.scen"
    assert scen.is_file() and "(its 8 agents)" in r.err
    back = ozomapf.load_instance(out, scen=scen)
    orig = ozomapf.load_instance(DATA / "empty-8-8.map", scen=DATA / "empty-8-8-even-1.scen", agents=8)
    assert [(a.start, a.goal) for a in back.agents] == [(a.start, a.goal) for a in orig.agents]


def test_instance_with_walls_cannot_be_movingai(tmp_path: Path) -> None:
    out = tmp_path / "snake.map"
    r = run_cli("convert", "snake", "-o", out)
    assert r.code == 2 and "cannot express walls" in r.err
    assert not out.exists() and not (tmp_path / "snake.scen").exists()


def test_json_plan_to_an_instance_format_writes_its_instance(tmp_path: Path, snake_json: Path) -> None:
    out = tmp_path / "inst.toml"
    r = run_cli("convert", snake_json, "-o", out)
    assert r.code == 0 and "writing its instance" in r.err
    assert ozomapf.load_instance(out).agents == ozomapf.load_instance("snake").agents


def test_instance_cannot_become_a_plan(tmp_path: Path) -> None:
    r = run_cli("convert", "snake", "-o", tmp_path / "x.json")
    assert r.code == 2 and "is an instance" in r.err
    r2 = run_cli("convert", "snake", "-o", tmp_path / "x.toml", "--instance", "swap")
    assert r2.code == 2 and "--instance is for plan inputs" in r2.err


def test_unknown_input(tmp_path: Path) -> None:
    junk = tmp_path / "junk.txt"
    junk.write_text("nothing to see\n")
    r = run_cli("convert", junk, "-o", tmp_path / "x.toml")
    assert r.code == 2 and "cannot tell what this file is" in r.err
    missing = run_cli("convert", tmp_path / "missing.txt", "-o", tmp_path / "x.toml")
    assert missing.code == 2 and "missing.txt" in missing.err
