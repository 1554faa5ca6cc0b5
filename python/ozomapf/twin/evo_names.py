"""One file per robot for the Python programs ozomapf writes.

The editor's web runtime opens a robot by the name it has in the editor
(``EvoHandle(name=ROBOT_NAME)``; ``ozobot-evo`` raises ``MissingRobotSelectorError`` without
one). The writer (``crates/ozomapf-program/src/python_write.rs``, through
``_core.reflex_program(..., robot_name=)``) puts the name on a line of its own,
``ROBOT_NAME = "Evo"`` by default.
"""

from __future__ import annotations

import re
from pathlib import Path

#: The writer's default (``DEFAULT_ROBOT_NAME`` in python_write.rs).
DEFAULT_ROBOT_NAME = "Evo"


def file_per_robot(output: str, names: list[str]) -> list[tuple[str, str]]:
    """``(robot name, file)`` for each name: ``output`` itself for one name, else
    ``<stem>_<name><suffix>`` beside it (the name's characters other than letters, digits,
    ``.``, ``_`` and ``-`` as ``_``)."""
    if len(names) != len(set(names)):
        raise ValueError("a robot name is given twice")
    if len(names) == 1:
        return [(names[0], output)]
    if output == "-":
        raise ValueError("several robot names write one file each: give a file name, not -")
    p = Path(output)
    return [(n, str(p.with_name(f"{p.stem}_{re.sub(r'[^A-Za-z0-9._-]', '_', n)}{p.suffix}"))) for n in names]
