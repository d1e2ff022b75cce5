"""The installed layout: one `robotarena` namespace, nothing generic at top level, doctests."""

from __future__ import annotations

import doctest
import importlib
import pkgutil
import subprocess
import sys
from pathlib import Path

import pytest

SUBPACKAGES = ("control", "robots", "world", "scenarios")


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
