"""``json.dumps(data, indent=2)``, text for text, in a fraction of the time for big records.

With ``indent`` set, the standard library encodes in pure Python (its C encoder only writes
unindented text): 0.3-0.5 s for the ``summary.json`` of 10,000 robots. :func:`dumps_indented`
lets the C encoder write every mapping or list whose items are all scalars, with the line
break and indentation put into its item separator; that is exact because JSON text never
holds a raw line break inside a string, so the only line breaks are the separators'.
"""

from __future__ import annotations

import json

_SCALARS = (str, int, float, bool, type(None))


def dumps_indented(data: object, indent: int = 2) -> str:
    """The same text as ``json.dumps(data, indent=indent)`` (and the same TypeError for what
    JSON cannot hold) for data without reference cycles."""
    return _text(data, indent, 0)


def _text(value: object, indent: int, level: int) -> str:
    pad = "\n" + " " * (indent * (level + 1))  # before each item
    end = "\n" + " " * (indent * level)  # before the closing bracket
    if isinstance(value, dict) and all(type(key) is str for key in value):
        if not value:
            return "{}"
        if all(isinstance(v, _SCALARS) for v in value.values()):
            inner = json.dumps(value, separators=("," + pad, ": "))[1:-1]
        else:
            inner = ("," + pad).join(f"{json.dumps(key)}: {_text(v, indent, level + 1)}"
                                     for key, v in value.items())
        return "{" + pad + inner + end + "}"
    if isinstance(value, list):
        if not value:
            return "[]"
        if all(isinstance(v, _SCALARS) for v in value):
            inner = json.dumps(value, separators=("," + pad, ": "))[1:-1]
        else:
            inner = ("," + pad).join(_text(v, indent, level + 1) for v in value)
        return "[" + pad + inner + end + "]"
    # anything else (scalars, tuples, other keys): the standard encoder, indented to here
    return json.dumps(value, indent=indent).replace("\n", end)
