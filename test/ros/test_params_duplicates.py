# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
A key or block written twice in one params file: refused by every reader, the node too.

rcl merges a repeated block (its parser adds parameters as it meets them) while a YAML
mapping keeps one value per key, so before this rule the node and the tools read such a
file differently (issue 31, item 1). The oracle here is rclpy itself: it shows what rcl
would have made of each file, and the node process refuses the same files.
"""

import array
import json

import pytest
import rclpy
from rclpy.signals import SignalHandlerOptions

from anchor_predictor.cli import predict as predict_cli
from anchor_predictor.parameter_files import document_sections
from anchor_predictor.physics.schema.specs import ParameterError

from ..cli_run import run_main
from ..helpers import PARAMS_FILE
from ..ros_harness import NodeProcess

BASE = PARAMS_FILE.read_text()
# The soil block twice under the one node section: the second adds mudline_strength.
BLOCK_TWICE = BASE + "    soil:\n      mudline_strength: 5000.0\n"
# One key twice (the node section): the second holds no soil block at all.
SECTION_TWICE = BASE + "/**:\n  ros__parameters:\n    gravity: 9.81\n"
# One parameter key twice in a block.
KEY_TWICE = BASE.replace("      mudline_strength: 0.0",
                         "      mudline_strength: 0.0\n      mudline_strength: 5000.0")
# The same parameter by a dotted and a nested name.
DOTTED_AND_NESTED = BASE + "    soil.mudline_strength: 5000.0\n"
# The same section nested and joined.
SECTION_NESTED_AND_JOINED = ("ns:\n  anchor_predictor:\n    ros__parameters: {gravity: 9.8}\n"
                             "ns/anchor_predictor:\n  ros__parameters: {gravity: 9.7}\n")


def line_of(text: str, needle: str, nth: int = 1) -> int:
    """Return the 1-based line of the nth line of text starting with needle (stripped)."""
    hits = [i + 1 for i, line in enumerate(text.splitlines()) if line.strip()
            .startswith(needle)]
    return hits[nth - 1]


CASES = {
    "block twice": (BLOCK_TWICE, "soil:"),
    "section twice": (SECTION_TWICE, "/**:"),
    "key twice": (KEY_TWICE, "mudline_strength:"),
    "dotted and nested": (DOTTED_AND_NESTED, "soil.mudline_strength:"),
}


def lines_named(text: str, needle: str) -> tuple[int, int]:
    if needle == "soil.mudline_strength:":
        return line_of(text, "mudline_strength:"), line_of(text, needle)
    return line_of(text, needle, 1), line_of(text, needle, 2)


def received_by_rclpy(path):
    """Return the flat parameters rcl gives /anchor_predictor from ``path``."""
    context = rclpy.Context()
    rclpy.init(args=["--ros-args", "--params-file", str(path)], context=context,
               signal_handler_options=SignalHandlerOptions.NO)
    try:
        node = rclpy.create_node("anchor_predictor", context=context,
                                 automatically_declare_parameters_from_overrides=True)
        values = {n: p.value for n, p in node.get_parameters_by_prefix("").items()}
        node.destroy_node()
    finally:
        rclpy.shutdown(context=context)
    return {n: list(v) if isinstance(v, array.array) else v for n, v in values.items()}


@pytest.mark.parametrize("case", sorted(CASES))
def test_the_reader_refuses_a_repeat_with_both_lines(case):
    text, needle = CASES[case]
    first, second = lines_named(text, needle)
    with pytest.raises(ParameterError) as caught:
        document_sections(text, "site.yaml")
    message = str(caught.value)
    assert f"lines {first} and {second}" in message, message
    assert "\n" not in message


def test_a_section_nested_and_joined_is_refused_with_both_lines():
    with pytest.raises(ParameterError, match="lines 2 and 4"):
        document_sections(SECTION_NESTED_AND_JOINED, "site.yaml")


def test_rcl_would_merge_the_repeated_block():
    """Why a repeat cannot be read as YAML reads it: rcl keeps both blocks' values."""
    import tempfile
    with tempfile.NamedTemporaryFile("w", suffix=".yaml") as handle:
        handle.write(BLOCK_TWICE)
        handle.flush()
        held = received_by_rclpy(handle.name)
    assert held["soil.mudline_strength"] == 5000.0
    assert held["soil.strength_gradient"] == 1500.0


@pytest.mark.parametrize("case", sorted(CASES))
def test_anchor_predict_refuses_a_repeat(tmp_path, case):
    text, needle = CASES[case]
    path = tmp_path / "site.yaml"
    path.write_text(text)
    first, second = lines_named(text, needle)
    done = run_main(predict_cli.main, "anchor-predict",
                    ["--params-file", path, "--impact-speed", "10", "--json"])
    assert done.returncode == 2, (done.stdout, done.stderr)
    assert f"lines {first} and {second}" in done.stderr, done.stderr
    with pytest.raises(json.JSONDecodeError):
        json.loads(done.stdout)


@pytest.mark.parametrize("case", ["block twice", "section twice"])
def test_the_node_refuses_a_repeat_with_one_fatal_line(tmp_path, case):
    text, needle = CASES[case]
    path = tmp_path / "site.yaml"
    path.write_text(text)
    first, second = lines_named(text, needle)
    proc = NodeProcess(tmp_path / "node.log", "-r", "__ns:=/dup", params_file=path)
    try:
        code = proc.process.wait(20.0)
    finally:
        proc.stop()
    output = proc.output()
    fatal = [line for line in output.splitlines() if "FATAL" in line]
    assert code == 2, output
    assert len(fatal) == 1 and f"lines {first} and {second}" in fatal[0], output
    assert "Traceback" not in output
