"""The U-turn code shown again after a gap (profile ``uturn.repeat``, docs/show.md): the page draws
each showing the show lists and nothing in the gaps between them, as ``sample_show`` says."""

from __future__ import annotations

import json
import math
from typing import Any

from display_helpers import reference_frame, screenshot
from PIL import Image
from playwright.sync_api import Browser

import ozomapf
from ozomapf import _core, render

PX_PER_MM = 2.5
REPEAT_TOML = "[uturn]\nrepeat = 2\nrepeat_after_s = 0.3\nrepeat_gap_s = 0.2\n"


def _swap_show() -> str:
    inst = ozomapf.load_instance("swap")
    result = ozomapf.solve(inst, semantics="standard")
    assert result.plan is not None
    text: str = _core.compile_show(inst, result.plan, profile_toml=REPEAT_TOML)
    return text


def _disc_pixels(img: Image.Image, at: list[float], radius_mm: float) -> list[tuple[int, int, int]]:
    """The pixels well inside a code's disc."""
    r = radius_mm * 0.6
    out = []
    for k in range(12):
        a = 2 * math.pi * k / 12
        for f in (0.0, 0.5, 1.0):
            x, y = at[0] + f * r * math.cos(a), at[1] + f * r * math.sin(a)
            px = img.getpixel((math.floor(x * PX_PER_MM), math.floor(y * PX_PER_MM)))
            assert isinstance(px, tuple)
            out.append((int(px[0]), int(px[1]), int(px[2])))
    return out


def test_the_page_draws_each_showing_of_a_repeated_code_and_not_the_gaps(chromium_browser: Browser) -> None:
    show_json = _swap_show()
    show: dict[str, Any] = json.loads(show_json)
    agent = next(a for a in show["agents"] if len(a["uturns"]) >= 2)
    first, second = agent["uturns"][0], agent["uturns"][1]
    assert first["s_mm"] == second["s_mm"] and second["from_s"] > first["until_s"]
    colors = {tuple(c) for c in show["uturn"]["colors"]}
    times = {
        "first showing": (first["from_s"] + first["until_s"]) / 2,
        "gap": (first["until_s"] + second["from_s"]) / 2,
        "shown again": (second["from_s"] + second["until_s"]) / 2,
    }
    with render.show_page(chromium_browser, show_json, px_per_mm=PX_PER_MM) as page:
        for label, t in times.items():
            page.evaluate("(t) => window.ozomapf.seek(t)", t)
            img = screenshot(page)
            frame = reference_frame(show_json, t)
            mine = page.evaluate("() => window.ozomapf.frame()")
            ref = next(a for a in frame["agents"] if a["name"] == agent["name"])
            got = next(a for a in mine["agents"] if a["name"] == agent["name"])
            assert len(got["uturns"]) == len(ref["uturns"]), f"{label} at t={t:.3f}"
            pixels = _disc_pixels(img, first["at"], first["radius_mm"])
            if label == "gap":
                assert not ref["uturns"], f"sample_show draws a code in the gap at t={t:.3f}"
                assert not any(p in colors for p in pixels), f"the page draws the code in the gap at t={t:.3f}"
            else:
                assert len(ref["uturns"]) == 1, f"{label}: sample_show draws {ref['uturns']}"
                want = tuple(ref["uturns"][0]["rgb"])
                assert all(p == want for p in pixels), f"{label} at t={t:.3f}: page {set(pixels)}, code {want}"
