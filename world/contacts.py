"""Contact pairs from the engine's arbiters, and which pairs begin and end from step to step.

The engine reports its cached arbiters as (body id, body id) pairs in the iteration order of
its arbiter hash set. That order is stable: from one step to the next a few arbiters are
inserted or removed and the rest keep their relative order. :class:`ContactTracker` lines
the new list up with the previous one (a few vectorised comparisons, a Python loop per
edit), maps only the arbiters that did not line up to robot / partner codes, and checks
those against the previous set of pairs. When the lists do not line up (many edits, a
rehash) it maps and sorts every arbiter instead. Both ways give the same answer.

A pair is ``(a, b)``: ``a`` the robot index, ``b`` a robot index or a negative partner code
(walls -1, obstacle i ``-2 - i``); its key ``a * KEY_STRIDE + (b + KEY_OFFSET)`` sorts and
identifies it. Several arbiters with one key (a robot touching two wall segments) are one
pair whose impulse is their summed impulse.
"""

from __future__ import annotations

from bisect import bisect_left
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from robotarena.control._arrays import FloatArray, IntArray

IdArray = NDArray[np.uint64]

MAX_EDITS = 24
"""Mismatches followed before giving up the line-up and mapping every arbiter (at least;
with C arbiters up to C // EDITS_PER_MISMATCH: following a mismatch costs a few us of
Python, a full remap about 0.3 us per arbiter)."""
EDITS_PER_MISMATCH = 40
RESYNC_WINDOW = 6
"""How far (in arbiters) a mismatch is searched for the point where the lists agree again."""


KEY_STRIDE = 1 << 32
KEY_OFFSET = 1 << 31
"""Pair keys hold partner codes in [-2**31, 2**31): any number of robots and obstacles."""


def pair_key(a: IntArray, b: IntArray) -> IntArray:
    """The sortable integer of contact pairs (robot index ``a``, partner code ``b``)."""
    return a * KEY_STRIDE + (b + KEY_OFFSET)


@dataclass(frozen=True)
class ContactEvents:
    """Pairs that began touching (with their impulse, N s) and that ended, sorted by key."""

    begin_a: IntArray
    begin_b: IntArray
    begin_impulse: FloatArray
    end_a: IntArray
    end_b: IntArray

    @property
    def empty(self) -> bool:
        """True when nothing began or ended."""
        return self.begin_a.size == 0 and self.end_a.size == 0


def _ints(values: object = ()) -> IntArray:
    return np.asarray(values, dtype=np.int64).reshape(-1)


NO_EVENTS = ContactEvents(_ints(), _ints(), np.zeros(0), _ints(), _ints())


@dataclass(frozen=True)
class PairTable:
    """Per arbiter, in engine order: robot index ``a``, partner ``b``, ``key``."""

    a: IntArray
    b: IntArray
    key: IntArray


def group_pairs(table: PairTable, impulses: FloatArray
                ) -> tuple[IntArray, IntArray, IntArray, FloatArray]:
    """Unique pairs sorted by key: ``(a, b, key, impulse)``, impulse = |sum of the impulse
    vectors (C, 2) of the pair's arbiters|."""
    return _group_counted(table, impulses)[:4]


def _group_counted(table: PairTable, impulses: FloatArray
                   ) -> tuple[IntArray, IntArray, IntArray, FloatArray, IntArray]:
    """:func:`group_pairs` and the number of arbiters of each pair."""
    order = np.argsort(table.key, kind="stable")
    key = table.key[order]
    imp = impulses[order]
    a, b = table.a[order], table.b[order]
    if key.size > 1 and (key[1:] == key[:-1]).any():
        starts = np.flatnonzero(np.concatenate(([True], key[1:] != key[:-1])))
        key, a, b = key[starts], a[starts], b[starts]
        imp = np.add.reduceat(imp, starts, axis=0)
        counts = np.diff(starts, append=order.size)
    else:
        counts = np.ones(key.size, dtype=np.int64)
    return a, b, key, np.hypot(imp[:, 0], imp[:, 1]), counts


class ContactTracker:
    """Maps arbiter id pairs to contact pairs and reports what changed since the last update.

    Args:
        id_sorted: the body ids of robots and static partners, sorted (uint64).
        code_sorted: the code of each of those bodies (robot index or negative partner code).
    """

    def __init__(self, id_sorted: IdArray, code_sorted: IntArray) -> None:
        self._id_sorted = id_sorted
        self._code_sorted = code_sorted
        self._id_list: list[int] = id_sorted.tolist()
        self._code_list: list[int] = code_sorted.tolist()
        self._raw = b""
        self._ids: IdArray = np.zeros((0, 2), dtype=np.uint64)
        self._abk = np.zeros((0, 3), dtype=np.int64)  # per arbiter: a, b, key
        # arbiters per tracked key (> 0): a dict (edits) or sorted arrays (remaps), one kept
        self._count: dict[int, int] | None = {}
        self._keys: IntArray | None = None
        self._counts: IntArray | None = None

    @property
    def table(self) -> PairTable:
        """The pairs of the arbiters of the last update, in engine order."""
        abk = self._abk
        return PairTable(abk[:, 0], abk[:, 1], abk[:, 2])

    # -- mapping ------------------------------------------------------------------------
    def map_ids(self, ids: IdArray) -> PairTable:
        """Robot index, partner code and key of every arbiter (C, 2) of body ids."""
        pos = np.searchsorted(self._id_sorted, ids.reshape(-1))
        codes = self._code_sorted.take(pos, mode="clip").reshape(-1, 2)
        first = np.maximum(codes[:, 0], codes[:, 1])
        second = np.minimum(codes[:, 0], codes[:, 1])
        return PairTable(first, second, pair_key(first, second))

    def _map_few(self, ids: list[list[int]]) -> list[tuple[int, int, int]]:
        """:meth:`map_ids` for a handful of arbiters, in plain Python."""
        out = []
        for id_a, id_b in ids:
            code_a = self._code_list[min(bisect_left(self._id_list, id_a),
                                         len(self._id_list) - 1)]
            code_b = self._code_list[min(bisect_left(self._id_list, id_b),
                                         len(self._id_list) - 1)]
            a, b = max(code_a, code_b), min(code_a, code_b)
            out.append((a, b, a * KEY_STRIDE + (b + KEY_OFFSET)))
        return out

    def table_for(self, raw: bytes) -> PairTable:
        """The pair table of ``raw`` arbiter ids (the tracked one when it is current)."""
        if raw is self._raw or raw == self._raw:
            return self.table
        return self.map_ids(np.frombuffer(raw, dtype=np.uintp).reshape(-1, 2))

    # -- updating -------------------------------------------------------------------------
    def update(self, raw: bytes, raw_impulses: bytes) -> ContactEvents:
        """Take the arbiters of the latest step; return the pairs that began and ended."""
        if raw == self._raw:
            self._raw = raw
            return NO_EVENTS
        ids = np.frombuffer(raw, dtype=np.uintp).reshape(-1, 2)
        impulses = np.frombuffer(raw_impulses, dtype=np.float64).reshape(-1, 2)
        lined_up = _line_up(ids, self._ids)
        if lined_up is None:
            events = self._remap(ids, impulses)
        else:
            events = self._edit(ids, impulses, *lined_up)
        self._raw, self._ids = raw, ids
        return events

    def _remap(self, ids: IdArray, impulses: FloatArray) -> ContactEvents:
        table = self.map_ids(ids)
        a, b, keys, impulse, counts = _group_counted(table, impulses)
        old = self._sorted_keys()
        began = np.flatnonzero(~_member(keys, old))
        ended = old[~_member(old, keys)]
        self._abk = np.column_stack([table.a, table.b, table.key])
        self._keys, self._counts, self._count = keys, counts, None
        if began.size == 0 and ended.size == 0:
            return NO_EVENTS
        return ContactEvents(a[began], b[began], impulse[began],
                             ended // KEY_STRIDE, ended % KEY_STRIDE - KEY_OFFSET)

    def _sorted_keys(self) -> IntArray:
        """The keys of the tracked pairs, sorted (from the counts when an edit changed them)."""
        if self._keys is None:
            self._keys = np.array(sorted(self._count_dict()), dtype=np.int64)
        return self._keys

    def _count_dict(self) -> dict[int, int]:
        """Arbiters per tracked key, as a dict for edits (built from the arrays after a remap:
        only a remap drops the dict, and it sets both arrays)."""
        if self._count is None:
            assert self._keys is not None and self._counts is not None
            self._count = dict(zip(self._keys.tolist(), self._counts.tolist(), strict=True))
        return self._count

    def _edit(self, ids: IdArray, impulses: FloatArray, runs: list[tuple[int, int, int]],
              added: list[int], removed: list[int]) -> ContactEvents:
        old = self._abk
        abk = np.empty((ids.shape[0], 3), dtype=np.int64)
        for i, j, length in runs:  # arbiters that lined up keep their pair
            abk[i:i + length] = old[j:j + length]
        count = self._count_dict()
        self._keys = self._counts = None  # the sorted arrays go stale; rebuilt when needed
        touched: dict[int, int] = {}  # key -> count before this update
        for k in old[removed, 2].tolist() if removed else ():
            touched.setdefault(k, count[k])
            count[k] -= 1
        fresh: dict[int, list[int]] = {}  # key -> the added rows with it
        if added:
            mapped = self._map_few(ids[added].tolist())
            abk[added] = mapped
            for row, (_, _, k) in zip(added, mapped, strict=True):
                touched.setdefault(k, count.get(k, 0))
                count[k] = count.get(k, 0) + 1
                fresh.setdefault(k, []).append(row)
        self._abk = abk
        began, ended = [], []
        for k, before in touched.items():
            now = count[k]
            if now == 0:
                del count[k]
                if before > 0:
                    ended.append(k)
            elif before == 0:
                began.append(k)
        if not began and not ended:
            return NO_EVENTS
        began.sort()
        ended.sort()
        begin_impulse = np.zeros(len(began))
        if began:  # a pair that began has only new arbiters; sum them in engine order
            vec = np.array([impulses[fresh[k]].sum(axis=0) if len(fresh[k]) > 1
                            else impulses[fresh[k][0]] for k in began])
            begin_impulse = np.hypot(vec[:, 0], vec[:, 1])
        begin_a, begin_b = _decode(began)
        end_a, end_b = _decode(ended)
        return ContactEvents(begin_a, begin_b, begin_impulse, end_a, end_b)


def _member(values: IntArray, sorted_set: IntArray) -> NDArray[np.bool_]:
    """Which of ``values`` are in the sorted array ``sorted_set``."""
    if sorted_set.size == 0:
        return np.zeros(values.shape, dtype=bool)
    pos = np.searchsorted(sorted_set, values).clip(max=sorted_set.size - 1)
    return sorted_set[pos] == values


def _decode(keys: list[int]) -> tuple[IntArray, IntArray]:
    """``(a, b)`` of pair keys (inverse of :func:`pair_key`)."""
    pairs = [divmod(k, KEY_STRIDE) for k in keys]
    return _ints([a for a, _ in pairs]), _ints([rest - KEY_OFFSET for _, rest in pairs])


def _line_up(new: IdArray, old: IdArray
             ) -> tuple[list[tuple[int, int, int]], list[int], list[int]] | None:
    """Match ``new`` arbiters (C, 2) to ``old`` ones in order.

    Returns ``(runs, added, removed)``: runs ``(i, j, length)`` with
    ``new[i:i+length] == old[j:j+length]``, the rows of ``new`` and of ``old`` left over;
    None when more than ``max(MAX_EDITS, C // EDITS_PER_MISMATCH)`` mismatches (or a
    mismatch that does not resolve within RESYNC_WINDOW) make a full remap the better way.
    """
    n_new, n_old = new.shape[0], old.shape[0]
    max_edits = max(MAX_EDITS, n_new // EDITS_PER_MISMATCH)
    flat_new, flat_old = new.reshape(-1), old.reshape(-1)
    runs: list[tuple[int, int, int]] = []
    added: list[int] = []
    removed: list[int] = []
    i = j = 0
    for _ in range(max_edits + 1):
        length = min(n_new - i, n_old - j)
        if length:
            differ = flat_new[2 * i:2 * (i + length)] != flat_old[2 * j:2 * (j + length)]
            first = int(differ.argmax())
            same = first // 2 if differ[first] else length
            if same:
                runs.append((i, j, same))
                i, j = i + same, j + same
        if i >= n_new or j >= n_old:
            added.extend(range(i, n_new))
            removed.extend(range(j, n_old))
            if len(added) + len(removed) > 4 * max_edits:
                return None
            return runs, added, removed
        skip = _resync(flat_new, flat_old, i, j)
        if skip is None:
            return None
        added.extend(range(i, i + skip[0]))
        removed.extend(range(j, j + skip[1]))
        i, j = i + skip[0], j + skip[1]
    return None


def _resync(flat_new: IdArray, flat_old: IdArray, i: int, j: int) -> tuple[int, int] | None:
    """Smallest ``(di, dj)``, ``di + dj >= 1``, with ``new[i+di] == old[j+dj]``, or None."""
    window = RESYNC_WINDOW + 1
    ahead_new = flat_new[2 * i:2 * (i + window)].tolist()
    ahead_old = flat_old[2 * j:2 * (j + window)].tolist()
    n_new, n_old = len(ahead_new) // 2, len(ahead_old) // 2
    for total in range(1, 2 * RESYNC_WINDOW + 1):
        for di in range(max(0, total - n_old + 1), min(total, n_new - 1) + 1):
            dj = total - di
            if (ahead_new[2 * di] == ahead_old[2 * dj]
                    and ahead_new[2 * di + 1] == ahead_old[2 * dj + 1]):
                return di, dj
    # a list ends within the window: what is left of it is added or removed
    if n_new < window or n_old < window:
        return n_new, n_old
    return None
