"""The run log keeps the camera's tracked trajectories of a physical run (``record --tracked``), and
how far each robot was off its planned path, which ``report`` prints."""

from __future__ import annotations

import json

from ozomapf import runlog

TRACKED = {
    "schema": "ozomapf.tracked/1",
    "frames": 2,
    "robots": [
        {"name": "a1", "samples": [{"t_s": 0.0, "x_mm": 26.0, "y_mm": 26.0, "heading_deg": 0.0}]},
        {"name": "a2", "samples": []},
    ],
}


def test_record_keeps_the_tracked_trajectories(cli, tmp_path) -> None:
    log_path = tmp_path / "runs.sqlite3"
    tracked = tmp_path / "tracked.json"
    tracked.write_text(json.dumps(TRACKED))
    r = cli("record", "snake", "--success", "--tracked", tracked, "--runlog", log_path)
    assert r.code == 0, r.err
    r = cli("record", "snake", "--success", "--runlog", log_path)
    assert r.code == 0, r.err
    with runlog.RunLog(log_path) as log:
        first, second = (rec.id for rec in log.records())
        stored = log.tracked(first)
        assert stored is not None
        assert {k: v for k, v in stored.items() if k != "off_path"} == TRACKED
        assert [r["name"] for r in stored["off_path"]] == ["a1", "a2"]
        assert log.tracked(second) is None
        assert log.integrity_check() == "ok"


def test_a_bad_tracked_file_records_nothing(cli, tmp_path) -> None:
    log_path = tmp_path / "runs.sqlite3"
    bad = tmp_path / "tracked.json"
    bad.write_text('{"schema": "ozomapf.tracked/1",\n "frames": }')
    r = cli("record", "snake", "--success", "--tracked", bad, "--runlog", log_path)
    assert r.code == 2 and "tracked.json: line 2: not JSON" in r.err
    bad.write_text('{"schema": "other"}')
    r = cli("record", "snake", "--success", "--tracked", bad, "--runlog", log_path)
    assert r.code == 2 and "not tracked trajectories" in r.err
    assert not log_path.exists() or runlog.RunLog(log_path).count() == 0


def test_tracked_for_a_run_that_is_not_there(tmp_path) -> None:
    with runlog.RunLog(tmp_path / "runs.sqlite3") as log:
        try:
            log.add_tracked(7, TRACKED)
        except runlog.RunLogError as e:
            assert "no run 7" in str(e)
        else:
            raise AssertionError("stored trajectories of a run that does not exist")


def test_report_says_how_far_tracked_robots_were_off_their_paths(cli, tmp_path) -> None:
    # Snake's a1 starts at tile (5, 0) (centre (286, 26) mm on 52 mm tiles) and drives along +x:
    # seen on its line and 3 mm beside it; a2 (start (4, 0)) seen 1 mm beside its line.
    doc = {
        "schema": "ozomapf.tracked/1",
        "frames": 2,
        "robots": [
            {
                "name": "a1",
                "samples": [
                    {"t_s": 0.0, "x_mm": 286.0, "y_mm": 26.0, "heading_deg": 0.0},
                    {"t_s": 0.1, "x_mm": 300.0, "y_mm": 29.0, "heading_deg": 0.0},
                ],
            },
            {"name": "a2", "samples": [{"t_s": 0.0, "x_mm": 240.0, "y_mm": 25.0, "heading_deg": 0.0}]},
        ],
    }
    log_path, tracked = tmp_path / "runs.sqlite3", tmp_path / "tracked.json"
    tracked.write_text(json.dumps(doc))
    r = cli("record", "snake", "--success", "--tracked", tracked, "--runlog", log_path)
    assert r.code == 0, r.err
    assert "off its planned path median 1.2 mm, at most 3.0 mm (a1)" in r.err
    r = cli("report", "--runlog", log_path, "--kind", "physical")
    assert r.code == 0, r.err
    assert "# physical run 1 (snake), tracked: off its planned path median 1.2 mm, at most 3.0 mm (a1)" in r.out
    r = cli("report", "--runlog", log_path, "--json", "-")
    rows = json.loads(r.out)["physical"]["tracked"][0]["off_path"]
    assert rows[0] == {"name": "a1", "samples": 2, "median_mm": 1.5, "max_mm": 3.0}
    assert rows[1]["median_mm"] == rows[1]["max_mm"] == 1.0
    assert len(rows) == 2  # the robots the file has
