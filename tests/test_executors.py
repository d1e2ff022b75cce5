"""Connecting a sweep to a Dask scheduler: address forms and a failed start left clean."""

from __future__ import annotations

import subprocess
from pathlib import Path

import pytest
from fault_support import ROBOTARENA

from robotarena.scenarios.errors import UserError
from robotarena.scenarios.sweep.executors import check_scheduler_address, connect_scheduler


@pytest.mark.parametrize(("address", "problem"), [
    ("foo", "no port number"),
    ("http://127.0.0.1:1", "unknown scheme 'http://'"),
    ("tcp://h:99999", "port 99999 is outside 1-65535"),
    ("tcp://[::1]", "no port number"),
    ("tcp://a b:1", "not HOST:PORT"),
])
def test_a_malformed_address_is_named_before_anything_connects(address: str,
                                                               problem: str) -> None:
    with pytest.raises(UserError) as err:
        connect_scheduler(address, 2.0)
    message = str(err.value)
    assert repr(address) in message and problem in message
    assert "tcp://HOST:PORT" in message and "within" not in message


@pytest.mark.parametrize("address", ["tcp://10.0.0.5:8786", "sched:8786", "tls://[::1]:8786",
                                     "inproc://10.0.0.5/123/1"])
def test_the_forms_dask_connects_to_pass(address: str) -> None:
    check_scheduler_address(address)


def test_a_client_that_failed_to_start_leaves_no_traceback_behind(tmp_path: Path) -> None:
    """tls without certificates fails inside Client(); at exit its __del__ must stay quiet.

    It only speaks at interpreter shutdown (the error's context keeps it alive until
    then), so this runs the command as a process.
    """
    pytest.importorskip("distributed")
    done = subprocess.run([*ROBOTARENA, "sweep", "crossing", "--grid", "defaults.mass=1",
                           "--scheduler", "tls://127.0.0.1:1", "--scheduler-timeout", "1",
                           "--out", "d"], cwd=tmp_path, capture_output=True, text=True,
                          timeout=60)
    assert done.returncode == 2
    assert done.stderr.startswith("error: cannot reach the Dask scheduler at tls://")
    assert "Traceback" not in done.stderr and "Exception ignored" not in done.stderr
    assert not (tmp_path / "d").exists()
