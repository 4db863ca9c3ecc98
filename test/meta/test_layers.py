# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
Check that the folder listing is the architecture: each layer imports only those below.

Two checks. Statically, every ``import`` in every module (at the top or inside a
function, absolute or relative: resolved) names only the layers its own layer may use,
rclpy and the ROS message packages appear under ``ros/`` only, rosbags under ``bags/``
only, matplotlib under ``plots/`` only; inside ``physics/`` the sub-layers
(PHYSICS_ORDER) import only themselves and those before them, and no model folder
another. Dynamically, importing each module outside ``ros/`` in a fresh
interpreter (a forked clean state, test/fresh_imports.py) loads no rclpy, and importing
each ``physics/`` module loads none of rclpy, rosbags and matplotlib.
"""

import ast

import pytest

from ..fresh_imports import loaded_by
from ..helpers import REPO

PACKAGE = REPO / "anchor_predictor"
# Which parts of the package each layer may import (itself always).
ALLOWED = {
    "physics": set(),
    "stamps": set(),
    "cdr": {"stamps"},
    "console": set(),
    "rcl_yaml": set(),
    "parameter_files": {"physics", "rcl_yaml"},
    "model": {"physics", "parameter_files"},
    "sim": {"physics"},
    "site": {"physics"},
    "tracking": {"physics", "stamps", "parameter_files"},
    "bags": {"physics", "sim", "tracking", "stamps", "cdr"},
    "replay": {"physics", "sim", "tracking", "bags", "stamps", "cdr", "console", "plots",
               "ros", "parameter_files"},
    "plots": {"physics", "tracking", "replay", "stamps", "model", "calibration"},
    "calibration": {"physics", "sim", "tracking", "bags", "replay", "stamps", "model",
                    "parameter_files"},
    "cli": {"physics", "model", "plots", "site", "calibration", "tracking", "replay",
            "bags", "sim", "console", "parameter_files"},
    "ros": {"physics", "sim", "tracking", "bags", "replay", "stamps", "cdr", "model",
            "parameter_files"},
}
# Lazy imports across a layer boundary that are there on purpose: the replay's live
# player is a ROS node (``--play``), its figure a plot.
LAZY = {("replay", "ros"), ("replay", "plots")}
ROS_PACKAGES = {"rclpy", "std_msgs", "sensor_msgs", "geometry_msgs", "trajectory_msgs",
                "diagnostic_msgs", "nav_msgs", "std_srvs", "rcl_interfaces",
                "builtin_interfaces", "rosgraph_msgs"}
THIRD_PARTY_HOME = {"rosbags": "bags", "matplotlib": "plots"}
# The sub-layers of physics/, lowest first: each imports only itself and those before it.
# Within ``models``: the registry (models/__init__.py) imports anything of models/, the
# base (models/base.py) only itself, a model folder (models/<kind>/) only itself and the
# base; above models only the registry and the base are seen (no model folder). The
# package's own __init__.py ranks with shape (it holds nothing).
PHYSICS_ORDER = ("shape", "schema", "integrate", "soil", "anchor", "models", "prediction",
                 "studies")


def modules():
    return sorted(p for p in PACKAGE.rglob("*.py"))


def layer_of(path):
    rel = path.relative_to(PACKAGE)
    return rel.parts[0] if len(rel.parts) > 1 else rel.stem


def dotted(path):
    """Return the module name of a file below the repository (a package: its own name)."""
    rel = path.relative_to(REPO).with_suffix("")
    parts = rel.parts[:-1] if rel.name == "__init__" else rel.parts
    return ".".join(parts)


def own_package(path) -> str:
    """Return the package a relative import in ``path`` starts from (one dot)."""
    return ".".join(path.relative_to(REPO).parts[:-1])


def from_base(path, node: ast.ImportFrom) -> str:
    """Return the module a ``from`` import names, relative ones resolved against ``path``."""
    if not node.level:
        return node.module
    package = own_package(path).split(".")
    base = package[:len(package) - (node.level - 1)]
    assert len(base) >= 1 and node.level - 1 < len(package), \
        f"{path.name}: relative import above the repository"
    return ".".join(base + ([node.module] if node.module else []))


def is_module(name: str) -> bool:
    """Return whether the dotted ``name`` is a module or package (a folder) of this repository."""
    where = REPO.joinpath(*name.split("."))
    return where.with_suffix(".py").is_file() or where.is_dir()


def import_nodes(path, source=None):
    """Yield (import node, at top level) for every import of the module (or ``source``)."""
    tree = ast.parse(path.read_text(encoding="utf-8") if source is None else source)
    top = {id(n) for n in tree.body}
    for node in ast.walk(tree):
        if isinstance(node, (ast.Import, ast.ImportFrom)):
            yield node, id(node) in top


def imports(path):
    """Yield (imported top-level name, part of anchor_predictor or None, at top level)."""
    for node, at_top in import_nodes(path):
        names = []
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        else:
            module = from_base(path, node)
            names = [module] + ([f"{module}.{a.name}" for a in node.names]
                                if module == "anchor_predictor" else [])
        for name in names:
            parts = name.split(".")
            part = parts[1] if parts[0] == "anchor_predictor" and len(parts) > 1 else None
            yield parts[0], part, at_top


def physics_unit(name: str) -> tuple[str, str | None]:
    """
    Return (sub-layer, unit within models or None) of a module in anchor_predictor.physics.

    The package itself is ("", None); a unit of models is "registry", "base" or the
    model folder's name.
    """
    parts = name.split(".")[2:]
    if not parts:
        return "", None
    if parts[0] != "models":
        return parts[0], None
    if len(parts) == 1:
        return "models", "registry"
    return "models", "base" if parts[1] == "base" else parts[1]


def physics_targets(path, source=None):
    """
    Yield (dotted physics module imported, node) for each import of a physics module.

    A ``from`` import names the submodule where the imported name is one
    (``from anchor_predictor.physics import shape``: anchor_predictor.physics.shape), else
    the module it imports from.
    """
    for node, _ in import_nodes(path, source):
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        else:
            base = from_base(path, node)
            names = [f"{base}.{a.name}" if is_module(f"{base}.{a.name}") else base
                     for a in node.names]
        for name in names:
            if name == "anchor_predictor.physics" or \
                    name.startswith("anchor_predictor.physics."):
                yield name, node


def physics_violations(path, source=None) -> list[str]:
    """
    Return what breaks the sub-layer order in physics module ``path`` (or ``source``).

    A relative import must stay inside the module's own folder (the physics imports
    absolutely; a relative one that climbs out is refused whatever it reaches).
    """
    me = dotted(path)
    layer, unit = physics_unit(me)
    rank = PHYSICS_ORDER.index(layer) if layer else 0
    found = []
    for name, node in physics_targets(path, source):
        what = f"{me} imports {name}"
        if isinstance(node, ast.ImportFrom) and node.level and \
                not from_base(path, node).startswith(own_package(path)):
            found.append(f"{what} by a relative import out of its folder")
        their_layer, their_unit = physics_unit(name)
        if not their_layer:
            continue   # the physics package itself holds nothing
        if their_layer not in PHYSICS_ORDER:
            found.append(f"{what}: not a sub-layer of physics ({PHYSICS_ORDER})")
        elif PHYSICS_ORDER.index(their_layer) > rank:
            found.append(f"{what}: {layer or 'physics'} imports only "
                         f"{PHYSICS_ORDER[:rank + 1]}")
        elif their_layer == "models" and unit == "base" and their_unit != "base":
            found.append(f"{what}: models.base imports neither a model folder nor the registry")
        elif their_layer == "models" and layer == "models" and unit != "registry" \
                and their_unit not in {"base", unit}:
            found.append(f"{what}: a model folder imports only itself and models.base")
        elif their_layer == "models" and layer != "models" \
                and their_unit not in {"registry", "base"}:
            found.append(f"{what}: only the registry (models/__init__.py) imports a model folder")
    return found


@pytest.mark.parametrize("path", modules(), ids=lambda p: str(p.relative_to(PACKAGE)))
def test_a_module_imports_only_the_layers_below_it(path):
    layer = layer_of(path)
    if layer == "__init__":
        return
    allowed = ALLOWED[layer] | {layer}
    for name, part, at_top in imports(path):
        if name == "anchor_predictor" and part is not None:
            assert part in allowed, f"{layer} imports anchor_predictor.{part}"
            assert at_top or part not in {"ros", "plots"} or (layer, part) in LAZY \
                or layer in {"ros", "plots", "cli"}, f"{layer} imports {part} lazily"
            if at_top:
                assert (layer, part) not in LAZY, f"{layer} must import {part} lazily"
        if name in ROS_PACKAGES:
            assert layer == "ros", f"{layer} imports {name} (ROS lives in ros/ only)"
        if name in THIRD_PARTY_HOME:
            assert layer == THIRD_PARTY_HOME[name], \
                f"{layer} imports {name} ({name} lives in {THIRD_PARTY_HOME[name]}/ only)"
    if layer == "physics":
        assert not physics_violations(path), physics_violations(path)


def _loaded_after_import(module: str) -> list[str]:
    return loaded_by(f"import importlib; importlib.import_module({module!r})")


def test_importing_any_module_outside_ros_loads_no_rclpy():
    pure = [dotted(p) for p in modules() if layer_of(p) != "ros"
            and p.name != "__main__.py"]
    code = ("import importlib, sys\n"
            f"for name in {pure!r}:\n"
            "    importlib.import_module(name)\n"
            "    assert 'rclpy' not in sys.modules, name\n")
    loaded = loaded_by(code)
    assert isinstance(loaded, list) and "rclpy" not in loaded, loaded


@pytest.mark.parametrize("path", sorted((PACKAGE / "physics").glob("*.py")),
                         ids=lambda p: p.name)
def test_a_physics_module_loads_no_ros_bags_or_plots(path):
    assert _loaded_after_import(dotted(path)) == []


def test_the_import_probe_sees_what_it_is_shown_and_starts_clean_each_time():
    """The forked probe that the dynamic checks use reports loads, failures, no leftovers."""
    assert loaded_by("import rosbags") == ["rosbags"]
    assert loaded_by("import matplotlib.pyplot") == ["matplotlib"]
    assert loaded_by("pass") == []
    assert loaded_by("raise ValueError('x')") == "failed: ValueError('x')"
    assert loaded_by("print('not an answer')") == []
