"""ROS 2 parameter files as flat mappings of dotted names (not yet validated).

The reading half of :mod:`anchor_predictor.physics.parameters` (which re-exports these
names): YAML with the float rules of rcl's parser, the ``/**`` and node sections merged,
nested names flattened (``{soil: {density: 1}}`` -> ``soil.density``), the node's own
settings told from model inputs. No rclpy import here.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any, Iterable, Mapping

import yaml

NODE_NAME = "anchor_predictor"


class ParameterError(ValueError):
    """A parameter value, name or file that the schema refuses (message is one line)."""


def flatten(tree: Mapping[str, Any], prefix: str = "", *, max_depth: int | None = None,
            max_entries: int | None = None) -> dict[str, Any]:
    """Nested mapping {anchor: {mass: 1}} -> {'anchor.mass': 1}; ParameterError for a
    name that is not text, nesting deeper than ``max_depth`` levels below the top or more
    than ``max_entries`` values (the bounds keep untrusted input cheap)."""
    flat: dict[str, Any] = {}

    def walk(node: Mapping, prefix: str, depth: int) -> None:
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


class _Yaml12FloatLoader(yaml.SafeLoader):
    """SafeLoader that also reads 1e5 and 1.0e5 as floats (YAML 1.2, as rcl's parameter
    parser does); PyYAML's YAML 1.1 rules would make them strings."""


_Yaml12FloatLoader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"""^(?:[-+]?(?:[0-9][0-9_]*)\.[0-9_]*(?:[eE][-+]?[0-9]+)?
                   |[-+]?(?:[0-9][0-9_]*)(?:[eE][-+]?[0-9]+)
                   |\.[0-9_]+(?:[eE][-+]?[0-9]+)?
                   |[-+]?\.(?:inf|Inf|INF)
                   |\.(?:nan|NaN|NAN))$""", re.X),
    list("-+0123456789."))


def load_yaml(text: str):
    """Parse YAML text with the float rules of ROS 2 parameter files."""
    return yaml.load(text, Loader=_Yaml12FloatLoader)


def parameters_from_yaml_text(text: str, source: str = "<text>",
                              node_names: Iterable[str] = (NODE_NAME,)) -> dict[str, Any]:
    """The flat ``ros__parameters`` of a ROS 2 parameter YAML document (not yet validated).

    Entries under ``/**`` and under any of ``node_names`` (with or without a leading
    slash) are merged, the node's own entries winning, as rcl does.
    """
    try:
        document = load_yaml(text)
    except yaml.YAMLError as exc:
        line = getattr(getattr(exc, "problem_mark", None), "line", None)
        where = f" line {line + 1}" if line is not None else ""
        raise ParameterError(f"{source}:{where} is not valid YAML "
                             f"({getattr(exc, 'problem', exc)})") from None
    if not isinstance(document, Mapping):
        raise ParameterError(f"{source}: expected a mapping of node names to "
                             "'ros__parameters'")
    wanted = {"/**"} | {n.strip("/") for n in node_names} | {"/" + n.strip("/")
                                                             for n in node_names}
    merged: dict[str, Any] = {}
    found = False
    # "/**" first so that node-specific entries override it.
    for key in sorted(document, key=lambda k: k != "/**"):
        if key not in wanted:
            continue
        section = document[key]
        if not isinstance(section, Mapping) or "ros__parameters" not in section:
            raise ParameterError(f"{source}: '{key}' must contain 'ros__parameters'")
        params = section["ros__parameters"]
        if not isinstance(params, Mapping):
            raise ParameterError(f"{source}: '{key}.ros__parameters' must be a mapping")
        merged.update(flatten(params))
        found = True
    if not found:
        raise ParameterError(f"{source}: no section for node '{NODE_NAME}' or '/**'")
    return merged


# ROS-level parameters a shared params file may carry for the node; not model inputs.
ROS_ONLY_PREFIXES = ("use_sim_time", "node.", "qos_overrides.")


def model_values(flat: Mapping[str, Any]) -> dict[str, Any]:
    """Drop the node's own settings from a flat params mapping, keep model inputs."""
    return {k: v for k, v in flat.items() if not k.startswith(ROS_ONLY_PREFIXES)}


def read_parameter_file(path: str | Path) -> dict[str, Any]:
    """The flat ``ros__parameters`` of a ROS 2 parameter YAML file (not yet validated);
    ParameterError (one line) if it cannot be read or parsed."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise ParameterError(f"{path}: cannot read parameter file ({exc.strerror})") from None
    return parameters_from_yaml_text(text, source=str(path))
