"""Plain data from a YAML parser's events, and :class:`YamlError` with its place.

:func:`build_document` reads the events of one document from a PyYAML parser (libyaml's
or the pure-Python one: both send the same events) and builds dicts, lists and scalars
directly, without the node tree ``yaml.safe_load`` composes first, in one loop (no
recursion, so nesting depth cannot exhaust the stack). It is strict where hand-written
files need it (duplicate keys, recursive aliases, tags other than the safe ones), accepts
merge keys, and stops at a nesting depth and a count of values in which every use of an
alias counts everything under its anchor. :mod:`robotarena.scenarios.text.reader` is the reader
built on it.
"""

from __future__ import annotations

import re
from typing import TYPE_CHECKING, Any

import yaml
from yaml.error import Mark
from yaml.events import (
    AliasEvent,
    CollectionStartEvent,
    DocumentStartEvent,
    Event,
    MappingEndEvent,
    MappingStartEvent,
    ScalarEvent,
    SequenceEndEvent,
    SequenceStartEvent,
    StreamEndEvent,
)

if TYPE_CHECKING:  # the C parser's marks (libyaml may be absent at run time)
    from yaml._yaml import Mark as CMark

_STR = "tag:yaml.org,2002:str"
_MAP = "tag:yaml.org,2002:map"
_SEQ = "tag:yaml.org,2002:seq"
_MERGE = "tag:yaml.org,2002:merge"
_SNIPPET_WIDTH = 100
"""Characters of the offending line shown around the problem's column."""


class YamlError(yaml.YAMLError):
    """YAML that does not parse or breaks a rule of the reader.

    ``line`` and ``column`` are 1-based (None when unknown); ``str()`` reads
    ``line 3, column 7: <problem>``; :meth:`snippet` shows the line with a caret under the
    column, after the line where the construct began (``start``) when that is elsewhere.
    """

    def __init__(self, problem: str, line: int | None = None, column: int | None = None,
                 start: tuple[int, int, str] | None = None) -> None:
        self.problem = problem
        self.line = line
        self.column = column
        self.start = start  # (line, column, what starts there)
        super().__init__(str(self))

    def __str__(self) -> str:
        if self.line is None:
            return self.problem
        return f"line {self.line}, column {self.column}: {self.problem}"

    def snippet(self, text: str) -> str:
        """The offending line of ``text`` numbered, a caret under the column ('' if unknown)."""
        if self.line is None or self.column is None:
            return ""
        shown = []
        if self.start is not None and self.start[0] < self.line:
            line, column, what = self.start
            shown.append(_caret(text, line, column, f" {what} starts here"))
        shown.append(_caret(text, self.line, self.column, ""))
        return "\n".join(part for part in shown if part)


_BREAK = re.compile(r"\r\n|[\r\n\x85\u2028\u2029]")
"""Line breaks as YAML counts them (the parsers' line numbers count these)."""


def _line(text: str, number: int) -> str | None:
    """Line ``number`` (1-based) of ``text`` without its break, None past the end."""
    start = 0
    if number > 1:
        for count, match in enumerate(_BREAK.finditer(text), start=2):
            if count == number:
                start = match.end()
                break
        else:
            return None
    found = _BREAK.search(text, start)
    return text[start : found.start() if found else len(text)]


def _caret(text: str, number: int, column: int, note: str) -> str:
    """``  12 | the line`` and a caret under ``column`` (1-based) with ``note`` after it."""
    line = _line(text, number)
    if line is None:
        return ""
    col = column - 1
    start = max(0, min(col - _SNIPPET_WIDTH // 2, len(line) - _SNIPPET_WIDTH))
    shown = _printable(line[start : start + _SNIPPET_WIDTH])
    head = "..." if start > 0 else ""
    tail = "..." if start + _SNIPPET_WIDTH < len(line) else ""
    # keep tabs, so the caret lines up however the terminal expands them
    pad = "".join(c if c == "\t" else " " for c in head + shown[: col - start])
    prefix = f"{number:>5} | "
    return f"{prefix}{head}{shown}{tail}\n{' ' * (len(prefix) - 2)}| {pad}^{note}"


def _printable(text: str) -> str:
    return "".join(c if c.isprintable() or c == "\t" else "\N{REPLACEMENT CHARACTER}"
                   for c in text)


def place(mark: Mark | CMark | None) -> tuple[int | None, int | None]:
    return (None, None) if mark is None else (mark.line + 1, mark.column + 1)


# Any: a PyYAML loader (C or Python, no common stub type); the data is any YAML value
def build_document(loader: Any, max_depth: int, max_nodes: int) -> Any:
    """The document ``loader`` (a PyYAML parser with the safe resolver and constructors)
    holds, as plain data; None for an empty stream. Raises YamlError at the problem."""
    return _Builder(loader, max_depth, max_nodes).document()


class _Builder:
    """Plain data from a parser's events, without composing a node tree first."""

    # Any: a PyYAML loader, C or Python (the stubs give them no common type)
    def __init__(self, loader: Any, max_depth: int, max_nodes: int) -> None:
        self.loader = loader
        self.max_depth = max_depth
        self.max_nodes = max_nodes
        self.plain: dict[str, Any] = {}  # plain scalar text -> value (resolution is by text)
        self.anchors: dict[str, tuple[Any, int]] = {}  # anchor -> (value, values under it)
        self.open_anchors: set[str] = set()

    def fail(self, problem: str, event: Event) -> YamlError:
        return YamlError(problem, *place(event.start_mark))

    def document(self) -> Any:
        get = self.loader.get_event
        get()  # StreamStartEvent
        event = get()
        if isinstance(event, StreamEndEvent):
            return None
        if not isinstance(event, DocumentStartEvent):  # pragma: no cover - parser guarantees
            raise self.fail("expected the start of a document", event)
        data = self.node()
        get()  # DocumentEndEvent
        event = get()
        if not isinstance(event, StreamEndEvent):
            raise self.fail("expected a single document; found another one (remove the "
                            "'---' line or split the file)", event)
        return data

    def scalar(self, event: ScalarEvent) -> Any:
        tag = event.tag
        if tag is None or tag == "!":
            if not event.implicit[0]:
                return event.value
            value = event.value
            try:
                return self.plain[value]
            except KeyError:
                pass
            tag = self.loader.resolve(yaml.ScalarNode, value, (True, False))
            if tag == _MERGE:
                result: object = value  # '<<' outside a key position is just text
            else:
                result = self.construct(tag, event)
            self.plain[value] = result
            return result
        if tag == _STR:
            return event.value
        return self.construct(tag, event)

    def construct(self, tag: str, event: ScalarEvent) -> Any:
        constructor = yaml.SafeLoader.yaml_constructors.get(tag)
        if constructor is None or tag in (_MAP, _SEQ) or tag.endswith(("omap", "pairs", "set")):
            raise self.fail(f"tag {_short_tag(event.tag or tag)} is not allowed here; scenario "
                            "files hold plain numbers, text, true/false, null, lists and "
                            "mappings", event)
        # the C parser's marks are yaml._yaml.Mark, which the stubs keep apart from yaml.Mark
        node = yaml.ScalarNode(tag, event.value, event.start_mark, event.end_mark,  # type: ignore[arg-type]
                               event.style)
        try:
            return constructor(self.loader, node)
        except (ValueError, TypeError, ArithmeticError, yaml.YAMLError) as exc:
            raise self.fail(f"{event.value!r} is not a valid {tag.rsplit(':', 1)[-1]} "
                            f"({type(exc).__name__})", event) from None

    def node(self) -> Any:
        """One node (everything under it) from the next events; iterative, not recursive.

        The loop is the reader's hot path (a 10,000-robot file is a million events), so
        the current container's state lives in locals and plain scalars are looked up by
        their text before anything is resolved.
        """
        get = self.loader.get_event
        plain = self.plain
        max_nodes = self.max_nodes
        frames: list[tuple[Any, ...]] = []  # the enclosing containers' saved state
        # Any: the open list or dict (None at the top), used as either by is_map
        cur: Any = None
        # Any: a mapping's pending key (of any type the document holds), _NO_KEY or _MERGE_KEY
        key: Any = _NO_KEY
        # Any: the event that began the pending key (None until the first one)
        key_event: Any = None
        merges: list[dict[Any, Any]] | None = None
        # Any: the open collection's start event (None at the top), read for its anchor
        start_event: Any = None
        is_map, start_nodes, nodes = False, 0, 0
        value: object = None
        # Any: the event that began the value just read (None until the first one)
        where: Any = None
        while True:
            event = get()
            kind = type(event)
            if kind is ScalarEvent:
                where = event
                if event.tag is None and event.implicit[0]:
                    value = plain.get(event.value, _NO_KEY)
                    if value is _NO_KEY:
                        value = self.scalar(event)
                else:
                    value = self.scalar(event)
                nodes += 1
                if event.anchor is not None:
                    self.define(event.anchor, value, 1, event)
            elif kind is MappingStartEvent or kind is SequenceStartEvent:
                self.open_collection(event, kind is MappingStartEvent, len(frames))
                nodes += 1
                frames.append((cur, is_map, key, key_event, merges, start_nodes, start_event))
                is_map = kind is MappingStartEvent
                cur = {} if is_map else []
                key, merges, start_nodes, start_event = _NO_KEY, None, nodes, event
                continue
            elif kind is MappingEndEvent or kind is SequenceEndEvent:
                value = cur if merges is None else _merged(merges, cur)
                where = start_event
                if start_event.anchor is not None:
                    self.open_anchors.discard(start_event.anchor)
                    self.define(start_event.anchor, value, nodes - start_nodes + 1, start_event)
                cur, is_map, key, key_event, merges, start_nodes, start_event = frames.pop()
            elif kind is AliasEvent:
                where = event
                value, size = self.alias(event)
                nodes += size
            else:  # pragma: no cover - the parser sends only the events above here
                raise self.fail(f"unexpected {kind.__name__}", event)
            if nodes > max_nodes:
                raise self.too_many(event)
            if cur is None:
                return value
            if not is_map:
                cur.append(value)
            elif key is _NO_KEY:
                key_event = where
                if type(value) is str and value != "<<":
                    key = value
                else:
                    key = self.odd_key(value, where, merges)
            else:
                if key is _MERGE_KEY:
                    merges = self.add_merge(merges, value, key_event)
                elif key in cur:
                    raise self.fail(f"found duplicate key {key!r}; a key may appear only once "
                                    "in a mapping", key_event)
                else:
                    cur[key] = value
                key = _NO_KEY

    # Any: the key as the mapping will hold it, of any type the document holds
    def odd_key(self, key: object, event: Event, merges: list[dict[Any, Any]] | None) -> Any:
        """A mapping key that is not plain text: the merge key '<<', or checked hashable."""
        if (
            isinstance(event, ScalarEvent) and key == "<<" and event.implicit[0]
            and event.tag is None
        ):
            if merges is not None:
                raise self.fail("found duplicate key '<<'; list several mappings in one merge "
                                "key instead: '<<: [*a, *b]'", event)
            return _MERGE_KEY
        try:
            hash(key)
        except TypeError:
            kind = "a list" if isinstance(key, list) else "a mapping"
            raise self.fail(f"a mapping key must be a single value such as a name, not "
                            f"{kind}", event) from None
        return key

    # Any: the merged value, of any type the document holds until checked below
    def add_merge(self, merges: list[dict[Any, Any]] | None, value: Any,
                  event: Event) -> list[dict[Any, Any]]:
        sources = value if isinstance(value, list) else [value]
        if not sources or not all(isinstance(m, dict) for m in sources):
            raise self.fail("a merge key '<<' takes a mapping or a list of mappings "
                            "(e.g. '<<: *defaults')", event)
        return [*(merges or []), *sources]

    def open_collection(self, event: CollectionStartEvent, mapping: bool, depth: int) -> None:
        """Check a list or mapping about to open: its tag, the depth, its anchor."""
        tag = event.tag
        if not (tag is None or tag == "!" or tag == (_MAP if mapping else _SEQ)):
            raise self.fail(f"tag {_short_tag(tag)} is not allowed here; scenario files hold plain "
                            "numbers, text, true/false, null, lists and mappings", event)
        if depth >= self.max_depth:
            raise self.fail(f"lists and mappings are nested more than {self.max_depth} levels "
                            f"deep; allowed: at most {self.max_depth} levels", event)
        anchor = event.anchor
        if anchor is not None:
            if anchor in self.anchors or anchor in self.open_anchors:
                raise self.fail(f"anchor &{anchor} is defined twice", event)
            self.open_anchors.add(anchor)

    def define(self, anchor: str, value: object, size: int, event: Event) -> None:
        if anchor in self.anchors:
            raise self.fail(f"anchor &{anchor} is defined twice", event)
        self.anchors[anchor] = (value, size)

    def alias(self, event: AliasEvent) -> tuple[Any, int]:
        found = self.anchors.get(event.anchor or "")  # an alias event always names one
        if found is not None:
            return found
        if event.anchor in self.open_anchors:
            raise self.fail(f"alias *{event.anchor} is used inside the node it names; "
                            "recursive data is not allowed", event)
        raise self.fail(f"alias *{event.anchor} names no anchor defined before it "
                        f"(define it with &{event.anchor} first)", event)

    def too_many(self, event: Event) -> YamlError:
        return self.fail(f"the document holds more than {self.max_nodes:,} values (each use of "
                         "an alias counts everything under its anchor); allowed: at most "
                         f"{self.max_nodes:,}", event)


class _Marker:
    __slots__ = ()


_NO_KEY = _Marker()
_MERGE_KEY = _Marker()

def _short_tag(tag: str) -> str:
    return "!!" + tag[len("tag:yaml.org,2002:") :] if tag.startswith("tag:yaml.org,2002:") else tag


def _merged(sources: list[dict[Any, Any]], own: dict[Any, Any]) -> dict[Any, Any]:
    """A mapping's merge keys applied: its own keys win, then earlier sources over later."""
    result: dict[Any, Any] = {}
    for source in reversed(sources):
        result.update(source)
    result.update(own)
    return result
