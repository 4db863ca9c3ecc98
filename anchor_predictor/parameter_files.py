# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
ROS 2 parameter files read as rcl and rclpy read them, without rclpy: the one reader.

    /**:                       # every node; or anchor_predictor, /**/anchor_predictor, ...
      ros__parameters:
        anchor: {mass: 100000.0, radius: 0.6, length: 15.3}

The node (its start-up check), every tool's ``--params-file``, the replay and the
calibration read files here, so the same file gives the same parameters everywhere, and
the same parameters the node receives from rcl (docs/ros_interface.md, "Parameter
files"):

- a section applies when its name, made absolute, matches the node's full name
  (``/anchor_predictor`` for the tools), ``/*`` standing for one name and ``/**`` for
  any number of them (none included); nested names (``ns: {anchor_predictor: ...}``)
  join with ``/``; names are checked as rcl checks them;
- the matching sections apply in the order their names first appear (over several files
  too), a later one replacing what an earlier one set;
- plain values are typed as rcl types them: ``y``/``yes``/``on``/``true`` are booleans,
  ``1e5`` and ``inf`` floats, ``08`` the float 8.0, ``1_000`` text; a list holds one type;
- a key, a section or a parameter written twice in one file is refused with both lines
  (rcl would merge the two, YAML keeps one: the readers would differ).

The physics takes the result as a plain mapping (:func:`make_parameters`).
"""

from __future__ import annotations

import argparse
import re
import sys
from pathlib import Path
from typing import Any, Iterable, Mapping

import yaml

from anchor_predictor.physics.schema.parameters import Parameters, flatten, make_parameters
from anchor_predictor.physics.schema.specs import ParameterError
from anchor_predictor.physics.schema.specs import short_repr
# The YAML reading is rcl_yaml's; plain_value stays importable from here (old imports).
from anchor_predictor.rcl_yaml import load_yaml, plain_value, yaml_problem  # noqa: F401

NODE_NAME = "anchor_predictor"
NODE_FULL_NAME = "/" + NODE_NAME
# rcl takes any key that starts so as the parameters of the names above it.
PARAMS_KEY = "ros__parameters"
# ROS-level parameters a shared params file may carry for the node; not model inputs
# (``autostart``: the node's lifecycle, docs/ros_interface.md).
ROS_ONLY_PREFIXES = ("use_sim_time", "autostart", "node.", "plan.", "qos_overrides.")


# -- sections: rcl's names and rclpy's matching ----------------------------------------

_TOKEN = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")


def name_problem(name: str) -> str | None:
    """Return why rcl refuses a section name (its namespace and node name), or None."""
    if name in ("/**", "/*"):
        return None
    cut = name.rfind("/")
    node = name[cut + 1:]
    if node not in ("*", "**") and not _TOKEN.match(node):
        return (f"node name '{node}' must be letters, digits and '_', not starting "
                "with a digit (or '*', '**')")
    if cut < 0:
        return None
    namespace = name[:cut + 1] if name.startswith("/") else "/" + name[:cut + 1]
    for token in ([] if namespace == "/" else namespace[1:-1].split("/")):
        if not token:
            return "repeated '/'"
        if token not in ("*", "**") and not _TOKEN.match(token):
            return (f"namespace part '{token}' must be letters, digits and '_', not "
                    "starting with a digit (or '*', '**')")
    return None


def section_matches(name: str, full_name: str) -> bool:
    r"""
    Check a section name against a node's full name as rclpy does.

    rclpy (node.cpp, ``_populate_node_parameters_from_rcl_params``) makes the name
    absolute and replaces each ``/*`` by the expression ``(/\w+)``, so ``/**`` is
    ``(/\w+)*``; the name must be one rcl takes (:func:`name_problem`).
    """
    absolute = name if name.startswith("/") else "/" + name
    return re.fullmatch(absolute.replace("/*", r"(/\w+)"), full_name, re.ASCII) is not None


def _join(namespace: str, name: str) -> str:
    return name if not namespace else namespace + ("" if namespace.endswith("/") else "/") \
        + name


def _refuse(source: str, problem: str):
    raise ParameterError(f"{source}: {problem}")


def _check_list(source: str, name: str, value) -> None:
    kinds = {type(v) for v in value}
    if any(isinstance(v, (list, dict)) for v in value):
        _refuse(source, f"{name} = {short_repr(value)}: a list in a params file holds "
                        "plain values only")
    if len(kinds) > 1:
        found = ", ".join(sorted(k.__name__ for k in kinds))
        _refuse(source, f"{name} = {short_repr(value)}: the values of a list in a params "
                        f"file must have one type, rcl refuses {found} together (write "
                        "every number with a decimal point)")


def _line(mapping, key) -> int | None:
    """Return the line of ``key`` in a mapping read by rcl_yaml (None if not known)."""
    return getattr(mapping, "lines", {}).get(key)


def _refuse_repeats(source: str, section: str, params: Mapping) -> None:
    """Refuse one parameter given twice in a section (``soil.x`` and ``soil: {x}``)."""
    seen: dict[str, int | None] = {}

    def walk(mapping: Mapping, prefix: str) -> None:
        for key, value in mapping.items():
            name = prefix + str(key)
            if isinstance(value, Mapping):
                walk(value, name + ".")
                continue
            if name in seen:
                _refuse(source, f"section '{section}': parameter '{name}' written twice "
                                f"(lines {seen[name]} and {_line(mapping, key)}); write "
                                "it once")
            seen[name] = _line(mapping, key)

    walk(params, "")


def _section_parameters(source: str, section: str, params) -> dict[str, Any]:
    if not isinstance(params, Mapping):
        _refuse(source, f"section '{section}' must contain a mapping 'ros__parameters'")
    _refuse_repeats(source, section, params)
    try:
        flat = flatten(params)
    except ParameterError as exc:
        _refuse(source, f"section '{section}': {exc}")
    for name, value in flat.items():
        if isinstance(value, list):
            _check_list(source, name, value)
    return flat


def sections(document, source: str = "<text>") -> dict[str, dict[str, Any]]:
    """
    Return the sections of a parsed params document: {name as written: flat parameters}.

    In the order rcl keeps them (first appearance). ParameterError (one line) for a
    document rcl refuses (not a mapping, a value above ``ros__parameters``, a key after
    it, an invalid name, a list of mixed types), for a name with no
    ``ros__parameters`` below it, which rcl would take as nothing, and for a key, a
    section or a parameter written twice, which rcl would merge (both lines named).
    """
    if not isinstance(document, Mapping):
        _refuse(source, "expected a mapping of node names to 'ros__parameters'")
    found: dict[str, dict[str, Any]] = {}
    lines: dict[str, int | None] = {}

    def walk(mapping: Mapping, namespace: str, where: int | None) -> int:
        keys, count = list(mapping), 0
        for i, key in enumerate(keys):
            name = _join(namespace, str(key))
            if not str(key).startswith(PARAMS_KEY):
                # rcl takes a name with nothing below it as no section at all; refused
                # here as the typo it always is (``parameters:``).
                if not isinstance(mapping[key], Mapping) or not walk(
                        mapping[key], name, _line(mapping, key)):
                    _refuse(source, f"section '{name}' must contain a mapping "
                                    "'ros__parameters'")
                count += 1
                continue
            if not namespace:
                _refuse(source, "'ros__parameters' needs a node name above it")
            if i != len(keys) - 1:
                _refuse(source, f"section '{namespace}': nothing may follow "
                                f"'{key}' (rcl refuses '{keys[i + 1]}' there)")
            problem = name_problem(namespace)
            if problem:
                _refuse(source, f"section '{namespace}': {problem}")
            if namespace in lines:
                # Nested and joined (``ns: {node: ...}`` and ``ns/node:``): rcl merges
                # them; one file gives a section once (a later file may overlay it).
                _refuse(source, f"section '{namespace}' written twice (lines "
                                f"{lines[namespace]} and {where}); write it once")
            lines[namespace] = where
            found[namespace] = _section_parameters(source, namespace, mapping[key])
            count += 1
        return count

    walk(document, "", None)
    return found


def merge_sections(files: Iterable[Mapping[str, Mapping[str, Any]]]) -> dict[str, dict]:
    """Merge the sections of several files in order, as rcl merges its ``--params-file``s."""
    merged: dict[str, dict] = {}
    for found in files:
        for name, flat in found.items():
            merged.setdefault(name, {}).update(flat)
    return merged


def node_parameters(found: Mapping[str, Mapping[str, Any]],
                    full_name: str = NODE_FULL_NAME) -> dict[str, Any]:
    """Return the flat parameters that the node ``full_name`` receives from ``found``."""
    flat: dict[str, Any] = {}
    for name, params in found.items():
        if section_matches(name, full_name):
            flat.update(params)
    return flat


# -- files ------------------------------------------------------------------------------

def document_sections(text: str, source: str) -> dict[str, dict[str, Any]]:
    """Parse a params file's text and return its sections (ParameterError, one line)."""
    try:
        document = load_yaml(text)
    except yaml.YAMLError as exc:
        line, problem = yaml_problem(exc)
        where = f" (line {line})" if line is not None else ""
        _refuse(source, f"not valid YAML{where}: {problem}")
    return sections(document, source)


def parameters_from_yaml_text(text: str, source: str = "<text>",
                              full_name: str = NODE_FULL_NAME) -> dict[str, Any]:
    """
    Return the flat parameters a params document gives the node ``full_name``.

    Not yet validated; ParameterError when no section applies to it.
    """
    found = document_sections(text, source)
    if not any(section_matches(name, full_name) for name in found):
        listed = ", ".join(f"'{n}'" for n in found) or "none"
        _refuse(source, f"no section for node '{full_name}' (sections: {listed}; "
                        "'/**' applies to every node)")
    return node_parameters(found, full_name)


def read_text(path: str | Path) -> str:
    """Return a params file's text; ParameterError (one line) if it cannot be read."""
    try:
        return Path(path).read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        reason = getattr(exc, "strerror", None) or str(exc)
        raise ParameterError(f"{path}: cannot read parameter file ({reason})") from None


def read_parameter_file(path: str | Path, full_name: str = NODE_FULL_NAME) -> dict[str, Any]:
    """Return the flat parameters a params file gives the node (not yet validated)."""
    return parameters_from_yaml_text(read_text(path), str(path), full_name)


def as_paths(paths: str | Path | Iterable[str | Path]) -> list[Path]:
    """Return one path or several as a list of paths (``--params-file`` given N times)."""
    if isinstance(paths, (str, Path)):
        return [Path(paths)]
    return [Path(p) for p in paths]


def read_parameter_files(paths: str | Path | Iterable[str | Path],
                         full_name: str = NODE_FULL_NAME) -> dict[str, Any]:
    """
    Return the flat parameters several params files give the node, merged as rcl does.

    The overlay rule of the node's ``--params-file`` given N times: the sections of all
    files in the order their names first appear, a later file's values replacing an
    earlier one's (``merge_sections``). Each file must have a section for the node (a
    file that gives it nothing is a mistake, not an overlay). Not yet validated.
    """
    files = []
    for path in as_paths(paths):
        found = document_sections(read_text(path), str(path))
        if not any(section_matches(name, full_name) for name in found):
            listed = ", ".join(f"'{n}'" for n in found) or "none"
            _refuse(str(path), f"no section for node '{full_name}' (sections: {listed}; "
                               "'/**' applies to every node)")
        files.append(found)
    return node_parameters(merge_sections(files), full_name)


def model_values(flat: Mapping[str, Any]) -> dict[str, Any]:
    """Drop the node's own settings from a flat params mapping, keep model inputs."""
    return {k: v for k, v in flat.items() if not k.startswith(ROS_ONLY_PREFIXES)}


def load_parameters(path: str | Path | Iterable[str | Path]) -> Parameters:
    """
    Read a ROS 2 parameter YAML file into a validated :class:`Parameters`.

    Parameters
    ----------
    path : str or Path, or several of them
        A ROS 2 parameter file (several: overlaid in order, a later file winning, as
        the node merges its ``--params-file`` arguments; :func:`read_parameter_files`):
        sections (``/**``, ``anchor_predictor``,
        ``/**/anchor_predictor``, ...) with ``ros__parameters:`` holding the dotted
        names of :data:`SCHEMA` (SI units, e.g. ``anchor.mass`` in kg), read as the
        node ``/anchor_predictor`` receives them. The node's own ``node.*``, ``plan.*``,
        ``use_sim_time`` and ``qos_overrides.*`` entries are ignored.

    Returns
    -------
    params : Parameters
        The validated set, schema defaults filled in.

    Raises
    ------
    ParameterError
        One line naming the parameter, the bad value and what is allowed, for
        unreadable files, bad YAML, no section for the node, unknown or missing names
        and bad values.

    """
    return make_parameters(model_values(read_parameter_files(path)))


def default_params_path() -> Path:
    """Return the bundled ``config/params.yaml``: ament share dir, pip data dir or source tree."""
    candidates = []
    try:
        from ament_index_python.packages import get_package_share_directory
        candidates.append(Path(get_package_share_directory(NODE_NAME)) / "config")
    except Exception:  # ament index absent or package not registered: try the others
        pass
    candidates.append(Path(sys.prefix) / "share" / NODE_NAME / "config")
    candidates.append(Path(__file__).resolve().parents[1] / "config")
    for folder in candidates:
        if (folder / "params.yaml").is_file():
            return folder / "params.yaml"
    raise ParameterError("bundled config/params.yaml not found; pass --params-file")


# -- the --params-file option of the tools ----------------------------------------------

class OneParamsFile(argparse.Action):
    """``--params-file`` given once (the demo: its simulator reads one file)."""

    def __call__(self, parser, namespace, values, option_string=None):
        earlier = getattr(namespace, self.dest, None)
        if earlier is not None:
            parser.error(f"{option_string} given twice ({earlier} and {values}): the demo "
                         "reads one parameter file")
        setattr(namespace, self.dest, values)


class ParamsFiles(argparse.Action):
    """
    ``--params-file`` given once or more: the files overlay each other in order.

    The node's rule (rcl merges its ``--params-file`` arguments so): a site profile
    fragment from anchor-profile goes after the site's file, no merging by hand.
    """

    def __call__(self, parser, namespace, values, option_string=None):
        earlier = getattr(namespace, self.dest, None) or []
        setattr(namespace, self.dest, [*earlier, values])


PARAMS_FILES_HELP = ("; give it again to overlay more files in order, a later one "
                     "winning, as the node merges its --params-file arguments (e.g. "
                     "a site file, then anchor-profile's fragment)")


def shown(paths: Iterable[str | Path]) -> str:
    """Return the files of a ``--params-file`` overlay as one text, in order."""
    return " + ".join(str(p) for p in paths)
