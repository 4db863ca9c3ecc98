# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
Parameter files: ROS 2 parameter YAML, as rcl reads it, to a validated parameter set.

    anchor_predictor:          # or /** for any node
      ros__parameters:
        anchor: {mass: 100000.0, radius: 0.6, length: 15.3}
        soil: {density: 2000.0, ...}

Entries under ``/**`` and under the node's name are merged (the node's winning); nested
mappings become dotted names (:func:`flatten`); the values are then checked by the one
schema of :mod:`.parameters`. No rclpy import here: part of the pure library.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any, Iterable, Mapping

import yaml

from .parameters import NODE_NAME, ParameterError, Parameters, make_parameters


def flatten(tree: Mapping[str, Any], prefix: str = "", *, max_depth: int | None = None,
            max_entries: int | None = None) -> dict[str, Any]:
    """
    Flatten a nested parameter mapping to dotted names.

    Nested mapping {anchor: {mass: 1}} -> {'anchor.mass': 1}; ParameterError for a
    name that is not text, nesting deeper than ``max_depth`` levels below the top or more
    than ``max_entries`` values (the bounds keep untrusted input cheap).
    """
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
    """
    YAML loader that reads floats as rcl does.

    SafeLoader that also reads 1e5 and 1.0e5 as floats (YAML 1.2, as rcl's parameter
    parser does); PyYAML's YAML 1.1 rules would make them strings.
    """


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


def yaml_problem(exc: Exception) -> tuple[int | None, str]:
    """Return the 1-based line (None if unknown) and the problem of a YAML parse error."""
    mark = getattr(exc, "problem_mark", None)
    line = getattr(mark, "line", None)
    return (None if line is None else line + 1), str(getattr(exc, "problem", None) or exc)


def parameters_from_yaml_text(text: str, source: str = "<text>",
                              node_names: Iterable[str] = (NODE_NAME,)) -> dict[str, Any]:
    """
    Return the flat ``ros__parameters`` of a ROS 2 parameter YAML document (not yet validated).

    Entries under ``/**`` and under any of ``node_names`` (with or without a leading
    slash) are merged, the node's own entries winning, as rcl does.
    """
    try:
        document = load_yaml(text)
    except yaml.YAMLError as exc:
        line, problem = yaml_problem(exc)
        where = f" line {line}" if line is not None else ""
        raise ParameterError(f"{source}:{where} is not valid YAML ({problem})") from None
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
ROS_ONLY_PREFIXES = ("use_sim_time", "node.", "plan.", "qos_overrides.")


def model_values(flat: Mapping[str, Any]) -> dict[str, Any]:
    """Drop the node's own settings from a flat params mapping, keep model inputs."""
    return {k: v for k, v in flat.items() if not k.startswith(ROS_ONLY_PREFIXES)}


def read_parameter_file(path: str | Path) -> dict[str, Any]:
    """
    Read the flat ``ros__parameters`` of a ROS 2 parameter YAML file.

    The flat ``ros__parameters`` of a ROS 2 parameter YAML file (not yet validated);
    ParameterError (one line) if it cannot be read or parsed.
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise ParameterError(f"{path}: cannot read parameter file ({exc.strerror})") from None
    return parameters_from_yaml_text(text, source=str(path))


def load_parameters(path: str | Path) -> Parameters:
    """
    Read a ROS 2 parameter YAML file into a validated :class:`Parameters`.

    Parameters
    ----------
    path : str or Path
        A ROS 2 parameter file: ``anchor_predictor:`` or ``/**``, then
        ``ros__parameters:`` with the dotted names of :data:`SCHEMA` (SI units, e.g.
        ``anchor.mass`` in kg). The node's own ``node.*``, ``use_sim_time`` and
        ``qos_overrides.*`` entries are ignored.

    Returns
    -------
    params : Parameters
        The validated set, schema defaults filled in.

    Raises
    ------
    ParameterError
        One line naming the parameter, the bad value and what is allowed, for
        unreadable files, bad YAML, unknown or missing names and bad values.

    """
    return make_parameters(model_values(read_parameter_file(path)))


def default_params_path() -> Path:
    """Return the bundled ``config/params.yaml``: ament share dir, pip data dir or source tree."""
    import sys
    candidates = []
    try:
        from ament_index_python.packages import get_package_share_directory
        candidates.append(Path(get_package_share_directory(NODE_NAME)) / "config")
    except Exception:  # ament index absent or package not registered: try the others
        pass
    candidates.append(Path(sys.prefix) / "share" / NODE_NAME / "config")
    candidates.append(Path(__file__).resolve().parents[2] / "config")
    for folder in candidates:
        if (folder / "params.yaml").is_file():
            return folder / "params.yaml"
    raise ParameterError("bundled config/params.yaml not found; pass --params-file")
