"""Where robot names go in a frame: greedy placement so that no two names overlap.

Pixel frame (x right, y down). Each robot offers four spots for its name, tried in order:
above right of the disc (the usual one), above left, below right, below left. Robots are
taken in scene order; a robot whose four spots all overlap a name already placed, a
blocked box (the time stamp, the scale bar) or the image's edge gets no name in that
frame. Boxes are kept in a grid of cells as large as the largest name, so each test looks
at a few neighbours: a frame of N labelled robots costs O(N).

>>> boxes = place_labels([(0, 10.0, 30.0, 5.0), (1, 12.0, 30.0, 5.0)], [(20, 10)] * 2,
...                      (100, 100))
>>> boxes  # robot 1's first spot overlaps robot 0's name, its second leaves the image
[(0, 14, 16), (1, 16, 34)]
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

Box = tuple[int, int, int, int]  # left, top, width, height in px
Anchor = tuple[int, float, float, float]  # robot index, centre x, centre y, radius (px)

__all__ = ["Box", "arrange_names", "overlaps", "place_labels"]


def overlaps(a: Box, b: Box) -> bool:
    """Whether two boxes share any pixel (touching edges do not overlap).

    >>> overlaps((0, 0, 10, 10), (9, 9, 5, 5)), overlaps((0, 0, 10, 10), (10, 0, 5, 5))
    (True, False)
    """
    return a[0] < b[0] + b[2] and b[0] < a[0] + a[2] and a[1] < b[1] + b[3] and b[1] < a[1] + a[3]


def place_labels(anchors: Sequence[Anchor], sizes: Sequence[tuple[int, int]],
                 image: tuple[int, int], blocked: Sequence[Box] = ()
                 ) -> list[tuple[int, int, int]]:
    """The (robot index, left, top) of each name that found a free spot, in anchor order.

    ``anchors`` are the labelled robots (index, centre and radius in px), ``sizes`` the
    (width, height) of each one's rendered name, ``image`` the frame's (width, height);
    no placed name overlaps another, a ``blocked`` box or the frame's edge.
    """
    if not anchors:
        return []
    cell_w = max(1, max(w for w, _ in sizes))
    cell_h = max(1, max(h for _, h in sizes))
    grid: dict[tuple[int, int], list[tuple[int, int, int, int]]] = {}
    width, height = image

    def add(left: int, top: int, right: int, bottom: int) -> None:
        edges = (left, top, right, bottom)
        for i in range(left // cell_w, (right - 1) // cell_w + 1):
            for k in range(top // cell_h, (bottom - 1) // cell_h + 1):
                grid.setdefault((i, k), []).append(edges)

    def free(left: int, top: int, right: int, bottom: int) -> bool:
        for i in range(left // cell_w, (right - 1) // cell_w + 1):
            for k in range(top // cell_h, (bottom - 1) // cell_h + 1):
                for a0, b0, a1, b1 in grid.get((i, k), ()):
                    if left < a1 and a0 < right and top < b1 and b0 < bottom:
                        return False
        return True

    for bx, by, bw, bh in blocked:
        if bw > 0 and bh > 0:
            add(bx, by, bx + bw, by + bh)
    placed: list[tuple[int, int, int]] = []
    for (j, cx, cy, r), (w, h) in zip(anchors, sizes, strict=True):
        off = 0.8 * r  # the four spots: above right, above left, below right, below left
        right_x, left_x = round(cx + off), round(cx - off - w)
        up_y, down_y = round(cy - off - h), round(cy + off)
        for left, top in ((right_x, up_y), (left_x, up_y), (right_x, down_y),
                          (left_x, down_y)):
            if (left >= 0 and top >= 0 and left + w <= width and top + h <= height
                    and free(left, top, left + w, top + h)):
                add(left, top, left + w, top + h)
                placed.append((j, left, top))
                break
    return placed


def arrange_names(labels: Sequence[Any], named: Sequence[Anchor], every: bool,
                  image: tuple[int, int], blocked: Sequence[Box] = ()
                  ) -> list[tuple[Any, tuple[int, int]]]:
    """(name surface, top-left px) of each name to draw: with ``every``, all of them above
    right of their robots, overlapping or not; else those :func:`place_labels` finds room
    for. ``labels[j]`` is robot j's rendered name (a ``pygame.Surface``), ``named`` the
    robots that have one, in drawing order."""
    if every:
        return [(labels[j], (round(x + 0.8 * r), round(y - 0.8 * r - labels[j].get_height())))
                for j, x, y, r in named]
    sizes = [labels[j].get_size() for j, *_ in named]
    return [(labels[j], (x, y)) for j, x, y in place_labels(named, sizes, image, blocked)]
