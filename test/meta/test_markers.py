# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
The `ros` marker (test/ros/conftest.py) and what it selects.

`pytest -m "not ros"` collects no module under test/ros/ and loads no rclpy, and every
test module that imports rclpy at its top lives under test/ros/ (marked whole there).

At run time the conftest also fails any unmarked test that loads rclpy (checked in
`-m "not ros"` runs, where rclpy is not loaded by collection).
"""

import ast
import subprocess
import sys
from pathlib import Path

from .. import conftest

TEST_DIR = conftest.TEST_DIR
REPO = TEST_DIR.parent
ROS_DIR = TEST_DIR / "ros"


def _test_modules() -> list[Path]:
    return sorted(TEST_DIR.rglob("test_*.py"))


def _dotted(path: Path) -> str:
    return ".".join(path.relative_to(REPO).with_suffix("").parts)


def _imports_rclpy_at_top(path: Path) -> bool:
    for node in ast.parse(path.read_text(encoding="utf-8")).body:
        names = ([a.name for a in node.names] if isinstance(node, ast.Import)
                 else [node.module or ""] if isinstance(node, ast.ImportFrom) else [])
        if any(n.split(".")[0] == "rclpy" for n in names):
            return True
    return False


def test_modules_importing_rclpy_at_the_top_are_marked_whole():
    offenders = [str(p.relative_to(TEST_DIR)) for p in _test_modules()
                 if _imports_rclpy_at_top(p) and not conftest.in_ros_dir(p)]
    assert not offenders, f"move to test/ros/ (marked whole there): {offenders}"


def test_marked_names_exist():
    assert (ROS_DIR / "conftest.py").is_file()
    assert (ROS_DIR / "__init__.py").is_file()
    ros_modules = [p for p in _test_modules() if conftest.in_ros_dir(p)]
    assert ros_modules and any(_imports_rclpy_at_top(p) for p in ros_modules)


def test_long_modules_named_first_exist():
    """Check that the modules conftest runs first (LONG_MODULES) exist, each named once."""
    assert len(set(conftest.LONG_MODULES)) == len(conftest.LONG_MODULES)
    for name in conftest.LONG_MODULES:
        assert (TEST_DIR / name).is_file(), name


def _not_ros_collection() -> tuple[int, bool, list[str], str]:
    """
    Return (status, rclpy loaded, collected node ids, output) of `-m "not ros"` over test/.

    When this run is that collection (the same expression, every pure test module
    imported by this process's collection; conftest.COLLECTION), its own record; else
    a collection in a fresh interpreter.
    """
    own = conftest.COLLECTION
    pure = {_dotted(p) for p in _test_modules() if not conftest.in_ros_dir(p)}
    if own.get("markexpr") == "not ros" and pure <= own["modules"]:
        return own["errors"], own["rclpy_loaded"], own["nodeids"], "this run's collection"
    code = ("import sys, pytest\n"
            "rc = pytest.main(['-q', '-p', 'no:cacheprovider', '--collect-only', "
            "'-m', 'not ros', 'test'])\n"
            "print('RCLPY_LOADED', 'rclpy' in sys.modules)\n"
            "sys.exit(rc)\n")
    run = subprocess.run([sys.executable, "-c", code], cwd=REPO, capture_output=True,
                         text=True, timeout=300)
    output = run.stdout[-2000:] + run.stderr[-2000:]
    assert "RCLPY_LOADED False" in run.stdout or "RCLPY_LOADED True" in run.stdout, output
    return (run.returncode, "RCLPY_LOADED True" in run.stdout,
            [line for line in run.stdout.splitlines() if "::" in line], output)


def test_not_ros_collection_loads_no_rclpy():
    status, rclpy_loaded, collected, output = _not_ros_collection()
    assert status == 0, output
    assert not rclpy_loaded, output
    assert collected, output
    assert not any(line.startswith("test/ros/") for line in collected)
    for module in (p for p in _test_modules() if conftest.in_ros_dir(p)):
        name = module.relative_to(REPO).as_posix()
        assert not any(line.startswith(f"{name}::") for line in collected), name
    assert any(line.startswith("test/meta/test_markers.py::") for line in collected)
