# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
Start-up refusals of the node: every one is a single FATAL line and exit status 2.

rcl parses each ``--params-file`` itself in ``rclpy.init`` and, on a missing or malformed
file, raises RCLError (a traceback and exit status 1 if uncaught); a parameter name the
node does not declare it passes on silently (the node would run on the default). So
the node reads its ``--params-file`` arguments before rcl does (:func:`check_params_files`)
and refuses them with one line naming the file, or the parameter and the closest known
name; what rcl still refuses after that is caught as a :class:`StartupError` too.
No rclpy import here.
"""

from __future__ import annotations

import difflib
import re
from pathlib import Path
from typing import Any, Iterable, Mapping

from anchor_predictor.physics.parameters import (NODE_NAME, ParameterError, flatten,
                                                 load_yaml)
from anchor_predictor.physics.parameter_files import yaml_problem

# Parameters every rclpy node has or reads; not the node's own, never a typo.
ROS_NAMES = ("use_sim_time", "start_type_description_service")
ROS_PREFIXES = ("qos_overrides.",)


class StartupError(RuntimeError):
    """
    The node cannot start on the arguments or parameters it was given.

    The message is one line.
    """


def ros_arguments(argv: Iterable[str]) -> list[str]:
    """Return the arguments inside ``--ros-args ... [--]`` sections of ``argv``."""
    out, inside = [], False
    for arg in argv:
        if arg == "--ros-args":
            inside = True
        elif arg == "--":
            inside = False
        elif inside:
            out.append(arg)
    return out


def node_full_name(ros_args: list[str], default_name: str = NODE_NAME) -> str:
    """
    Return the node's full name after the remaps in ros_args.

    The node's full name after ``-r __node:=`` / ``-r __ns:=`` remaps in ros_args
    (e.g. ``/ns/anchor_predictor``).
    """
    name, namespace = default_name, "/"
    for flag, value in zip(ros_args, ros_args[1:]):
        if flag not in ("-r", "--remap") or ":=" not in value:
            continue
        key, _, target = value.partition(":=")
        key = key.rpartition(":")[2]   # "node_name:__ns:=..." (one node of a process)
        if key == "__node" or key == "__name":
            name = target
        elif key == "__ns":
            namespace = "/" + target.strip("/")
    return namespace.rstrip("/") + "/" + name


def params_file_paths(ros_args: list[str]) -> list[str]:
    """Return the files given with ``--params-file`` in ros_args, in order."""
    return [path for flag, path in zip(ros_args, ros_args[1:]) if flag == "--params-file"]


def _section_matches(key: str, full_name: str) -> bool:
    """
    Check a params-file section against the node's full name (rcl's rule).

    rcl's rule for a params-file section: the node's full name, with ``*`` one name
    and ``**`` any number of them; a key without a leading slash is relative to /.
    """
    pattern = "/" + key.lstrip("/")
    regex = "".join(".*" if part == "**" else "[^/]*" if part == "*" else re.escape(part)
                    for part in re.split(r"(\*\*|\*)", pattern))
    return re.fullmatch(regex, full_name) is not None


def file_parameters(path: str | Path, full_name: str) -> dict[str, Any]:
    """
    Return the flat ``ros__parameters`` that a params file gives the node.

    The flat ``ros__parameters`` that a params file gives the node ``full_name``;
    StartupError (one line) if it is missing, unreadable or not a ROS 2 params file.
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        reason = getattr(exc, "strerror", None) or str(exc)
        raise StartupError(f"--params-file {path}: cannot read it ({reason})") from None
    try:
        document = load_yaml(text)
    except Exception as exc:  # noqa: BLE001 -- any YAML error: one line
        line, problem = yaml_problem(exc)
        where = f" (line {line})" if line is not None else ""
        raise StartupError(f"--params-file {path}: not valid YAML{where}: {problem}") from None
    if not isinstance(document, Mapping):
        raise StartupError(f"--params-file {path}: expected a mapping of node names to "
                           "'ros__parameters'")
    flat: dict[str, Any] = {}
    for key in sorted(document, key=lambda k: "*" not in str(k)):   # wildcards first
        if not isinstance(key, str) or not _section_matches(key, full_name):
            continue
        section = document[key]
        if not isinstance(section, Mapping) or not isinstance(
                section.get("ros__parameters"), Mapping):
            raise StartupError(f"--params-file {path}: section '{key}' must contain a "
                               "mapping 'ros__parameters'")
        try:
            flat.update(flatten(section["ros__parameters"]))
        except ParameterError as exc:
            raise StartupError(f"--params-file {path}: {exc}") from None
    return flat


def unknown_parameter(names: Iterable[str], known: Iterable[str]) -> str | None:
    """
    Return the first unknown parameter name and a hint, or None.

    The first name that is neither known nor a ROS one, with the closest known name
    as a hint ("" if none is close); None if all are known.
    """
    known = sorted(known)
    for name in names:
        if name in known or name in ROS_NAMES or name.startswith(ROS_PREFIXES):
            continue
        close = difflib.get_close_matches(name, known, n=1)
        hint = f" (did you mean '{close[0]}'?)" if close else ""
        return f"unknown parameter '{name}'{hint}"
    return None


def check_params_files(argv: Iterable[str], known: Iterable[str]) -> None:
    """
    Refuse a bad ``--params-file`` in ``argv`` (StartupError).

    Refuse (StartupError) a ``--params-file`` in ``argv`` that is missing, malformed
    or gives the node a parameter it does not declare (``known``).
    """
    ros_args = ros_arguments(argv)
    full_name = node_full_name(ros_args)
    known = set(known)
    for path in params_file_paths(ros_args):
        problem = unknown_parameter(file_parameters(path, full_name), known)
        if problem:
            raise StartupError(f"--params-file {path}: {problem}")
