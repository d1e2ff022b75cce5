"""The packages' public names load on first use, from one helper."""

from __future__ import annotations

import subprocess
import sys

import pytest


def _run(code: str) -> str:
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    return out.stdout.strip()


def test_a_name_loads_its_module_only_when_used() -> None:
    code = ("import sys, robotarena.robots as r, robotarena.world as w\n"
            "print('pymunk' in sys.modules)\n"
            "r.RobotSpec\nprint('pymunk' in sys.modules)\n"
            "w.Arena\nprint('pymunk' in sys.modules, 'Arena' in vars(w))")
    assert _run(code).split("\n") == ["False", "False", "True True"]


@pytest.mark.parametrize("package", ["robotarena.robots", "robotarena.world",
                                     "robotarena.scenarios"])
def test_an_unknown_name_is_an_attribute_error(package: str) -> None:
    import importlib

    module = importlib.import_module(package)
    with pytest.raises(AttributeError, match=f"module '{package}' has no attribute 'nope'"):
        module.nope  # noqa: B018
    for name in module.__all__:
        assert getattr(module, name) is getattr(module, name)
