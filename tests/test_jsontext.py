"""dumps_indented: json.dumps(indent=...)'s text, byte for byte."""

from __future__ import annotations

import json
import math
from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from robotarena.scenarios.run.jsontext import dumps_indented

_scalars = (st.none() | st.booleans() | st.integers() | st.floats(allow_nan=True)
            | st.text(max_size=6))
_json = st.recursive(
    _scalars,
    lambda inner: (st.lists(inner, max_size=4)
                   | st.dictionaries(st.text(max_size=4), inner, max_size=4)
                   | st.tuples(inner, inner)
                   | st.dictionaries(st.integers() | st.none(), inner, max_size=3)),
    max_leaves=25,
)


@settings(max_examples=300, deadline=None)
@given(_json, st.sampled_from([0, 1, 2, 4]))
def test_equals_the_standard_encoder(data: Any, indent: int) -> None:
    assert dumps_indented(data, indent) == json.dumps(data, indent=indent)


def test_a_summary_like_record() -> None:
    data = {"scenario": "s\n\"q\"", "run": {"status": "ok", "versions": {"numpy": "2"},
                                               "steps": 3, "none": None, "inf": math.inf},
            "robots": {f"r{i}": {"status": "completed", "t": i / 3, "c": i} for i in range(5)},
            "files": {}, "list": [[1, 2], [], {"a": [True, 1.5e-300]}]}
    assert dumps_indented(data) == json.dumps(data, indent=2)


def test_the_same_errors() -> None:
    with pytest.raises(TypeError):
        dumps_indented({"a": {1, 2}})
    with pytest.raises(TypeError):
        json.dumps({"a": {1, 2}}, indent=2)
