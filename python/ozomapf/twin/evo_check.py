"""``ozomapf program check FILE.py``: the names a Python robot program uses that Ozobot's library
lacks.

:func:`check_python_program` reads the program (``ast``, nothing is run) and resolves every
name it takes from Ozobot's packages against a listing of the library's public API: what
``from ozobot.evo import X`` imports, and every attribute chain on those names and on the robot
(``async with EvoHandle(name=...) as evo`` gives an ``Evo``; a function the robot is passed to
gets it in that parameter), followed through the library's type annotations (``evo.data`` is an
``EvoVirtualMemory``, its ``surface_color`` a region whose ``read()`` gives a ``Sample``, ...).

The listing is the installed library's, read in the Python 3.13 environment of
``scripts/evo-env`` (:mod:`.evo_api_child`); without that environment it is the recorded listing
of ``ozobot-evo`` 0.3.2 (``evo_api_0.3.2.json``, which a test holds equal to the installed one),
and :func:`api_source` says which.
"""

from __future__ import annotations

import ast
import json
import subprocess
from functools import cache
from pathlib import Path
from typing import Any

import ozomapf

from .evo_library import evo_python

RECORDED = Path(__file__).with_name("evo_api_0.3.2.json")
CHILD = Path(__file__).with_name("evo_api_child.py")


@cache
def _listing() -> tuple[dict[str, Any], str]:
    python = evo_python()
    if python is not None:
        got = subprocess.run([str(python), "-I", str(CHILD)], capture_output=True, text=True, check=False)
        if got.returncode == 0:
            live: dict[str, Any] = json.loads(got.stdout)
            return live, f"{', '.join(live['packages'])} as installed for {python}"
    recorded: dict[str, Any] = json.loads(RECORDED.read_text(encoding="utf-8"))
    return recorded, "the recorded listing of ozobot-evo 0.3.2 (no Python 3.13 environment: scripts/evo-env)"


def api_source() -> str:
    """What the names are checked against: the installed library, or the recorded listing."""
    return _listing()[1]


def _split(t: str) -> tuple[str, list[str]]:
    """``A[B[C], D]`` -> ``("A", ["B[C]", "D"])``."""
    t = t.strip()
    if "[" not in t:
        return t, []
    head, inner = t[: t.index("[")], t[t.index("[") + 1 : t.rindex("]")]
    args, depth, cur = [], 0, ""
    for ch in inner:
        if ch == "," and depth == 0:
            args.append(cur.strip())
            cur = ""
            continue
        depth += ch == "["
        depth -= ch == "]"
        cur += ch
    args.append(cur.strip())
    return head, args


def _first_of_union(t: str) -> str:
    depth = 0
    for i, ch in enumerate(t):
        depth += ch == "["
        depth -= ch == "]"
        if ch == "|" and depth == 0:
            return t[:i].strip()
    return t.strip()


class _Checker(ast.NodeVisitor):
    def __init__(self, api: dict[str, Any]) -> None:
        self.modules: dict[str, list[str]] = api["modules"]
        self.classes: dict[str, Any] = api["classes"]
        self.found: list[tuple[int, int, str]] = []
        self.imported: dict[str, str] = {}  # local name -> class (or module) of the API
        self.typed: dict[str, str] = {}  # local name -> API type (the robot)
        self.functions: dict[str, ast.AsyncFunctionDef | ast.FunctionDef] = {}

    def member(self, cls: str, name: str) -> tuple[bool, str | None]:
        todo, seen = [cls], set()
        while todo:
            c = todo.pop(0)
            if c in seen:
                continue
            seen.add(c)
            info = self.classes.get(c)
            if info is None:
                continue
            if name in info["members"]:
                return True, info["members"][name]
            todo += info["bases"]
        return False, None

    def report(self, node: ast.AST, message: str) -> None:
        line, col = getattr(node, "lineno", 0), getattr(node, "col_offset", 0) + 1
        if isinstance(node, ast.Attribute) and node.end_lineno == line and node.end_col_offset is not None:
            col = node.end_col_offset - len(node.attr) + 1  # at the attribute's name
        self.found.append((line, col, message))

    def unknown_module(self, node: ast.AST, name: str) -> None:
        public = ", ".join(sorted(self.modules))
        self.report(node, f"module {name} is not one of the library's public modules checked ({public})")

    def visit_Module(self, node: ast.Module) -> None:
        for item in ast.walk(node):
            if isinstance(item, (ast.FunctionDef, ast.AsyncFunctionDef)):
                self.functions.setdefault(item.name, item)
        for item in ast.walk(node):  # the robot and where it is passed, before the chains
            if isinstance(item, (ast.Import, ast.ImportFrom)):
                self.visit(item)
        for item in ast.walk(node):
            if isinstance(item, (ast.AsyncWith, ast.With)):
                self.bind_handles(item)
        self.pass_robot(node)
        for item in node.body:
            if not isinstance(item, (ast.Import, ast.ImportFrom)):
                self.visit(item)

    def visit_Import(self, node: ast.Import) -> None:
        for a in node.names:
            if a.name.startswith("ozobot.") and a.name not in self.modules:
                self.unknown_module(node, a.name)

    def visit_ImportFrom(self, node: ast.ImportFrom) -> None:
        mod = node.module or ""
        if not mod.startswith("ozobot"):
            return
        names = self.modules.get(mod)
        if names is None:
            self.unknown_module(node, mod)
            return
        for a in node.names:
            if a.name not in names:
                self.report(node, f"{mod} has no {a.name}")
            else:
                self.imported[a.asname or a.name] = a.name

    def bind_handles(self, node: ast.AsyncWith | ast.With) -> None:
        enter = "__aenter__" if isinstance(node, ast.AsyncWith) else "__enter__"
        for item in node.items:
            call = item.context_expr
            if isinstance(call, ast.Call) and isinstance(call.func, ast.Name) and call.func.id in self.imported:
                ok, ret = self.member(self.imported[call.func.id], enter)
                if ok and ret and isinstance(item.optional_vars, ast.Name):
                    self.typed[item.optional_vars.id] = ret

    def pass_robot(self, tree: ast.Module) -> None:
        """A function called with the robot gets it in that parameter (to a fixed point)."""
        changed = True
        while changed:
            changed = False
            for call in ast.walk(tree):
                if not (isinstance(call, ast.Call) and isinstance(call.func, ast.Name)):
                    continue
                fn = self.functions.get(call.func.id)
                if fn is None:
                    continue
                for arg, param in zip(call.args, fn.args.args, strict=False):
                    if isinstance(arg, ast.Name) and arg.id in self.typed and param.arg not in self.typed:
                        self.typed[param.arg] = self.typed[arg.id]
                        changed = True

    def type_of(self, e: ast.expr) -> str | None:
        """The API type of an expression (``None``: not an API value), reporting missing names."""
        if isinstance(e, ast.Name):
            if e.id in self.typed:
                return self.typed[e.id]
            return f"type:{self.imported[e.id]}" if e.id in self.imported else None
        if isinstance(e, ast.Await):
            return self.type_of(e.value)
        if isinstance(e, ast.Call):
            return self.type_of(e.func)
        if isinstance(e, ast.Attribute):
            receiver = self.type_of(e.value)
            if receiver is None:
                return None
            head, args = _split(receiver.removeprefix("type:"))
            if head not in self.classes:
                return None
            ok, ann = self.member(head, e.attr)
            if not ok:
                self.report(e, f"{head} has no attribute {e.attr!r} in the library")
                return None
            if ann == "T" and args:
                return args[0]  # a region's read() gives its type argument
            if ann is None or ann == "None":
                return None
            return _first_of_union(ann)
        return None

    def visit_Attribute(self, node: ast.Attribute) -> None:
        self.type_of(node)
        for child in ast.iter_child_nodes(node):
            if not isinstance(child, ast.Attribute):
                self.visit(child)


def check_python_program(path: Path) -> list[tuple[int, int, str]]:
    """``(line, column, message)`` for each name the program at ``path`` takes from Ozobot's
    packages that the library lacks (columns from 1), in file order; a syntax error is one
    finding. Raises :class:`ozomapf.InputError` if the file cannot be read."""
    try:
        text = Path(path).read_bytes().decode("utf-8")
    except OSError as e:
        raise ozomapf.InputError(f"{path}: cannot read the file: {e.strerror or e}") from None
    except UnicodeDecodeError as e:
        raise ozomapf.InputError(f"{path}: not a text file (not UTF-8 at byte {e.start})") from None
    try:
        tree = ast.parse(text, str(path))
    except SyntaxError as e:
        return [(e.lineno or 0, e.offset or 0, f"SyntaxError: {e.msg}")]
    checker = _Checker(_listing()[0])
    checker.visit(tree)
    return sorted(set(checker.found))
