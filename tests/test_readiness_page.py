"""The readiness checklist in real Chromium (Debian's, through Playwright): on the served display
page the start stays locked until every robot is checked (button, key, API and the remote page),
the override unlocks it visibly, the phone's remote page shows and ticks the same list, and each
robot's marks (ring, calibration spot) lie on its start tile."""

from __future__ import annotations

import json
from collections.abc import Iterator
from typing import Any

import pytest
from server_http import get, post

import ozomapf
from ozomapf import _core, render
from ozomapf.server import start_server

PX_PER_MM = 3.0
TOKEN = "readiness-test-token"
AUTH = {"X-Ozomapf-Token": TOKEN}


@pytest.fixture(scope="module")
def browser() -> Iterator[Any]:
    with render.chromium() as b:
        yield b


@pytest.fixture(scope="module")
def show() -> str:
    inst = ozomapf.load_instance("ordering")
    plan = ozomapf.solve(inst).plan
    assert plan is not None and ozomapf.validate(inst, plan).ok
    text: str = _core.compile_show(inst, plan)
    return text


@pytest.fixture
def server(show: str) -> Iterator[Any]:
    """Token-protected, as on the LAN: every page must carry the token."""
    with start_server(show, host="127.0.0.2", port=0, allow_lan_token=TOKEN) as h:
        yield h


def open_page(browser: Any, url: str, size: tuple[int, int], errors: list[str]) -> Any:
    page = browser.new_page(viewport={"width": size[0], "height": size[1]})
    page.set_default_timeout(10_000)
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.goto(url)
    return page


def open_display(browser: Any, server: Any, errors: list[str]) -> Any:
    page = open_page(browser, f"{server.urls['display']}&px_per_mm={PX_PER_MM}", (1200, 800), errors)
    page.wait_for_function("document.body.dataset.ready === '1' && !!window.ozomapf.readiness?.state()")
    return page


def phase(page: Any) -> str:
    value: str = page.evaluate("window.ozomapf.state().phase")
    return value


def count(page: Any, text: str) -> None:
    page.wait_for_function(f"document.getElementById('ready-count').textContent === {json.dumps(text)}")


def test_the_start_stays_locked_until_every_robot_is_checked(browser: Any, server: Any, show: str) -> None:
    robots = [a["name"] for a in json.loads(show)["agents"]]
    errors: list[str] = []
    page = open_display(browser, server, errors)
    try:
        count(page, f"0/{len(robots)}")
        assert page.is_disabled("#btn-start")
        # Neither the key, nor the page's API, nor the remote start it.
        page.keyboard.press(" ")
        page.evaluate("window.ozomapf.start()")
        assert phase(page) == "ready"
        assert "Not yet: 0 of 3 robots checked" in (page.text_content("#ready-status") or "")
        assert post(server.base_url, "/api/remote", {"command": "start"}, headers=AUTH).status == 409
        for i, robot in enumerate(robots[:-1]):
            page.check(f"#readiness input[data-robot='{robot}']")
            count(page, f"{i + 1}/{len(robots)}")
            assert page.is_disabled("#btn-start")
            assert page.is_visible("#ready-override")
        page.check(f"#readiness input[data-robot='{robots[-1]}']")
        count(page, f"{len(robots)}/{len(robots)}")
        page.wait_for_function("!document.getElementById('btn-start').disabled")
        assert "Every robot is checked" in (page.text_content("#ready-status") or "")
        assert not page.is_visible("#ready-override")  # nothing to override
        page.click("#btn-start")
        page.wait_for_function("window.ozomapf.state().running")
        # Once running, the start button pauses, even with a robot unchecked meanwhile.
        post(server.base_url, "/api/readiness", {"robot": robots[0], "checked": False}, headers=AUTH)
        count(page, f"{len(robots) - 1}/{len(robots)}")
        assert not page.is_disabled("#btn-start")
        page.keyboard.press(" ")
        page.wait_for_function("window.ozomapf.state().phase === 'paused'")
        page.keyboard.press(" ")  # a run that has begun goes on
        page.wait_for_function("window.ozomapf.state().running")
        page.evaluate("window.ozomapf.reset()")
        page.wait_for_function("document.getElementById('btn-start').disabled")  # a new run waits again
        assert errors == []
    finally:
        page.close()


def test_a_remote_start_the_server_let_through_starts_a_page_that_has_not_heard_the_last_tick(
    browser: Any, server: Any
) -> None:
    """The list's ticks reach the page on its own event stream; a remote start may come first.
    Here the page never hears them (its readiness stream is cut and its polls answer the empty list),
    so only the server's gate stands between the remote and the run."""
    unchecked = get(server.base_url, "/api/readiness", headers=AUTH).body.decode()
    assert json.loads(unchecked)["ready"] is False
    page = browser.new_page(viewport={"width": 1200, "height": 800})
    page.set_default_timeout(10_000)
    errors: list[str] = []
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.route("**/api/events?role=remote*", lambda route: route.abort())
    page.route(
        "**/api/readiness*",
        lambda route: route.fulfill(status=200, content_type="application/json", body=unchecked)
        if route.request.method == "GET"
        else route.continue_(),
    )
    try:
        page.goto(f"{server.urls['display']}&px_per_mm={PX_PER_MM}")
        page.wait_for_function("document.body.dataset.ready === '1' && !!window.ozomapf.readiness?.state()")
        count(page, "0/3")
        page.evaluate("window.ozomapf.start()")  # the page's own start keeps its gate
        assert phase(page) == "ready"
        assert post(server.base_url, "/api/remote", {"command": "start"}, headers=AUTH).status == 409
        assert post(server.base_url, "/api/readiness", {"all": True}, headers=AUTH).json()["ready"]
        deadline_polls = 100
        while post(server.base_url, "/api/remote", {"command": "pause"}, headers=AUTH).json()["listeners"] < 1:
            deadline_polls -= 1
            assert deadline_polls > 0, "the display never listened to the remote"
            page.wait_for_timeout(100)
        assert post(server.base_url, "/api/remote", {"command": "start"}, headers=AUTH).status == 200
        page.wait_for_function("window.ozomapf.state().running")
        count(page, "0/3")  # it still has not heard the ticks: the server's gate decided
        assert errors == []
    finally:
        page.close()


def test_the_override_unlocks_the_start_and_says_so(browser: Any, server: Any) -> None:
    errors: list[str] = []
    page = open_display(browser, server, errors)
    try:
        page.check("#readiness input[data-robot='a1']")
        count(page, "1/3")
        assert not page.is_visible("#override-banner")
        page.click("#ready-override")
        page.wait_for_function("!document.getElementById('btn-start').disabled")
        banner = page.locator("#override-banner")
        assert banner.is_visible() and "1 of 3 robots checked" in (banner.text_content() or "")
        assert "override" in (banner.text_content() or "")
        assert page.text_content("#ready-override") == "Undo “start anyway”"
        assert post(server.base_url, "/api/remote", {"command": "start"}, headers=AUTH).status == 200
        page.wait_for_function("window.ozomapf.state().running")
        page.evaluate("window.ozomapf.reset()")
        page.click("#ready-override")  # undone: locked again
        page.wait_for_function("document.getElementById('btn-start').disabled")
        assert not page.is_visible("#override-banner")
        assert errors == []
    finally:
        page.close()


def test_the_remote_page_shows_and_ticks_the_same_list(browser: Any, server: Any) -> None:
    errors: list[str] = []
    display = open_display(browser, server, errors)
    phone = open_page(browser, server.urls["remote"], (390, 844), errors)
    try:
        phone.wait_for_selector("#checklist:not([hidden])")
        assert phone.is_disabled("#start")
        assert phone.locator("#ready-robots li").count() == 3
        assert "column 1, row 1, facing right" in (phone.text_content("#ready-robots li:first-child") or "")
        # Ticked on the phone, seen on the display; ticked on the display, seen on the phone.
        phone.check("#ready-robots input[data-robot='a2']")
        count(display, "1/3")
        assert display.is_checked("#readiness input[data-robot='a2']")
        display.check("#readiness input[data-robot='a3']")
        count(phone, "2/3")
        assert phone.is_checked("#ready-robots input[data-robot='a3']")
        assert not phone.is_checked("#ready-robots input[data-robot='a1']")
        assert phone.is_disabled("#start") and display.is_disabled("#btn-start")
        phone.check("#ready-robots input[data-robot='a1']")
        count(display, "3/3")
        phone.wait_for_function("!document.getElementById('start').disabled")
        phone.click("#start")  # the phone starts the run on the display
        display.wait_for_function("window.ozomapf.state().running")
        # The override, set on the display, shows on the phone.
        display.evaluate("window.ozomapf.reset()")
        display.uncheck("#readiness input[data-robot='a1']")
        phone.wait_for_function("document.getElementById('start').disabled")
        display.click("#ready-override")
        phone.wait_for_function("!document.getElementById('start').disabled")
        assert phone.text_content("#ready-override") == "Undo “start anyway”"
        assert errors == []
    finally:
        phone.close()
        display.close()


def test_each_robots_marks_lie_on_its_start_tile(browser: Any, server: Any, show: str) -> None:
    data = json.loads(show)
    tile = data["display"]["tile_mm"]
    radius = data["profile"]["robot"]["radius_mm"]
    errors: list[str] = []
    page = open_display(browser, server, errors)
    try:
        for agent in data["agents"]:
            name, (x, y) = agent["name"], agent["start"]
            page.click(f"#readiness button[data-calibrate='{name}']")
            corner = page.evaluate("(p) => window.ozomapf.toScreen(p)", [x * tile, y * tile])
            centre = page.evaluate("(p) => window.ozomapf.toScreen(p)", [(x + 0.5) * tile, (y + 0.5) * tile])
            ring = page.locator(f".ready-mark[data-robot='{name}']").bounding_box()
            assert ring is not None
            assert abs(ring["x"] - corner[0]) < 1 and abs(ring["y"] - corner[1]) < 1
            assert abs(ring["width"] - tile * PX_PER_MM) < 1
            disk = page.locator(f".ready-mark[data-robot='{name}'] .ready-disk")
            box = disk.bounding_box()
            assert disk.is_visible() and box is not None
            assert abs(box["x"] + box["width"] / 2 - centre[0]) < 1
            assert abs(box["y"] + box["height"] / 2 - centre[1]) < 1
            assert box["width"] > 2 * radius * PX_PER_MM  # a robot fits on the calibration spot
            steps = page.locator(f".ready-mark[data-robot='{name}'] .ready-steps")
            assert steps.is_visible() and "blinks white" in (steps.text_content() or "")
            # Only the chosen robot's spot shows.
            assert page.locator(".ready-disk:visible").count() == 1
        page.click(f"#readiness button[data-calibrate='{data['agents'][-1]['name']}']")
        assert page.locator(".ready-disk:visible").count() == 0
        # While the show runs nothing of the checklist is drawn over the map.
        page.click("#ready-override")
        page.wait_for_function("!document.getElementById('btn-start').disabled")
        page.click("#btn-start")
        page.wait_for_function("window.ozomapf.state().running")
        assert not page.is_visible("#readiness") and not page.is_visible(".ready-mark")
        assert errors == []
    finally:
        page.close()


def test_the_labels_print_one_robot_sized_disc_per_robot(browser: Any, server: Any, show: str) -> None:
    errors: list[str] = []
    page = open_display(browser, server, errors)
    try:
        page.evaluate("() => { window.printed = 0; window.print = () => { window.printed += 1; }; }")
        page.click("#ready-print")
        assert page.evaluate("window.printed") == 1
        page.emulate_media(media="print")
        discs = page.locator(".label-disc")
        assert [discs.nth(i).text_content() for i in range(discs.count())] == [
            a["name"] for a in json.loads(show)["agents"]
        ]
        box = discs.first.bounding_box()
        assert box is not None and abs(box["width"] - 28 * 96 / 25.4) < 1  # 28 mm across on paper
        assert not page.is_visible("#readiness") and not page.is_visible("#controls")
        assert errors == []
    finally:
        page.close()


MIRRORED_ORDERING = """
title = "ordering, robots on the right"
map = \"\"\"
.....
.....
.....
\"\"\"

[[agents]]
name = "r1"
start = [4, 0]
goal = [0, 1]

[[agents]]
name = "r2"
start = [4, 2]
goal = [1, 1]
"""


def test_the_panel_docks_on_the_side_with_fewer_start_tiles(browser: Any, show: str, tmp_path: Any) -> None:
    """Ordering's robots start left and right (1 of 3 under a panel on the right: it stays); a map
    whose robots all start on the right gets the panel on the left, until ⇆ puts it back."""
    path = tmp_path / "right.toml"
    path.write_text(MIRRORED_ORDERING)
    inst = ozomapf.load_instance(str(path))
    plan = ozomapf.solve(inst).plan
    assert plan is not None and ozomapf.validate(inst, plan).ok
    for text, left in ((show, False), (_core.compile_show(inst, plan), True)):
        with start_server(text, host="127.0.0.2", port=0, allow_lan_token=TOKEN) as server:
            errors: list[str] = []
            page = open_display(browser, server, errors)
            try:
                page.wait_for_function("document.getElementById('ready-count').textContent.includes('/')")
                assert page.evaluate("document.getElementById('readiness').classList.contains('left')") == left
                box = page.locator("#readiness").bounding_box()
                assert box is not None and (box["x"] < 100) == left
                page.click("#ready-side")
                assert page.evaluate("document.getElementById('readiness').classList.contains('left')") != left
                page.set_viewport_size({"width": 1100, "height": 800})  # a new layout: the choice by hand stays
                # Wait until the marks follow the new layout (the panel's side is chosen there too).
                page.wait_for_function(
                    """() => {
                        const a = window.ozomapf.show().agents[0];
                        const t = window.ozomapf.show().display.tile_mm;
                        const [x] = window.ozomapf.toScreen([a.start[0] * t, a.start[1] * t]);
                        const m = document.querySelector(`.ready-mark[data-robot="${a.name}"]`);
                        return Math.abs(m.getBoundingClientRect().left - x) < 1;
                    }"""
                )
                assert page.evaluate("document.getElementById('readiness').classList.contains('left')") != left
                assert errors == []
            finally:
                page.close()
