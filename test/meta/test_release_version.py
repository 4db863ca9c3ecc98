# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
One version for the release: package.xml's, wherever else the version is read.

package.xml is the one place it is written (the ROS convention); setup.py reads it, the
installed metadata carries it (``pip install -e .`` here; test_colcon.py checks a colcon
install), ``anchor_predictor.__version__`` is the installed one, and CHANGELOG.rst's
first section is that release. (test_release.py is about the anchor's release from the
vessel, not this.)
"""

import importlib.metadata
import re
import shutil
import subprocess
import sys
from xml.etree import ElementTree

import anchor_predictor

from ..helpers import REPO

# A REP 132 section heading: "0.4.0 (2026-12-24)" over a line of dashes as long.
HEADING = re.compile(r"^(\S+) \((\d{4}-\d\d-\d\d)\)\n(-+)$", re.MULTILINE)


def package_xml_version(folder=REPO) -> str:
    return ElementTree.parse(folder / "package.xml").findtext("version")


def setup_py_version(folder=REPO) -> str:
    """Return what ``python setup.py --version`` prints in ``folder`` (its last line)."""
    proc = subprocess.run([sys.executable, "setup.py", "--version"], cwd=folder,
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0, proc.stderr
    return proc.stdout.splitlines()[-1]


def first_changelog_heading() -> tuple[str, str]:
    text = (REPO / "CHANGELOG.rst").read_text(encoding="utf-8")
    match = HEADING.search(text)
    assert match, "CHANGELOG.rst has no 'X.Y.Z (YYYY-MM-DD)' heading underlined with '-'"
    assert len(match[3]) == len(f"{match[1]} ({match[2]})"), match[0]
    return match[1], match[2]


def test_every_place_that_states_the_version_states_package_xmls():
    """Check setup.py, the metadata, __version__ and CHANGELOG.rst against package.xml."""
    version = package_xml_version()
    assert re.fullmatch(r"\d+\.\d+\.\d+", version), version   # REP 149's form
    stated = {"setup.py --version": setup_py_version(),
              "importlib.metadata": importlib.metadata.version("anchor_predictor"),
              "anchor_predictor.__version__": anchor_predictor.__version__,
              "CHANGELOG.rst": first_changelog_heading()[0]}
    assert stated == dict.fromkeys(stated, version)


def test_setup_py_takes_the_version_from_package_xml(tmp_path):
    """Check that setup.py follows package.xml (a copy with another version), not a literal."""
    shutil.copy(REPO / "setup.py", tmp_path / "setup.py")
    xml = (REPO / "package.xml").read_text(encoding="utf-8")
    bumped = xml.replace(f"<version>{package_xml_version()}</version>",
                         "<version>9.8.7</version>")
    assert bumped != xml
    (tmp_path / "package.xml").write_text(bumped, encoding="utf-8")
    assert setup_py_version(tmp_path) == "9.8.7"


def test_the_changelog_is_a_ros_changelog_newest_first():
    """
    Check CHANGELOG.rst as bloom reads it (catkin_pkg's REP 132 parser).

    Its title names the package; its sections in the file's order are the versions
    catkin_pkg finds, newest first, each with its date.
    """
    from catkin_pkg.changelog import get_changelog_from_path

    text = (REPO / "CHANGELOG.rst").read_text(encoding="utf-8")
    title = "Changelog for package anchor_predictor"
    assert text.startswith(f"{'^' * len(title)}\n{title}\n{'^' * len(title)}\n\n")
    in_file = [(m[1], m[2]) for m in HEADING.finditer(text)]
    parsed = [(v, d.date().isoformat()) for v, d, _ in get_changelog_from_path(
        str(REPO / "CHANGELOG.rst"), "anchor_predictor").foreach_version(reverse=True)]
    assert parsed == in_file and in_file[0] == first_changelog_heading()
    assert [d for _, d in in_file] == sorted((d for _, d in in_file), reverse=True)
