"""gc_paused and gc_frozen: the cyclic collector off or frozen inside a block, restored after."""

from __future__ import annotations

import gc

import pytest

from robotarena.scenarios.gcpause import gc_frozen, gc_paused


def test_paused_inside_restored_after_even_when_nested_or_raising() -> None:
    assert gc.isenabled()
    with gc_paused():
        assert not gc.isenabled()
        with gc_paused():
            assert not gc.isenabled()
        assert not gc.isenabled()  # the inner block leaves the outer one paused
    assert gc.isenabled()
    with pytest.raises(KeyError), gc_paused():
        raise KeyError("x")
    assert gc.isenabled()


def test_a_collector_that_was_off_stays_off() -> None:
    gc.disable()
    try:
        with gc_paused():
            pass
        assert not gc.isenabled()
    finally:
        gc.enable()


@gc_paused()
def _decorated() -> bool:
    return gc.isenabled()


def test_as_a_decorator() -> None:
    assert _decorated() is False and _decorated() is False
    assert gc.isenabled()


def test_frozen_inside_thawed_after_unless_frozen_before() -> None:
    assert gc.get_freeze_count() == 0
    kept = [object() for _ in range(10)]  # noqa: F841 - alive at entry
    with gc_frozen():
        assert gc.get_freeze_count() > 0
    assert gc.get_freeze_count() == 0
    gc.freeze()
    try:
        before = gc.get_freeze_count()
        with gc_frozen():
            pass
        assert gc.get_freeze_count() == before  # someone else's freeze is left alone
    finally:
        gc.unfreeze()


def test_the_command_line_exits_with_its_objects_frozen() -> None:
    """robotarena's entry point registers gc.freeze for the interpreter's exit (once, however
    often main runs): a handler registered before it, so run after it, sees every object
    frozen."""
    import subprocess
    import sys

    code = (
        "import atexit, gc, sys\n"
        "atexit.register(lambda: print('frozen', gc.get_freeze_count() > 10_000))\n"
        "from robotarena.scenarios.cli.main import main\n"
        "import robotarena.scenarios.gcpause as g\n"
        "calls = []\n"
        "real = atexit.register\n"
        "atexit.register = lambda f, *a: (calls.append(f), real(f, *a))[1]\n"
        "for _ in range(2):\n"
        "    sys.argv = ['robotarena', 'list']\n"
        "    try:\n"
        "        main()\n"
        "    except SystemExit:\n"
        "        pass\n"
        "print('registered', calls.count(gc.freeze))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout
    assert out.splitlines()[-2:] == ["registered 1", "frozen True"]
