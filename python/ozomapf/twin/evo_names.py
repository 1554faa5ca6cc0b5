"""The robot a Python program opens: ``ROBOT_NAME = "..."`` in the files ozomapf writes.

The editor's web runtime opens a robot by the name it has in the editor
(``EvoHandle(name=ROBOT_NAME)``; ``ozobot-evo`` raises ``MissingRobotSelectorError`` without
one). The writer (``crates/ozomapf-program/src/python_write.rs``) puts the name on a line of its
own, ``ROBOT_NAME = "Evo"`` by default; :func:`with_robot_name` gives the same file for another
robot, quoting the name as the writer does.
"""

from __future__ import annotations

import re
from pathlib import Path

#: The writer's default (``DEFAULT_ROBOT_NAME`` in python_write.rs).
DEFAULT_ROBOT_NAME = "Evo"
_LINE = re.compile(r'^ROBOT_NAME = "(?:[^"\\\n]|\\.)*"$', re.MULTILINE)


def robot_name_line(name: str) -> str:
    """``ROBOT_NAME = "name"``, quoted as python_write.rs's ``robot_name_line`` quotes it."""
    out = []
    for c in name:
        if c in '"\\':
            out.append("\\" + c)
        elif ord(c) < 0x20 or c == "\x7f":
            out.append(f"\\x{ord(c):02x}")
        else:
            out.append(c)
    return f'ROBOT_NAME = "{"".join(out)}"'


def with_robot_name(text: str, name: str) -> str:
    """The program ``text`` (written by ozomapf) opening the robot ``name`` instead."""
    if not name.strip():
        raise ValueError("a robot name must not be empty")
    found = _LINE.findall(text)
    if len(found) != 1:
        raise ValueError("not a program ozomapf wrote: no single ROBOT_NAME line")
    return _LINE.sub(lambda _: robot_name_line(name), text)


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
