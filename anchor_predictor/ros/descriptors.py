"""The parameter schema as ROS 2 parameter descriptors (model parameters and ``node.*``).

Each parameter gets its description with the unit and the allowed values, and a
FloatingPointRange where the schema has bounds. ROS ranges are inclusive and have two
ends, so an exclusive bound (``anchor.mass > 0``) is declared as the inclusive one and
stated in ``additional_constraints``; an open end is +-inf. The node's on-set callback
enforces the exact rule (``tracking.Tracker.check_parameters``), including the rules
across parameters. Types are checked there too, with the schema's reason, which is why
the descriptors allow dynamic typing: integers are turned into floats before that
(``ros2 param set /anchor_predictor anchor.mass 100000`` works), anything else that is
not a number is refused with a message naming the parameter.
"""

from __future__ import annotations

import math

from rcl_interfaces.msg import FloatingPointRange, ParameterDescriptor, ParameterType

from anchor_predictor.physics.parameters import SCHEMA, ParameterSpec
from anchor_predictor.tracking import (FRAME_ID_DEFAULT, FRAME_ID_DESCRIPTION, FRAME_ID_NAME, SETTING_SPECS)

CROSS_FIELD_RULES = {
    "anchor.length": "must exceed anchor.radius",
    "anchor.radius": "must be less than anchor.length",
    "anchor.mass": "must exceed the mass of water displaced (water.density x volume)",
    "anchor.volume": "anchor.mass must exceed water.density x this volume",
    "water.density": "anchor.mass must exceed this x the displaced volume",
}


def descriptor(spec: ParameterSpec) -> ParameterDescriptor:
    """The ParameterDescriptor of one schema entry."""
    unit = f" [{spec.unit}]" if spec.unit else ""
    constraints = [f"must be {spec.allowed()}"]
    if spec.name in CROSS_FIELD_RULES:
        constraints.append(CROSS_FIELD_RULES[spec.name])
    result = ParameterDescriptor(
        name=spec.name,
        description=f"{spec.description}{unit}",
        additional_constraints="; ".join(constraints),
        dynamic_typing=True,
    )
    if spec.is_text:
        result.type = ParameterType.PARAMETER_STRING
    else:
        result.type = ParameterType.PARAMETER_DOUBLE
        if spec.minimum is not None or spec.maximum is not None:
            low = -math.inf if spec.minimum is None else spec.minimum
            high = math.inf if spec.maximum is None else spec.maximum
            result.floating_point_range = [FloatingPointRange(from_value=float(low),
                                                              to_value=float(high),
                                                              step=0.0)]
    return result


def frame_id_descriptor() -> ParameterDescriptor:
    return ParameterDescriptor(name=FRAME_ID_NAME, type=ParameterType.PARAMETER_STRING,
                               description=FRAME_ID_DESCRIPTION,
                               additional_constraints="any text",
                               dynamic_typing=True)


def all_specs() -> tuple[ParameterSpec, ...]:
    """Model parameters, then the node's numeric settings."""
    return SCHEMA + SETTING_SPECS


def declarations(defaults: dict) -> list[tuple[str, object, ParameterDescriptor]]:
    """(name, default, descriptor) for every parameter the node declares; ``defaults``
    maps dotted names to the declared default values."""
    out = [(spec.name, defaults[spec.name], descriptor(spec)) for spec in all_specs()]
    out.append((FRAME_ID_NAME, defaults.get(FRAME_ID_NAME, FRAME_ID_DEFAULT),
                frame_id_descriptor()))
    return out
