"""The installed layout: one `robotarena` namespace, nothing generic at top level, doctests."""

from __future__ import annotations

import ast
import doctest
import importlib
import pkgutil
import re
import subprocess
import sys
from pathlib import Path

import pytest

SUBPACKAGES = ("control", "robots", "world", "scenarios")
ROOT = Path(__file__).resolve().parents[1]


def test_nothing_generic_lands_at_top_level(tmp_path: Path) -> None:
    code = ("import importlib.util, json; print(json.dumps({n: importlib.util.find_spec(n) "
            "is not None for n in ('control', 'robots', 'world', 'scenarios')}))")
    out = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True,
                         text=True, check=True).stdout
    assert out.strip() == ('{"control": false, "robots": false, "world": false, '
                           '"scenarios": false}')


@pytest.mark.parametrize("name", SUBPACKAGES)
def test_subpackages_are_typed(name: str) -> None:
    package = importlib.import_module(f"robotarena.{name}")
    assert (Path(package.__path__[0]) / "py.typed").is_file()


def _modules() -> list[str]:
    names = []
    for sub in SUBPACKAGES:
        package = importlib.import_module(f"robotarena.{sub}")
        names.append(package.__name__)
        names += [m.name for m in pkgutil.walk_packages(package.__path__, package.__name__ + ".")]
    return sorted(names)


@pytest.mark.parametrize("module_name", _modules())
def test_docstring_examples(module_name: str) -> None:
    module = importlib.import_module(module_name)
    failures, _ = doctest.testmod(module, optionflags=doctest.ELLIPSIS)
    assert failures == 0


def _declared() -> tuple[set[str], set[str]]:
    """Normalised names of the core dependencies and of the optional (non-dev) extras."""
    import tomllib

    project = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"]

    def names(deps: list[str]) -> set[str]:
        return {_normal(re.split(r"[<>=!~ \[;]", dep, maxsplit=1)[0]) for dep in deps}

    extras = {name for extra, deps in project["optional-dependencies"].items()
              if extra != "dev" for name in names(deps)}
    return names(project["dependencies"]), extras


def _normal(name: str) -> str:
    return re.sub(r"[-_.]+", "-", name).lower()


def _guarded(node: ast.AST, parents: dict[ast.AST, ast.AST]) -> bool:
    """Inside ``try: ... except ImportError`` or ``if TYPE_CHECKING:``."""
    while node in parents:
        node = parents[node]
        if isinstance(node, ast.Try) and any(
                isinstance(h.type, ast.Name) and h.type.id in ("ImportError",
                                                               "ModuleNotFoundError")
                for h in node.handlers):
            return True
        if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test):
            return True
    return False


def _in_function(node: ast.AST, parents: dict[ast.AST, ast.AST]) -> bool:
    while node in parents:
        node = parents[node]
        if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef):
            return True
    return False


def _third_party_imports() -> list[tuple[str, str, str]]:
    """(file, top-level module, how) for every absolute import of a non-stdlib module; how is
    ``guarded`` (try/except ImportError, TYPE_CHECKING), ``local`` (in a function) or ``module``."""
    found = []
    for sub in SUBPACKAGES:
        for path in sorted((ROOT / sub).rglob("*.py")):
            tree = ast.parse(path.read_text(encoding="utf-8"))
            parents = {child: node for node in ast.walk(tree)
                       for child in ast.iter_child_nodes(node)}
            for node in ast.walk(tree):
                if isinstance(node, ast.Import):
                    names = [alias.name for alias in node.names]
                elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                    names = [node.module]
                else:
                    continue
                for name in names:
                    top = name.split(".")[0]
                    if top in sys.stdlib_module_names or top in ("robotarena", "__future__"):
                        continue
                    how = ("guarded" if _guarded(node, parents) else
                           "local" if _in_function(node, parents) else "module")
                    found.append((str(path.relative_to(ROOT)), top, how))
    return found


def test_every_runtime_import_is_a_declared_dependency() -> None:
    # `pip install robotarena` without extras must run every command: an import that only
    # works because a dev tool pulled its package in (click, once) fails here
    from importlib.metadata import packages_distributions

    # (optional extras such as `cluster` only inside functions that their command reaches
    # after checking for them; anything else only behind `except ImportError`)
    core, extras = _declared()
    providers = packages_distributions()
    imports = _third_party_imports()
    assert {top for _, top, _ in imports} >= {"numpy", "pymunk", "pygame", "yaml", "typer"}
    undeclared = []
    for where, top, how in imports:
        dists = {_normal(d) for d in providers.get(top, [])}
        if dists & core or how == "guarded" or (how == "local" and dists & extras):
            continue
        undeclared.append(f"{where}: {how} import {top} (from {sorted(dists) or 'nothing'})")
    assert undeclared == []
