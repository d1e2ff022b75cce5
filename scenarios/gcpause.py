"""Python's cyclic garbage collector paused while a big scenario is built.

Reading, validating and building a 10,000-robot scenario creates millions of long-lived
objects (the parsed data, the pydantic models, the engine bodies); each time the young
objects outnumber a quarter of the old ones the collector walks every object alive, so it
spent about as long as the work itself (measured: building the 10,000-robot ``swarm``'s
world took 1.9 s with the collector on, 1.0 s with it paused). Reference counting still
frees everything that is not part of a cycle while the collector is paused, and the
collector runs as usual once the outermost :func:`gc_paused` block ends.
"""

from __future__ import annotations

import atexit
import functools
import gc
from collections.abc import Iterator
from contextlib import contextmanager


@contextmanager
def gc_paused() -> Iterator[None]:
    """The cyclic garbage collector off inside the block (nested blocks: until the
    outermost ends); it is left as it was, also when the block raises."""
    if not gc.isenabled():
        yield
        return
    gc.disable()
    try:
        yield
    finally:
        gc.enable()


@contextmanager
def gc_frozen() -> Iterator[None]:
    """Every object alive at entry left out of the collector's walks inside the block.

    For a run's loop after its set-up (``gc.freeze``): the objects built while the
    collector was paused would otherwise all be walked by the first collections of the
    loop (0.1-0.3 s at 10,000 robots). They rejoin the collected generations when the
    block ends (``gc.unfreeze``), unless something else had frozen objects before (then
    nothing is done).
    """
    if gc.get_freeze_count():
        yield
        return
    gc.freeze()
    try:
        yield
    finally:
        gc.unfreeze()


@functools.cache  # registered once, however often it is called
def freeze_at_exit() -> None:
    """Freeze every object still alive when the interpreter exits (registered once).

    Python tears its modules down at exit with the collector on: each wave of freed
    objects sets off collections that walk everything still alive (numpy, scipy,
    matplotlib, pydantic's models), about 0.2 s after a ``compare`` and most of a
    ``robotarena list``'s exit. Frozen, they are left to reference counting, which frees
    everything not in a cycle as before; only cyclic garbage left at exit is not walked.
    Every file a command writes is closed before the command returns, so nothing written
    depends on it.
    """
    atexit.register(gc.freeze)
