"""Lists the public names of the installed ``ozobot-evo`` / ``ozobot-linefollower`` API as JSON.

Run by :mod:`ozomapf.twin.evo_check` with the Python 3.13 of ``scripts/evo-env`` (whose ``ast``
reads the packages' PEP 695 syntax; ozomapf's own Python 3.11 cannot): ``python3.13
evo_api_child.py`` prints the listing of the packages installed there, in the form of the
recorded ``evo_api_0.3.2.json``: per module its public names, per class its bases and members
with the annotated type of each (a method's return type, a property's type; ``null`` where none
is written). Names and annotations only, read from the installed files; nothing is run.
"""

from __future__ import annotations

import ast
import importlib.metadata
import importlib.util
import json
import sys
from pathlib import Path

MODULES = {"ozobot.evo": "ozobot/evo/__init__.py", "ozobot.linefollower": "ozobot/linefollower/__init__.py"}
CLASS_FILES = [
    "ozobot/evo/api/core.py",
    "ozobot/evo/api/handle.py",
    "ozobot/evo/api/sync.py",
    "ozobot/linefollower/api/core.py",
    "ozobot/linefollower/api/handle.py",
    "ozobot/linefollower/api/sync.py",
    "ozobot/linefollower/datatypes.py",
    "ozobot/linefollower/driver/interface.py",
]
KEPT_PRIVATE = ("__init__", "__aenter__", "__enter__")


def _self_attributes(fn: ast.FunctionDef | ast.AsyncFunctionDef) -> list[str]:
    out = []
    for node in ast.walk(fn):
        if isinstance(node, ast.Assign):
            targets = node.targets
        elif isinstance(node, ast.AnnAssign):
            targets = [node.target]
        else:
            continue
        for t in targets:
            is_self = isinstance(t, ast.Attribute) and isinstance(t.value, ast.Name) and t.value.id == "self"
            if is_self and isinstance(t, ast.Attribute) and not t.attr.startswith("_"):
                out.append(t.attr)
    return out


def members_of(cls: ast.ClassDef) -> dict[str, str | None]:
    members: dict[str, str | None] = {}
    for item in cls.body:
        if isinstance(item, (ast.FunctionDef, ast.AsyncFunctionDef)):
            if item.name.startswith("_") and item.name not in KEPT_PRIVATE:
                continue
            members[item.name] = None if item.returns is None else ast.unparse(item.returns)
            if item.name == "__init__":
                for attr in _self_attributes(item):
                    members.setdefault(attr, None)
        elif isinstance(item, ast.Assign):
            for t in item.targets:
                if isinstance(t, ast.Name) and not t.id.startswith("_"):
                    members[t.id] = None
        elif (
            isinstance(item, ast.AnnAssign) and isinstance(item.target, ast.Name) and not item.target.id.startswith("_")
        ):
            members[item.target.id] = ast.unparse(item.annotation)
    return members


def listing(root: Path) -> dict[str, object]:
    modules: dict[str, list[str]] = {}
    for mod, rel in MODULES.items():
        tree = ast.parse((root / rel).read_text(encoding="utf-8"))
        names = [a.asname or a.name for node in tree.body if isinstance(node, ast.ImportFrom) for a in node.names]
        modules[mod] = sorted(set(names))
    classes: dict[str, dict[str, object]] = {}
    for rel in CLASS_FILES:
        for node in ast.parse((root / rel).read_text(encoding="utf-8")).body:
            if isinstance(node, ast.ClassDef):
                bases = [ast.unparse(b).split("[")[0] for b in node.bases]
                classes[node.name] = {"file": rel, "bases": bases, "members": members_of(node)}
            elif isinstance(node, ast.Assign):
                for t in node.targets:  # NamedColor.BLACK = NamedColor(...) after the class
                    if isinstance(t, ast.Attribute) and isinstance(t.value, ast.Name) and t.value.id in classes:
                        classes[t.value.id]["members"][t.attr] = t.value.id  # type: ignore[index]
    versions = [f"{p} {importlib.metadata.version(p)}" for p in ("ozobot-evo", "ozobot-linefollower")]
    return {"packages": versions, "source": f"installed in {root}", "modules": modules, "classes": classes}


def main() -> None:
    spec = importlib.util.find_spec("ozobot.evo")
    if spec is None or spec.origin is None:
        sys.exit("ozobot-evo is not installed in this environment")
    root = Path(spec.origin).parents[2]  # site-packages: .../ozobot/evo/__init__.py
    json.dump(listing(root), sys.stdout, sort_keys=True)
    sys.stdout.write("\n")


if __name__ == "__main__":
    main()
