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
from pathlib import Path
from typing import Any, Iterable

from anchor_predictor.parameter_files import NODE_NAME, document_sections, node_parameters
from anchor_predictor.physics.schema.specs import ParameterError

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

    The remaps are ``-r __node:=`` / ``-r __ns:=``; e.g. ``/ns/anchor_predictor``.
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


def file_parameters(path: str | Path, full_name: str) -> dict[str, Any]:
    """
    Return the flat ``ros__parameters`` that a params file gives the node ``full_name``.

    Read by :mod:`anchor_predictor.parameter_files`, the reader of every tool, with
    rcl's rules; StartupError (one line) if the file is missing, unreadable or one rcl
    refuses.
    """
    try:
        text = Path(path).read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        reason = getattr(exc, "strerror", None) or str(exc)
        raise StartupError(f"--params-file {path}: cannot read it ({reason})") from None
    try:
        return node_parameters(document_sections(text, f"--params-file {path}"), full_name)
    except ParameterError as exc:
        raise StartupError(str(exc)) from None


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

    Bad: missing, malformed or giving the node a parameter it does not declare
    (``known``).
    """
    ros_args = ros_arguments(argv)
    full_name = node_full_name(ros_args)
    known = set(known)
    for path in params_file_paths(ros_args):
        problem = unknown_parameter(file_parameters(path, full_name), known)
        if problem:
            raise StartupError(f"--params-file {path}: {problem}")
