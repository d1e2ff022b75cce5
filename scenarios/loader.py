"""Finding, reading and validating scenario files; the built-in scenarios.

``load_scenario("crossing")`` or ``load_scenario("my.yaml", ["defaults.mass=2"])`` returns
the resolved :class:`~robotarena.scenarios.schema.Scenario` or raises
:class:`~robotarena.scenarios.errors.ScenarioError` with one line per problem, each naming
the file, the field path, the value and what is allowed.
"""

from __future__ import annotations

import copy
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

from robotarena.scenarios.errors import ScenarioError
from robotarena.scenarios.gcpause import gc_paused
from robotarena.scenarios.guard.readfile import NotRegularFileError, TooLargeError, read_regular
from robotarena.scenarios.limits import MAX_FILE_BYTES
from robotarena.scenarios.text.reader import YamlError, parse_yaml

if TYPE_CHECKING:
    from robotarena.scenarios.schema import Scenario

# The schema, the overrides, the controller checks and the diagnostics (pydantic, numpy
# and the physical checks) are imported where they are used: finding and reading a
# scenario file, which ``robotarena list`` does for every built-in, needs none of them.

BUILTIN_DIR = Path(__file__).resolve().parent / "builtin"
"""Where the built-in ``*.yaml`` scenarios ship (``scenarios/builtin/`` in the package)."""


def builtin_names() -> list[str]:
    """Names of the built-in scenarios, sorted (the ``*.yaml`` files in the package)."""
    return sorted(p.stem for p in BUILTIN_DIR.glob("*.yaml"))


def builtin_path(name: str) -> Path:
    """Path of the built-in scenario ``name``; ScenarioError for an unknown name."""
    path = BUILTIN_DIR / f"{name}.yaml"
    if name not in builtin_names():
        from robotarena.scenarios.checking.diagnostics import did_you_mean

        names = builtin_names()
        raise ScenarioError(
            f"unknown built-in scenario {name!r}{did_you_mean(name, names)}; "
            f"built-ins: {', '.join(names)}"
        )
    return path


def resolve_source(source: str | Path) -> Path:
    """The file a SCENARIO argument means: an existing file, else a built-in name.

    A directory that happens to carry a built-in's name (``runs/``-style output folders
    such as ``swarm/``) does not hide the built-in.
    """
    path = Path(source)
    if path.is_file() or isinstance(source, Path):
        return path
    text = str(source)
    if text in builtin_names():
        return builtin_path(text)
    if path.exists():
        return path  # reading it reports what it is
    if path.suffix in (".yaml", ".yml") or "/" in text or "\\" in text:
        return path  # reading it reports "no such file"
    from robotarena.scenarios.checking.diagnostics import did_you_mean

    names = builtin_names()
    raise ScenarioError(
        f"{text}: no such file and no built-in scenario of that name"
        f"{did_you_mean(text, names)}; built-ins: {', '.join(names)}"
    )


def read_raw(source: str | Path) -> tuple[dict[str, Any], str]:
    """The scenario file's top-level mapping and the label used in messages (its path).

    The file is read once, at most :data:`~robotarena.scenarios.limits.MAX_FILE_BYTES`
    of it; a YAML error names the line and column and shows the line with a caret.
    """
    path = resolve_source(source)
    label = str(path)
    text = _read_text(path, label)
    try:
        data = parse_yaml(text)
    except YamlError as exc:
        where = f"line {exc.line}, column {exc.column}: " if exc.line is not None else ""
        snippet = exc.snippet(text)
        raise ScenarioError(f"{label}: {where}not valid YAML: {exc.problem}"
                            + (f"\n{snippet}" if snippet else "")) from None
    if data is None:
        raise ScenarioError(f"{label}: file is empty; a scenario is a mapping with name, "
                            "arena and robots")
    if not isinstance(data, dict):
        raise ScenarioError(
            f"{label}: the top level must be a mapping of scenario keys (name, arena, robots, "
            f"...), got {type(data).__name__}"
        )
    return data, label


def _read_text(path: Path, label: str) -> str:
    """The file's text; ScenarioError when it is missing, not a regular file (a FIFO would
    block, a device stream forever: refused before reading), too large or not UTF-8."""
    try:
        data = read_regular(path, MAX_FILE_BYTES)
    except FileNotFoundError:
        raise ScenarioError(f"{label}: no such file") from None
    except NotRegularFileError as exc:
        raise ScenarioError(f"{label}: {exc}; a scenario is a YAML file") from None
    except TooLargeError as exc:
        raise ScenarioError(_too_large(label, exc.size)) from None
    except OSError as exc:
        raise ScenarioError(f"{label}: cannot read: {exc.strerror or exc}") from None
    if len(data) > MAX_FILE_BYTES:
        raise ScenarioError(_too_large(label, len(data)))
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = data.count(b"\n", 0, exc.start) + 1
        raise ScenarioError(f"{label}: not a text (UTF-8) file: byte 0x{data[exc.start]:02x} "
                            f"on line {line} is not UTF-8") from None


def _too_large(label: str, size: int) -> str:
    return (f"{label}: the file has {size:,} bytes; allowed: at most {MAX_FILE_BYTES:,} bytes "
            f"({MAX_FILE_BYTES // 2**20} MiB)")


def base_dir_of(label: str) -> Path:
    """The folder that relative paths in a scenario are relative to: the scenario file's,
    or the current directory for data that came from no file (a label like ``<scenario>``)."""
    if label.startswith("<"):
        return Path.cwd()
    return Path(label).resolve().parent


def scenario_from_dict(
    raw: dict[str, Any], label: str = "<scenario>", overrides: Sequence[str] = (), *,
    base_dir: Path | None = None, sources: Mapping[str, str] | None = None,
    set_by: str = "--set", trust: bool | None = None,
) -> Scenario:
    """Validate plain data into a resolved Scenario (``raw`` is kept as its ``source``).

    Controller files (``control.controller: file.py:Class``) are relative to ``base_dir``
    (default: :func:`base_dir_of` the label) and stored as absolute paths; each named
    controller class is built once with its params to check it, and the text of each
    controller file read is kept with the scenario (``controller_sources``); ``sources``
    (path -> text) supplies files that need not exist here (a sweep task carries them).
    ScenarioError lines read ``<label>: <field path>: <message>``; a problem under a key
    that one of ``overrides`` (``key=value`` texts) set says so: ``(from SET_BY
    key=value)``, ``set_by`` being how the caller's user gave it (``--set`` on the command
    line, ``the override`` from Python).
    """
    from pydantic import ValidationError

    from robotarena.scenarios.checking.diagnostics import error_items
    from robotarena.scenarios.controllers import (
        absolute_controller_paths,
        check_controllers,
        check_success,
    )
    from robotarena.scenarios.overrides import normalized_key
    from robotarena.scenarios.schema import Scenario

    data = absolute_controller_paths(raw, base_dir if base_dir is not None
                                     else base_dir_of(label))
    try:
        validated = Scenario.model_validate(data)
    except ValidationError as exc:
        items = error_items(exc, Scenario)
    else:
        found = dict(sources or {})
        items = check_controllers(validated.defaults, validated.robots, validated._placed(),
                                  found, trust)
        items += check_success(validated.robots, validated._placed(), found, trust)
        if not items:
            scenario = validated.resolved()
            scenario._source = (data, label)
            scenario._controller_sources = found
            scenario._trust = trust
            return scenario
    set_keys = [(normalized_key(text), text) for text in overrides]
    lines = []
    for path, message in items:
        origin = [text for key, text in set_keys if _under(path, key)]
        note = f" (from {set_by} {origin[-1]})" if origin else ""
        lines.append(f"{label}: {path}: {message}{note}")
    raise ScenarioError("\n".join(lines))


def _under(path: str, key: str) -> bool:
    """True when ``key`` set ``path`` or something inside it (or ``path`` is inside a
    free-form mapping that ``key`` set a key of, such as ``control.params``)."""
    return (path == key or path.startswith(key + ".") or path.startswith(key + "[")
            or (path.endswith(".params") and key.startswith(path + ".")))


Overrides = Sequence[str] | Mapping[str, Any]
"""``key=value`` texts as on the command line, or a ``{key: value}`` mapping of plain data."""


def _overridden(raw: dict[str, Any], label: str, overrides: Overrides,
                set_by: str, trust: bool | None) -> Scenario:
    from robotarena.scenarios.overrides import apply_overrides, apply_values

    if isinstance(overrides, Mapping):
        data = apply_values(raw, overrides, label=label)
        texts = [f"{key}={value!r}" for key, value in overrides.items()]
    else:
        data = apply_overrides(raw, overrides, label=label) if overrides else raw
        texts = list(overrides)
    return scenario_from_dict(data, label, texts, set_by=set_by, trust=trust)


def load_scenario(source: str | Path | Mapping[str, Any], overrides: Overrides = (), *,
                  set_by: str = "the override", trust: bool | None = None) -> Scenario:
    """Load, override, validate and resolve a scenario.

    ``source`` is a built-in name (``"crossing"``), a YAML path, or the scenario as a
    mapping of plain data; ``overrides`` are ``key=value`` strings (``defaults.mass=2``,
    ``robots[0].path=[[1,1]]``) or a ``{key: value}`` mapping, applied before validation,
    so their errors read like errors in the file. The result has groups expanded and every
    default filled in (units SI: m, kg, s, rad); ``scenario.to_yaml()`` reproduces it.
    Raises :class:`~robotarena.scenarios.errors.ScenarioError` naming the field, and
    ``(from the override key=value)`` when an override set it (the command line passes
    ``set_by="--set"``).

    A scenario can name Python code (``control.controller: my_file.py:MyController``), and
    importing it runs it: like unpickling, load only scenarios you trust. Code outside
    the robotarena package is imported only with ``trust=True`` (None: the environment
    variable ``ROBOTARENA_TRUST=1`` decides); otherwise a ScenarioError names what would
    be imported from where. The loaded scenario keeps ``trust`` for its runs.
    """
    with gc_paused():  # millions of objects, few cycles: see robotarena.scenarios.gcpause
        if isinstance(source, Mapping):
            raw, label = copy.deepcopy(dict(source)), "<scenario>"
        else:
            raw, label = read_raw(source)
        return _overridden(raw, label, overrides, set_by, trust)


def with_overrides(scenario: Scenario, overrides: Overrides, *,
                   trust: bool | None = None) -> Scenario:
    """A new scenario: ``scenario``'s source data with ``overrides`` set, validated again.

    ``with_overrides(load_scenario("crossing"), {"defaults.mass": 2.0})`` equals
    ``load_scenario("crossing", ["defaults.mass=2.0"])``: overrides act on the data the
    scenario was loaded from (its defaults and groups), not on the resolved robots. ``trust``
    (None: the scenario's own, as it was loaded) as for :func:`load_scenario`.
    """
    source = scenario.source
    with gc_paused():
        raw, label = source if source is not None else (scenario.resolved_dict(), "<scenario>")
        return _overridden(raw, label, overrides, "the override",
                           scenario.trust if trust is None else trust)


def check_override_key(scenario_source: str | Path, key: str) -> None:
    """Raise ScenarioError unless ``key`` names a field of the scenario (no value needed).

    ``scenario_source`` is a path or a built-in name. For sweeps: check ``--grid`` keys
    before any run starts.
    """
    from robotarena.scenarios.overrides import check_key

    raw, label = read_raw(scenario_source)
    check_key(raw, key, label=label)
