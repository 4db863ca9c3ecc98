# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""`colcon build` of the package in a workspace, and the installed node answering."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

from anchor_predictor.model import load_parameters, predict

from ..meta.test_release_version import package_xml_version
from ..ros_harness import REPO, NodeProcess, Side

VENV_BIN = Path(sys.executable).parent


def test_colcon_build_installs_a_node_that_answers(tmp_path):
    colcon = shutil.which("colcon", path=str(VENV_BIN)) or shutil.which("colcon")
    assert colcon, "colcon not installed (requirements.txt: colcon-common-extensions)"
    env = dict(os.environ, PATH=f"{VENV_BIN}{os.pathsep}{os.environ.get('PATH', '')}")
    build = subprocess.run(
        [colcon, "--log-base", str(tmp_path / "log"), "build", "--base-paths", str(REPO),
         "--build-base", str(tmp_path / "build"), "--install-base", str(tmp_path / "install"),
         "--packages-select", "anchor_predictor"],
        cwd=tmp_path, env=env, capture_output=True, text=True, timeout=300)
    assert build.returncode == 0, build.stdout + build.stderr
    prefix = tmp_path / "install" / "anchor_predictor"
    script = prefix / "lib" / "anchor_predictor" / "anchor_predictor_node"
    site = prefix / "lib" / f"python{sys.version_info[0]}.{sys.version_info[1]}" / \
        "site-packages"
    assert script.is_file() and (site / "anchor_predictor" / "ros" / "node.py").is_file()
    assert (prefix / "share" / "anchor_predictor" / "config" / "params.yaml").is_file()
    assert (prefix / "share" / "ament_index" / "resource_index" / "packages"
            / "anchor_predictor").is_file()

    # What the install's setup script sets: the package first on the path, and the
    # ament index through which the node finds its bundled params.yaml.
    env["PYTHONPATH"] = os.pathsep.join(filter(None, [str(site),
                                                      os.environ.get("PYTHONPATH")]))
    env["AMENT_PREFIX_PATH"] = os.pathsep.join(
        filter(None, [str(prefix), os.environ.get("AMENT_PREFIX_PATH")]))
    # The module the import system finds (not imported: the node started below runs it),
    # and the version the install's own metadata gives the package.
    where = subprocess.run([sys.executable, "-c", "from importlib.util import find_spec; "
                            "from importlib.metadata import distribution; "
                            "import anchor_predictor; "
                            "from anchor_predictor.parameter_files import default_params_path "
                            "as d; print(find_spec('anchor_predictor.ros.node').origin); "
                            "print(d()); print(anchor_predictor.__version__); "
                            "print(distribution('anchor_predictor').locate_file(''))"],
                           env=env, cwd=tmp_path, capture_output=True, text=True,
                           timeout=60)
    module, params_path, version, metadata_in = where.stdout.split()
    assert Path(module).is_relative_to(site) and Path(params_path).is_relative_to(prefix)
    assert version == package_xml_version() and Path(metadata_in).is_relative_to(site)

    # Started without --params-file: it runs on the installed bundled config.
    node = NodeProcess(tmp_path / "installed_node.log", "-r", "__ns:=/installed",
                       script=script, env=env, params_file=None)
    side = Side("colcon_test", namespace="/installed")
    try:
        expected = predict(load_parameters(params_path), drop_height=21.0, speed=3.0)
        assert side.wait_depth(expected.final_depth,
                               every=lambda: side.publish_state(21.0, -3.0))
    finally:
        side.close()
        code, _ = node.stop()
    assert code == 0, node.output()
