# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
The sub-layers of physics/ and the checker test_layers.py holds every physics module to.

Every import of a module (at the top or inside a function, absolute or relative: a
relative one is resolved against the module's package) that names a part of
anchor_predictor.physics must name a sub-layer at or below the module's own in
PHYSICS_ORDER; a ``from`` import names the submodule where the imported name is one.
"""

import ast

from ..helpers import REPO

# The sub-layers of physics/, lowest first: each imports only itself and those before it.
# Within ``models``: the registry (models/__init__.py) imports anything of models/, the
# base (models/base.py) only itself, a model folder (models/<kind>/) only itself and the
# base; above models only the registry and the base are seen (no model folder). The
# package's own __init__.py ranks with the lowest (it holds nothing). ``arrays`` (the
# array type aliases, physics/arrays.py, from the type-annotation work on main) imports
# nothing of physics and is imported from every sub-layer, so it comes first.
PHYSICS_ORDER = ("arrays", "shape", "schema", "integrate", "soil", "anchor", "models",
                 "prediction", "studies")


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
