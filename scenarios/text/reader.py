"""Reading scenario YAML: plain data only, strict about keys, bounded, with exact error places.

:func:`parse_yaml` builds plain data (dicts, lists, str, int, float, bool, None and the
safe loader's dates and bytes) straight from the parser's events, using libyaml's parser
when PyYAML has it (several times faster than the pure-Python one) and the pure-Python
parser otherwise; both give the same data and the same error positions. Compared with
``yaml.safe_load`` it

- rejects a key repeated in one mapping (safe_load keeps the last silently),
- reads ``1e-3`` as a float, as YAML 1.2 does (YAML 1.1 makes it a string),
- accepts merge keys (``<<: *defaults``; keys written in the mapping win),
- bounds the work: at most :data:`~robotarena.scenarios.limits.MAX_YAML_DEPTH` levels of
  nesting and :data:`~robotarena.scenarios.limits.MAX_YAML_NODES` values with every use of
  an alias counted in full (so "billion laughs" stops at once), no recursive aliases,
- raises :class:`YamlError`, which knows the 1-based line and column of the problem and
  can show the offending line with a caret under that column.
"""

from __future__ import annotations

import re
from typing import Any

import yaml

from robotarena.scenarios.limits import MAX_YAML_DEPTH, MAX_YAML_NODES
from robotarena.scenarios.text.events import YamlError, build_document, place

__all__ = ["YamlError", "parse_yaml"]

# Any: CSafeLoader exists only where PyYAML was built with libyaml
_CParser: Any = getattr(yaml, "CSafeLoader", None)

_FLOAT_12 = re.compile(r"^[-+]?(?:[0-9][0-9_]*)(?:\.[0-9_]*)?[eE][-+]?[0-9]+$")
"""Floats YAML 1.1 misses and YAML 1.2 has: an exponent without a dot or its sign (1e-3)."""


class _PureLoader(yaml.SafeLoader):
    """The pure-Python parser with the safe loader's resolver and constructors."""


_PureLoader.add_implicit_resolver("tag:yaml.org,2002:float", _FLOAT_12, list("-+0123456789"))

if _CParser is not None:

    class _CLoader(_CParser):
        """libyaml's parser with the safe loader's resolver and constructors."""

    _CLoader.add_implicit_resolver("tag:yaml.org,2002:float", _FLOAT_12, list("-+0123456789"))
    _LOADER: type[Any] = _CLoader
else:  # pragma: no cover - PyYAML built without libyaml
    _LOADER = _PureLoader


def _from_pyyaml(exc: yaml.YAMLError, text: str) -> YamlError:
    """PyYAML's scanner/parser error as a YamlError at the problem's place."""
    if isinstance(exc, yaml.reader.ReaderError):
        index = _char_index(text, exc)
        line = text.count("\n", 0, index) + 1
        column = index - (text.rfind("\n", 0, index) + 1) + 1
        char = f"#x{exc.character:04x}" if isinstance(exc.character, int) else repr(exc.character)
        return YamlError(f"character {char} is not allowed in YAML ({exc.reason})", line, column)
    if isinstance(exc, yaml.MarkedYAMLError):
        problem = exc.problem or "not valid YAML"
        if "maximum nesting depth" in problem:
            problem = (f"lists and mappings are nested too deep; allowed: at most "
                       f"{MAX_YAML_DEPTH} levels")
        start = None
        if exc.context:
            where = ""
            if exc.context_mark is not None and (
                exc.problem_mark is None or exc.context_mark.line != exc.problem_mark.line
                or exc.context_mark.column != exc.problem_mark.column
            ):
                at_line, at_column = exc.context_mark.line + 1, exc.context_mark.column + 1
                where = f" that starts at line {at_line}, column {at_column}"
                what = exc.context.removeprefix("while scanning ").removeprefix(
                    "while parsing ")
                start = (at_line, at_column, what)
            problem = f"{problem} ({exc.context}{where})"
        return YamlError(problem, *place(exc.problem_mark or exc.context_mark), start=start)
    return YamlError(" ".join(str(exc).split()))


def _char_index(text: str, exc: yaml.reader.ReaderError) -> int:
    # libyaml counts bytes of the UTF-8 text, the pure reader characters
    if _LOADER is _PureLoader:
        return min(int(exc.position), len(text))
    data = text.encode("utf-8")[: int(exc.position)]
    return len(data.decode("utf-8", errors="ignore"))


def parse_yaml(text: str, *, max_depth: int = MAX_YAML_DEPTH,
               max_nodes: int = MAX_YAML_NODES) -> Any:
    """The one YAML document in ``text`` as plain data (None for an empty document).

    Raises :class:`YamlError` (a ``yaml.YAMLError``) naming the line and column.
    """
    if len(text) > _PRECOUNT_CHARS and _LOADER is not _PureLoader:
        _precount(text, max_nodes)
    loader = None
    try:
        loader = _LOADER(text)  # the pure reader checks every character here
        return build_document(loader, max_depth, max_nodes)
    except YamlError:
        raise
    except yaml.YAMLError as exc:
        raise _from_pyyaml(exc, text) from None
    finally:
        if loader is not None:
            loader.dispose()


_PRECOUNT_CHARS = 8 * 2**20
"""Texts longer than this whose separators allow more values than the limit have their
events counted by libyaml alone first (no Python objects), so a huge file of tiny values
is rejected before millions of them are built."""


def _precount(text: str, max_nodes: int) -> None:
    # every value but the first follows one of these characters (or a line break)
    if sum(text.count(c) for c in ",:-\n[{?*") < max_nodes:
        return
    loader = _LOADER(text)
    try:
        events = loader.raw_parse()
    except yaml.YAMLError:
        return  # the real parse reports it, with its place
    finally:
        loader.dispose()
    if (events - 4) // 2 > max_nodes:  # each value is one event, or two for a list/mapping
        raise YamlError(f"the document holds more than {max_nodes:,} values; allowed: at "
                        f"most {max_nodes:,}")
