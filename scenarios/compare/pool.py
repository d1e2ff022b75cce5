"""Independent tasks on local worker processes, Ctrl-C handled: ``compare`` runs its dt
values through :func:`run_tasks`.

At most one task per worker is in flight (no queue beyond the busy workers). Idle workers
ignore SIGINT (a terminal's Ctrl-C reaches the whole process group); on Ctrl-C the parent
kills the workers and reports the interruption, so nothing of an unfinished study is
kept, as when the loop ran in one process. Where the platform has it (Linux), workers are
forked: they start with the parent's modules already imported, instead of spending
0.5-1 s importing robotarena each.

(``sweep`` has its own pool, whose Ctrl-C lets running runs write their directories.)
"""

from __future__ import annotations

import contextlib
import multiprocessing
import os
import signal
import sys
from collections.abc import Callable, Sequence
from concurrent.futures import FIRST_COMPLETED, Executor, Future, ProcessPoolExecutor, wait
from multiprocessing.context import BaseContext
from typing import TypeVar

T = TypeVar("T")
R = TypeVar("R")


def available_cores() -> int:
    """Cores this process may use (its CPU affinity, e.g. a Slurm allocation), at least 1."""
    if hasattr(os, "sched_getaffinity"):
        return max(1, len(os.sched_getaffinity(0)))
    return os.cpu_count() or 1


def ignore_sigint() -> None:
    """Process-pool initializer: an idle worker ignores Ctrl-C (the parent handles it)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def worker_context() -> BaseContext:
    """``fork`` where the platform offers it and it is safe to use (not macOS), else the
    platform's default start method."""
    if sys.platform != "darwin" and "fork" in multiprocessing.get_all_start_methods():
        return multiprocessing.get_context("fork")
    return multiprocessing.get_context()



def _fill(pool: Executor, fn: Callable[[T], R], queue: list[T],
          running: dict[Future[R], T], workers: int) -> None:
    """Start tasks from the end of ``queue`` until ``workers`` are in ``running``."""
    while queue and len(running) < workers:
        task = queue[-1]
        running[pool.submit(fn, task)] = task  # a broken pool raises here, task kept
        queue.pop()


def submit_and_wait(pool: Executor, fn: Callable[[T], R], queue: list[T],
                    running: dict[Future[R], T], workers: int) -> set[Future[R]]:
    """Start tasks from the end of ``queue`` until ``workers`` are in ``running`` (future ->
    task), then wait for the first to finish; the finished futures (still in ``running``).
    Keeping no queue beyond the busy workers means an interruption leaves nothing
    half-started."""
    _fill(pool, fn, queue, running, workers)
    done, _ = wait(running, return_when=FIRST_COMPLETED)
    return done


def run_tasks(fn: Callable[[T], R], tasks: Sequence[T], workers: int,
              on_done: Callable[[T, Future[R]], None],
              while_busy: Callable[[], object] | None = None) -> bool:
    """Call ``fn(task)`` for every task on ``workers`` processes, in the order given.

    ``on_done(task, future)`` is called in this process as each task ends (the future
    holds its result or its exception; a worker that dies makes the futures in flight
    raise BrokenProcessPool), after the freed worker got its next task when every task
    that just ended succeeded, so work done there overlaps the workers'; so does
    ``while_busy()``, called once in this process when the first tasks have started
    (their workers already forked: e.g. imports that only this process needs). A pool
    broken before a task could start raises BrokenProcessPool. Returns True when Ctrl-C
    stopped the tasks early; then, and when ``on_done`` or ``while_busy`` raises, the
    workers are killed at once.
    """
    if workers < 1:
        raise ValueError(f"workers must be >= 1, got {workers}")
    before = {p.pid for p in multiprocessing.active_children()}
    queue = list(reversed(tasks))
    running: dict[Future[R], T] = {}
    pool = ProcessPoolExecutor(max_workers=workers, mp_context=worker_context(),
                               initializer=ignore_sigint)
    stopped = False
    try:
        _fill(pool, fn, queue, running, workers)
        if while_busy is not None:
            while_busy()
        while running:
            done, _ = wait(running, return_when=FIRST_COMPLETED)
            finished = [(running.pop(fut), fut) for fut in done]
            # the next tasks start before on_done's work, unless a task failed: then
            # on_done sees it first (it usually raises, and nothing more is started)
            if all(not fut.cancelled() and fut.exception() is None for _, fut in finished):
                _fill(pool, fn, queue, running, workers)
            for task, fut in finished:
                on_done(task, fut)
            _fill(pool, fn, queue, running, workers)  # nothing to do when already full
        return False
    except KeyboardInterrupt:
        stopped = True
        return True
    except BaseException:
        stopped = True
        raise
    finally:
        if stopped:
            for child in multiprocessing.active_children():
                if child.pid is not None and child.pid not in before:
                    with contextlib.suppress(OSError):  # already gone
                        os.kill(child.pid, signal.SIGKILL)
        pool.shutdown(wait=not stopped, cancel_futures=True)
