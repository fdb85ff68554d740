"""Lazy package exports: a package ``__init__`` names its exports as imports under ``TYPE_CHECKING``
(so type checkers and :mod:`kat.code_hash` see them) and loads each from its module on first use."""

from __future__ import annotations

import ast
import importlib
from collections.abc import Callable
from pathlib import Path
from typing import Any


def _exports(init_file: str) -> dict[str, str]:
    """name -> module of every ``from kat.x import name`` under ``if TYPE_CHECKING:`` in ``init_file``."""
    tree = ast.parse(Path(init_file).read_bytes(), init_file)
    found: dict[str, str] = {}
    for node in tree.body:
        if isinstance(node, ast.If) and isinstance(node.test, ast.Name) and node.test.id == "TYPE_CHECKING":
            for stmt in node.body:
                if isinstance(stmt, ast.ImportFrom) and stmt.module:
                    found.update({alias.asname or alias.name: stmt.module for alias in stmt.names})
    return found


def lazy_exports(package: str, init_file: str) -> Callable[[str], Any]:
    """A module ``__getattr__`` for ``package`` that imports an export from its module when first used."""
    exports = _exports(init_file)

    def __getattr__(name: str) -> Any:
        if name not in exports:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = getattr(importlib.import_module(exports[name]), name)
        setattr(importlib.import_module(package), name, value)
        return value

    return __getattr__
