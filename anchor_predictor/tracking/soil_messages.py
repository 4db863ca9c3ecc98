# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
The ``soil`` topic's messages.

A message is a JSON or YAML mapping of ``soil.*`` parameters, parsed and checked against
the one schema.
"""

from __future__ import annotations

import json
from typing import Any, Mapping

import yaml

from anchor_predictor.physics.schema.entries import SPECS
from anchor_predictor.physics.schema.parameters import flatten
from anchor_predictor.physics.schema.specs import ParameterError, ParameterValue

from .inputs import SOIL, InputRejected

# Larger texts are refused unread; nesting and entry count are bounded so that YAML
# aliases cannot blow up.
SOIL_MAX_CHARS = 16384
SOIL_MAX_ENTRIES = 64
SOIL_MAX_DEPTH = 4
_SAFE_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
# How libyaml refuses nesting beyond its limit (the pure-Python parser recurses instead).
LIBYAML_TOO_DEEP = "exceeded maximum nesting depth"
# A soil.* value as its spec returns it: a number, a choice (soil.rate_law) or the
# numbers of a profile (soil.profile_*): the schema's own value type.
SoilValue = ParameterValue


def load_yaml(text: str) -> Any:
    """Return the YAML document of ``text`` (safe: plain data only)."""
    # libyaml's parser where PyYAML has it (the wheels do): the pure-Python one took
    # 1.5-2 s of the executor thread on a deeply nested 16 KB message.
    return yaml.load(text, Loader=_SAFE_LOADER)


def _too_deep() -> InputRejected:
    return InputRejected(SOIL, f"nested too deeply to parse (at most {SOIL_MAX_DEPTH} "
                               "levels of mappings)")


def _load_document(text: str) -> Any:
    """
    Return the JSON or YAML document of a soil message; InputRejected for a syntax error.

    Other parser exceptions (RecursionError on deep nesting, ...) pass through.
    """
    try:
        # JSON first: YAML 1.1 would read the JSON number 2e3 as a string.
        return json.loads(text)
    except ValueError:
        pass
    try:
        return load_yaml(text)
    except yaml.YAMLError as exc:
        if getattr(exc, "problem", None) == LIBYAML_TOO_DEEP:
            raise _too_deep() from None
        mark = getattr(exc, "problem_mark", None)
        where = f" (line {mark.line + 1})" if mark is not None else ""
        raise InputRejected(SOIL, "not valid JSON or YAML: "
                            f"{getattr(exc, 'problem', None) or exc}{where}") from None


def parse_soil(text: Any) -> dict[str, SoilValue]:
    """
    Parse the ``soil.*`` changes in a soil message.

    The message is a JSON or YAML mapping, nested ``{soil: {density: ...}}`` or dotted
    ``{soil.density: ...}``; each value is checked against the schema and integers become
    floats. Raises InputRejected (kind soil).
    Cross-field rules are checked when the changes are applied (check_parameters).
    """
    if not isinstance(text, str):
        raise InputRejected(SOIL, f"message data must be text, not {type(text).__name__}")
    if len(text) > SOIL_MAX_CHARS:
        raise InputRejected(SOIL, f"message is {len(text)} characters long "
                                  f"(at most {SOIL_MAX_CHARS})")
    if not text.strip():
        raise InputRejected(SOIL, "empty message (expected a mapping of soil.* names "
                                  "to values)")
    try:
        document = _load_document(text)
    except InputRejected:
        raise
    except RecursionError:
        raise _too_deep() from None
    except Exception as exc:  # a parser failing in any other way refuses the message
        raise InputRejected(SOIL, f"not valid JSON or YAML: {type(exc).__name__}: "
                                  f"{exc}") from None
    if not isinstance(document, Mapping):
        raise InputRejected(SOIL, "expected a mapping of soil.* names to values, got "
                                  f"{type(document).__name__}")
    try:
        flat = flatten(document, max_depth=SOIL_MAX_DEPTH, max_entries=SOIL_MAX_ENTRIES)
    except ParameterError as exc:
        raise InputRejected(SOIL, str(exc)) from None
    if not flat:
        raise InputRejected(SOIL, "no parameters in the message")
    changes: dict[str, SoilValue] = {}
    for name, value in flat.items():
        if not name.startswith("soil."):
            raise InputRejected(SOIL, f"{name}: only soil.* parameters can be set by "
                                      "the soil message")
        spec = SPECS.get(name)
        if spec is None:
            known = ", ".join(n for n in SPECS if n.startswith("soil."))
            raise InputRejected(SOIL, f"{name}: unknown soil parameter (known: {known})")
        try:
            changes[name] = spec.validate(value)
        except ParameterError as exc:
            raise InputRejected(SOIL, str(exc)) from None
    return changes
