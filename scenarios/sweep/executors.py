"""Where sweep runs execute: local worker processes or a Dask distributed cluster.

Both executors take the same :class:`~robotarena.scenarios.sweep.worker.RunTask` list and
report each :class:`~robotarena.scenarios.sweep.worker.RunOutcome` through a callback
as soon as it arrives. Both return True when Ctrl-C stopped them early; every run that
finished before that has been reported.
"""

from __future__ import annotations

import contextlib
import multiprocessing
import os
import re
import secrets
import signal
import sys
import time
from collections.abc import Callable, Sequence
from concurrent.futures import Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from typing import TYPE_CHECKING, Any

from robotarena.scenarios.compare.pool import submit_and_wait
from robotarena.scenarios.errors import UserError
from robotarena.scenarios.run.progress import draw_progress
from robotarena.scenarios.sweep.worker import (
    RunOutcome,
    RunTask,
    execute_local_run,
    execute_run,
    init_local_worker,
)

if TYPE_CHECKING:  # the cluster extra (absent: the Client is Any to mypy)
    from distributed import Client

OnOutcome = Callable[[RunOutcome], None]

INSTALL_HINT = "pip install 'robotarena[cluster]'"

STOP_WAIT = 4.0
"""Seconds an interrupted sweep waits for its running runs to write their directories."""


class SweepProgress:
    """One status line on stderr: runs done of total, failed, estimated time left.

    Drawn only when ``enabled`` and stderr is a terminal. ``skipped`` runs (already
    finished) count as done but not towards the rate used for the estimate.
    """

    def __init__(self, total: int, skipped: int, enabled: bool) -> None:
        self.total = total
        self.done = skipped
        self.skipped = skipped
        self.failed = 0
        self.enabled = enabled and sys.stderr.isatty()
        self.start = time.perf_counter()
        self.draw()

    def add(self, outcome: RunOutcome) -> None:
        """Count one finished run and redraw."""
        self.done += 1
        if outcome.status in ("failed", "diverged"):
            self.failed += 1
        self.draw()

    def eta(self) -> str:
        """Estimated time left as ``h:mm:ss``, from the rate of the runs done so far."""
        ran = self.done - self.skipped
        if ran <= 0:
            return "--:--"
        left = (time.perf_counter() - self.start) / ran * (self.total - self.done)
        minutes, seconds = divmod(int(left + 0.5), 60)
        hours, minutes = divmod(minutes, 60)
        return f"{hours}:{minutes:02d}:{seconds:02d}"

    def draw(self, end: bool = False) -> None:
        """Redraw the line (and end it with a newline when ``end``)."""
        if not self.enabled:
            return
        frac = self.done / self.total if self.total else 1.0
        draw_progress(frac, f"{self.done}/{self.total} runs  failed/diverged {self.failed}  "
                      f"ETA {self.eta()} ", end=end)


def _failed(task: RunTask, exc: BaseException, where: str) -> RunOutcome:
    return RunOutcome(task.run_id, "failed", f"{where}: {type(exc).__name__}: {exc}")


def _outcome(fut: Future[RunOutcome], task: RunTask) -> RunOutcome:
    exc = fut.exception()
    if exc is None:
        return fut.result()
    if isinstance(exc, BrokenProcessPool):
        return RunOutcome(task.run_id, "failed", "worker process died while running (a crash "
                          "or out of memory, in this run or one running beside it); a re-run "
                          "of the sweep retries it")
    return _failed(task, exc, "worker")


def _signal_children(pids: Sequence[int], sig: int) -> None:
    for pid in pids:
        with contextlib.suppress(OSError):  # already gone
            os.kill(pid, sig)


def run_local(tasks: Sequence[RunTask], workers: int, on_outcome: OnOutcome) -> bool:
    """Run ``tasks`` on ``workers`` local processes, at most ``workers`` in flight.

    Keeping no queue beyond the busy workers means Ctrl-C leaves nothing half-started:
    the running runs end as ``interrupted`` (their directories written) and the rest
    never start. A worker that dies fails the runs in flight; a fresh pool goes on.
    """
    if workers < 1:
        raise UserError(f"--workers must be >= 1, got {workers}")
    before = {p.pid for p in multiprocessing.active_children()}
    queue = list(reversed(tasks))
    running: dict[Future[RunOutcome], RunTask] = {}
    pool = ProcessPoolExecutor(max_workers=workers, initializer=init_local_worker)
    hard_stop = False

    def children() -> list[int]:
        return [p.pid for p in multiprocessing.active_children()
                if p.pid is not None and p.pid not in before]

    try:
        while queue or running:
            done = submit_and_wait(pool, execute_local_run, queue, running, workers)
            broken = any(isinstance(f.exception(), BrokenProcessPool) for f in done)
            if broken:
                done, _ = wait(running)  # every future in flight fails with the pool
            for fut in done:
                on_outcome(_outcome(fut, running.pop(fut)))
            if broken:
                pool.shutdown(wait=True, cancel_futures=True)
                pool = ProcessPoolExecutor(max_workers=workers, initializer=init_local_worker)
        return False
    except KeyboardInterrupt:
        # A terminal's Ctrl-C reached the workers too; a signal sent to this process
        # alone did not, so pass one on (SIGTERM: it also ends a worker still starting,
        # which ignores SIGINT). Running runs stop and write their directories; a worker
        # still busy after STOP_WAIT s, or a second Ctrl-C, is killed. Runs that did not
        # finish are not reported: a re-run of the sweep does them.
        _signal_children(children(), signal.SIGTERM)
        try:
            finished, _ = wait(running, timeout=STOP_WAIT)
            for fut in finished:
                task = running.pop(fut)
                if not isinstance(fut.exception(), BrokenProcessPool | KeyboardInterrupt):
                    on_outcome(_outcome(fut, task))
        except KeyboardInterrupt:
            pass
        if running:
            hard_stop = True
            _signal_children(children(), signal.SIGKILL)
        return True
    finally:
        pool.shutdown(wait=not hard_stop, cancel_futures=True)
        if hard_stop:
            for child in multiprocessing.active_children():  # reap the killed workers
                if child.pid in children():
                    child.join(timeout=STOP_WAIT)


SCHEDULER_FORMS = ("tcp://HOST:PORT (or plain HOST:PORT); tls://, ws://, wss:// and ucx:// "
                   "take HOST:PORT too; inproc:// only names a cluster in this process")
"""What ``--scheduler`` accepts, as the error messages say it."""

_HOST_PORT = re.compile(r"^(?:\[[0-9A-Fa-f:.]+\]|[A-Za-z0-9_.-]+):(\d{1,5})$")
_SCHEMES = ("tcp", "tls", "ws", "wss", "ucx")


def check_scheduler_address(address: str) -> None:
    """Raise UserError unless ``address`` has a form Dask can connect to.

    Checked before any ``Client`` is made, so a typo is named as such rather than
    reported as a scheduler that did not answer in time.
    """
    scheme, sep, rest = address.partition("://")
    if not sep:
        scheme, rest = "tcp", address
    if scheme == "inproc" and rest:
        return
    problem = None
    if scheme not in _SCHEMES:
        problem = f"unknown scheme '{scheme}://'"
    elif (match := _HOST_PORT.match(rest)) is None:
        problem = ("no port number" if ":" not in rest.lstrip("[").split("]")[-1]
                   else "not HOST:PORT after the scheme")
    elif not 0 < int(match.group(1)) < 65536:
        problem = f"port {int(match.group(1))} is outside 1-65535"
    if problem is not None:
        raise UserError(f"--scheduler {address!r} is not a scheduler address ({problem}); "
                        f"expected {SCHEDULER_FORMS}")


MAX_SCHEDULER_TIMEOUT = 3600.0
"""Longest ``--scheduler-timeout``, s (an hour: Dask's own timers take no more)."""


def connect_scheduler(address: str, timeout: float) -> Any:
    """A ``distributed.Client`` connected to ``address``; UserError if that fails in time.

    ``timeout`` is in seconds. A Client whose start failed is shut down here: left to
    the garbage collector it tries to close a connection that never opened and prints
    a traceback after the error message.
    """
    check_scheduler_address(address)
    if not 0 < timeout <= MAX_SCHEDULER_TIMEOUT:  # inf and NaN too
        raise UserError(f"--scheduler-timeout must be a number of seconds in (0, "
                        f"{MAX_SCHEDULER_TIMEOUT:g}], got {timeout!r}")
    try:
        from distributed import Client
    except ImportError:
        raise UserError(f"--scheduler needs Dask's 'distributed' package, which is not "
                        f"installed; install it with: {INSTALL_HINT}") from None
    try:
        return Client(address, timeout=timeout, set_as_default=False)
    except Exception as exc:
        _discard_half_made(exc, Client)
        detail = " ".join(str(exc).split()) or type(exc).__name__
        raise UserError(f"cannot reach the Dask scheduler at {address} within {timeout:g} s "
                        f"({detail}); check that `dask scheduler` is running there and "
                        f"that this machine can reach it") from None


def _discard_half_made(exc: BaseException, client_type: type[Client]) -> None:
    """Stop the event loop of the Client whose constructor raised ``exc`` and mark it closed.

    The constructor's frames in the traceback are the only reference to it. Marked
    closed, its ``__del__`` has nothing to do; its loop thread is stopped here.
    """
    tb = exc.__traceback__
    while tb is not None:
        # Any: a frame local, of any type until the isinstance below
        client: Any = tb.tb_frame.f_locals.get("self")
        tb = tb.tb_next
        # a constructor that failed early has no status yet
        if isinstance(client, client_type) and getattr(client, "status", None) != "closed":
            with contextlib.suppress(Exception):
                client._loop_runner.stop()
            client.status = "closed"


def worker_count(client: Client) -> int:
    """How many workers the cluster has right now."""
    try:
        return len(client.scheduler_info().get("workers", {}))
    except Exception:
        return 0


def run_dask(client: Client, tasks: Sequence[RunTask], on_outcome: OnOutcome) -> bool:
    """Submit every task to the Dask cluster of ``client`` and report them as they finish.

    On Ctrl-C the runs not yet finished are cancelled; a run already executing on a
    worker may still complete its directory, which the next (resumed) sweep picks up.
    """
    from distributed import as_completed

    token = secrets.token_hex(4)
    futures = {
        client.submit(execute_run, task, key=f"robotarena-run-{task.run_id}-{token}",
                      pure=False, retries=0): task
        for task in tasks
    }
    try:
        for fut in as_completed(list(futures), loop=client.loop):
            task = futures[fut]
            try:
                outcome = fut.result()
            except Exception as exc:
                outcome = _failed(task, exc, "dask")
            on_outcome(outcome)
            fut.release()
        return False
    except KeyboardInterrupt:
        client.cancel([f for f in futures if not f.done()])
        return True
