"""Finding, reading and validating scenario files; the built-in scenarios.

``load_scenario("crossing")`` or ``load_scenario("my.yaml", ["defaults.mass=2"])`` returns
the resolved :class:`~robotarena.scenarios.schema.Scenario` or raises
:class:`~robotarena.scenarios.errors.ScenarioError` with one line per problem, each naming
the file, the field path, the value and what is allowed.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import yaml
from pydantic import ValidationError

from robotarena.scenarios.diagnostics import did_you_mean, error_items
from robotarena.scenarios.errors import ScenarioError
from robotarena.scenarios.overrides import apply_overrides, normalized_key
from robotarena.scenarios.schema import Scenario
from robotarena.scenarios.yamlio import parse_yaml

BUILTIN_DIR = Path(__file__).resolve().parent
"""Where the built-in ``*.yaml`` scenarios ship (the package directory)."""


def builtin_names() -> list[str]:
    """Names of the built-in scenarios, sorted (the ``*.yaml`` files in the package)."""
    return sorted(p.stem for p in BUILTIN_DIR.glob("*.yaml"))


def builtin_path(name: str) -> Path:
    """Path of the built-in scenario ``name``; ScenarioError for an unknown name."""
    path = BUILTIN_DIR / f"{name}.yaml"
    if name not in builtin_names():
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
    names = builtin_names()
    raise ScenarioError(
        f"{text}: no such file and no built-in scenario of that name"
        f"{did_you_mean(text, names)}; built-ins: {', '.join(names)}"
    )


def read_raw(source: str | Path) -> tuple[dict[str, Any], str]:
    """The scenario file's top-level mapping and the label used in messages (its path)."""
    path = resolve_source(source)
    label = str(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ScenarioError(f"{label}: no such file") from None
    except IsADirectoryError:
        raise ScenarioError(f"{label}: is a directory, not a scenario file") from None
    except UnicodeDecodeError:
        raise ScenarioError(f"{label}: not a text (UTF-8) file") from None
    except OSError as exc:
        raise ScenarioError(f"{label}: cannot read: {exc.strerror}") from None
    try:
        data = parse_yaml(text)
    except yaml.YAMLError as exc:
        detail = " ".join(str(exc).split())
        raise ScenarioError(f"{label}: not valid YAML: {detail}") from None
    if data is None:
        raise ScenarioError(f"{label}: file is empty; a scenario is a mapping with name, "
                            "arena and robots")
    if not isinstance(data, dict):
        raise ScenarioError(
            f"{label}: the top level must be a mapping of scenario keys (name, arena, robots, "
            f"...), got {type(data).__name__}"
        )
    return data, label


def scenario_from_dict(
    raw: dict[str, Any], label: str = "<scenario>", overrides: Sequence[str] = ()
) -> Scenario:
    """Validate plain data into a resolved Scenario.

    ScenarioError lines read ``<label>: <field path>: <message>``; a problem under a key
    that one of ``overrides`` set says so.
    """
    try:
        return Scenario.model_validate(raw).resolved()
    except ValidationError as exc:
        items = error_items(exc, Scenario)
    set_keys = [(normalized_key(text), text) for text in overrides]
    lines = []
    for path, message in items:
        origin = [text for key, text in set_keys if _under(path, key)]
        note = f" (from --set {origin[-1]})" if origin else ""
        lines.append(f"{label}: {path}: {message}{note}")
    raise ScenarioError("\n".join(lines))


def _under(path: str, key: str) -> bool:
    return path == key or path.startswith(key + ".") or path.startswith(key + "[")


def load_scenario(source: str | Path, overrides: Sequence[str] = ()) -> Scenario:
    """Load, override, validate and resolve a scenario.

    ``source`` is a path or a built-in name; ``overrides`` are ``key=value`` strings
    (``defaults.mass=2``, ``robots[0].path=[[1,1]]``) applied before validation, so their
    errors read like errors in the file. The result has groups expanded and every default
    filled in; ``scenario.to_yaml()`` reproduces it exactly.
    """
    raw, label = read_raw(source)
    if overrides:
        raw = apply_overrides(raw, overrides, label=label)
    return scenario_from_dict(raw, label, overrides)
