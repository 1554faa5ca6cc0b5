"""The noise of simulated runs: a preset (``off``, ``default``) or a TOML file of the
simulator's noise sources (docs/twin.md). Every output names the noise it was made with."""

from __future__ import annotations

import contextlib
import os
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

from .. import _core

#: The simulator's presets: ``off`` (no noise: a deterministic twin) and ``default`` (every
#: source on at the strengths docs/twin.md gives).
NOISE_PRESETS: tuple[str, ...] = ("off", "default")


@dataclass(frozen=True)
class NoiseSpec:
    """The noise a run is made with: ``label`` is what outputs record (``off``, ``default`` or
    the file's path), ``toml`` the configuration handed to the simulator (``None``: no noise at
    all; ``""``: the default noise; a TOML text: its sources, the others at their defaults)."""

    label: str
    toml: str | None

    @property
    def is_preset(self) -> bool:
        return self.label in NOISE_PRESETS


def preset_toml(name: str) -> str:
    """The whole TOML of a preset (the binding's ``noise_preset``), so that outputs record every
    source and strength the runs were made with."""
    if name not in NOISE_PRESETS:
        raise ValueError(f"unknown noise preset {name!r} (expected off, default or a .toml file)")
    return _core.noise_preset(name)


def resolve_noise(spec: str | os.PathLike[str]) -> NoiseSpec:
    """``off``, ``default`` or a TOML file, read and checked here: a file that is not UTF-8, not
    TOML, or sets a strength outside its range (docs/twin.md) is an :class:`~ozomapf.InputError`
    naming the file, the line and the key."""
    text = os.fspath(spec)
    if text in NOISE_PRESETS:
        return NoiseSpec(text, preset_toml(text))
    path = Path(text)
    if not path.is_file():
        what = "a folder" if path.is_dir() else "not there"
        raise ValueError(f"--noise must be off, default or a .toml file; {text} is none of these ({what})")
    data = path.read_bytes()
    try:
        toml_text = data.decode("utf-8").removeprefix("\ufeff")
    except UnicodeDecodeError as e:
        hint = " (it looks like UTF-16: save it as UTF-8)" if data[:2] in (b"\xff\xfe", b"\xfe\xff") else ""
        raise _renamed(text, None, f"not a UTF-8 text file (byte {e.start}){hint}") from None
    spec_ = NoiseSpec(text, toml_text)
    check_noise(spec_)
    return spec_


def check_noise(spec: NoiseSpec) -> None:
    """Checks a noise configuration by running the simulator once on a one-tile show (it reads
    the TOML as every run does); errors name ``spec.label``."""
    if spec.toml is None or not hasattr(_core, "simulate_show"):
        return
    tiny = _core.Instance(1, 1, [("a1", (0, 0), (0, 0))])
    show = _core.compile_show(tiny, _core.Plan([[(0, 0)]]))
    with noise_errors(spec):
        _core.simulate_show(show, None, spec.toml, 0, 0, False)


@contextlib.contextmanager
def noise_errors(spec: NoiseSpec) -> Iterator[None]:
    """Errors the simulator raises about the noise TOML (it calls it ``noise``) name the file."""
    try:
        yield
    except _core.InputError as e:
        if getattr(e, "source", None) != "noise":
            raise
        raise _renamed(spec.label, e.line, e.message) from None


def _renamed(source: str, line: int | None, message: str) -> _core.InputError:
    err = _core.InputError(f"{source}:{line}: {message}" if line else f"{source}: {message}")
    err.source, err.line, err.message = source, line, message
    return err
