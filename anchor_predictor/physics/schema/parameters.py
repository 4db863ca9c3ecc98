# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
The validated parameter set of the one schema (its entries are :mod:`.entries`).

Every model input has a dotted name (``anchor.mass``), an SI unit, a physical range and,
where the paper or docs/model.md fixes one, a default. The same schema serves the command line
(parameter files), the ROS node (declared parameters with descriptors) and the soil topic,
so a value is accepted or refused by exactly the same rule everywhere.

Values come in as plain mappings of dotted names (:func:`make_parameters`, :func:`flatten`
for nested ones); ROS 2 parameter files are read outside the physics, by
:mod:`anchor_predictor.parameter_files`. No rclpy import here: part of the pure library.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any, Mapping

from anchor_predictor.physics.schema.entries import ALL_SPECS, SCHEMA, UNUSED_WITH_PROFILE
from anchor_predictor.physics.schema.fields import ParameterFields, field_name
from anchor_predictor.physics.schema.rules import check_consistency
from anchor_predictor.physics.schema.specs import ParameterError, ParameterSpec
from anchor_predictor.physics.schema.uncertainty_rules import check_uncertainty


@dataclass(frozen=True)
class Parameters(ParameterFields):
    """A complete, validated parameter set (SI units; see SCHEMA for each meaning)."""

    def __post_init__(self) -> None:
        # Validated however it is built (make_parameters, updated, or directly), so a
        # Parameters object is always one the schema accepts; values in canonical type.
        for spec in ALL_SPECS.values():
            name = field_name(spec.name)
            object.__setattr__(self, name, spec.validate(getattr(self, name)))
        check_consistency(self)
        check_uncertainty(self)

    def updated(self, changes: Mapping[str, Any]) -> "Parameters":
        """Return a new validated set with ``changes`` (dotted names) applied; self unchanged."""
        values = self.as_dict()
        values.update(changes)
        return make_parameters(values)


_SCHEMA_FIELDS = {field_name(name) for name in ALL_SPECS}
assert _SCHEMA_FIELDS == {f.name for f in dataclasses.fields(Parameters)}, \
    "Parameters fields and SCHEMA disagree"


def requirement(spec: ParameterSpec) -> str:
    """Return "required", "required without a site profile" or "" (it has a default)."""
    if spec.default is not None:
        return ""
    return ("required without a site profile" if spec.name in UNUSED_WITH_PROFILE
            else "required")


def _given(value: Any) -> bool:
    """Return True for a non-empty array value (a list, a tuple, numpy or array.array)."""
    try:
        return len(value) > 0
    except TypeError:
        return value is not None


def make_parameters(values: Mapping[str, Any]) -> Parameters:
    """
    Validate a flat mapping of dotted names; fill defaults; refuse unknown or missing.

    Values are checked by Parameters itself (each against its spec, then the rules
    across parameters). With a site profile the entries of UNUSED_WITH_PROFILE may be
    absent (then 0: they are not used).
    """
    unknown = [name for name in values if name not in ALL_SPECS]
    if unknown:
        raise ParameterError(f"{unknown[0]}: unknown parameter "
                             f"(known: {', '.join(ALL_SPECS)})")
    if _given(values.get("soil.profile_depth")):
        values = {**{n: 0.0 for n in UNUSED_WITH_PROFILE}, **values}
    for spec in SCHEMA:
        if spec.name not in values and spec.default is None:
            without = (" without a site profile (soil.profile_*)"
                       if spec.name in UNUSED_WITH_PROFILE else "")
            raise ParameterError(f"{spec.name}: required parameter is missing{without} "
                                 f"(must be {spec.allowed()})")
    return Parameters(**{field_name(name): value for name, value in values.items()})


def flatten(tree: Mapping[str, Any], prefix: str = "", *, max_depth: int | None = None,
            max_entries: int | None = None) -> dict[str, Any]:
    """
    Flatten a nested parameter mapping to dotted names.

    Nested mapping {anchor: {mass: 1}} -> {'anchor.mass': 1}; ParameterError for a
    name that is not text, nesting deeper than ``max_depth`` levels below the top or more
    than ``max_entries`` values (the bounds keep untrusted input cheap).
    """
    flat: dict[str, Any] = {}

    def walk(node: Mapping[Any, Any], prefix: str, depth: int) -> None:
        if max_depth is not None and depth > max_depth:
            raise ParameterError(f"{prefix or 'message'}: nested too deeply")
        for key, value in node.items():
            if not isinstance(key, str):
                raise ParameterError(f"{prefix}{key!r}: parameter names must be text")
            name = prefix + key
            if isinstance(value, Mapping):
                walk(value, name + ".", depth + 1)
            else:
                flat[name] = value
            if max_entries is not None and len(flat) > max_entries:
                raise ParameterError(f"more than {max_entries} entries")

    walk(tree, prefix, 0)
    return flat
