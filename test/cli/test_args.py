# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
The tools' arguments: ``--params-file`` overlays, and --help's exit statuses as returned.

Each tool's --help names, for each exit status, the outcomes that give it; every outcome
below is brought about (in-process) and must return the status under which its help
lists it, and every status the help lists must be one the tool returns.
"""

import re

import pytest

from anchor_predictor.cli import calibrate as calibrate_cli
from anchor_predictor.cli import plan as plan_cli
from anchor_predictor.cli import predict as predict_cli
from anchor_predictor.cli import profile as profile_cli
from anchor_predictor.cli import replay as replay_cli
from anchor_predictor.model import load_parameters, predict

from ..helpers import PARAMS_FILE, REPO

SAMPLE_BAG = REPO / "data" / "sample_installation" / "mcap"
TOOLS = {"anchor-predict": predict_cli.main, "anchor-plan": plan_cli.main,
         "anchor-calibrate": calibrate_cli.main, "anchor-profile": profile_cli.main,
         "anchor-replay": replay_cli.main}
PARAMS_FILE_TOOLS = {  # the arguments that make each tool run but for the params file
    "anchor-predict": ["--impact-speed", "10"],
    "anchor-plan": ["--target-depth", "30"],
    "anchor-calibrate": ["--fit", "soil.strength_gradient", "--table", "{table}"],
    "anchor-replay": [str(SAMPLE_BAG), "--csv", "{tmp}/replay.csv"],
}

# tool: [(outcome, arguments, words of the help under the status it must return)]
OUTCOMES = {
    "anchor-predict": [
        ("success", ["--impact-speed", "10", "--json"], "success"),
        ("usage error", ["--impact-speed", "10", "--speed", "2"], "usage error"),
        ("bad parameter file", ["--params-file", "{tmp}/none.yaml", "--impact-speed", "1"],
         "bad parameter file"),
        ("refused start state", ["--impact-speed", "-1"], "refused start state"),
        ("prediction failed", ["--params-file", "{weak}", "--impact-speed", "20"],
         "prediction failed"),
        ("output not written", ["--impact-speed", "10", "--csv", "{table}/x.csv"],
         "could not be written"),
    ],
    "anchor-plan": [
        ("planned", ["--target-depth", "30", "--json"], "planned"),
        ("unreachable", ["--target-depth", "900", "--json"], "not reachable"),
        ("usage error", [], "usage error"),
        ("bad target", ["--target-depth", "-3"], "target"),
        ("bad confidence", ["--target-depth", "30", "--confidence", "1.5"], "confidence"),
        ("bad parameter file", ["--params-file", "{tmp}/none.yaml", "--target-depth", "30"],
         "parameter file"),
    ],
    "anchor-calibrate": [
        ("calibrated", ["--fit", "soil.strength_gradient", "--table", "{table}", "--json"],
         "calibrated"),
        ("usage error", ["--table", "{table}"], "usage error"),
        ("bad table", ["--fit", "soil.strength_gradient", "--table", "{tmp}/none.csv"],
         "table"),
        ("bad fit", ["--fit", "soil.colour", "--table", "{table}"], "fit"),
        ("bad parameter file", ["--params-file", "{tmp}/none.yaml", "--fit",
                                "soil.strength_gradient", "--table", "{table}"],
         "parameter file"),
        ("output not written", ["--fit", "soil.strength_gradient", "--table", "{table}",
                                "--out", "{table}/site.yaml"], "output not written"),
    ],
    "anchor-profile": [
        ("success", ["--csv", "{profile}"], "success"),
        ("usage error", ["--csv", "{profile}", "--max-points", "1"], "usage error"),
        ("bad input", ["--csv", "{tmp}/none.csv"], "bad input"),
        ("output not written", ["--csv", "{profile}", "-o", "{table}/x.yaml"],
         "could not be written"),
    ],
    "anchor-replay": [
        ("ok", [str(SAMPLE_BAG), "--csv", "{tmp}/replay.csv"], "ok"),
        ("usage error", [str(SAMPLE_BAG)], "usage error"),
        ("unreadable bag", ["{tmp}/no_bag", "--csv", "{tmp}/replay.csv"], "unreadable bag"),
        ("bad parameters", [str(SAMPLE_BAG), "--csv", "{tmp}/replay.csv", "--params-file",
                            "{tmp}/none.yaml"], "bad parameters"),
        ("output not written", [str(SAMPLE_BAG), "--csv", "{table}/replay.csv"],
         "output not written"),
    ],
}


def run(tool, args, capsys):
    """Return the exit status of ``tool`` run in-process on ``args``, stdout and stderr."""
    try:
        status = TOOLS[tool](args)
    except SystemExit as exc:   # argparse
        status = exc.code
    captured = capsys.readouterr()
    return status, captured.out, captured.err


def exit_statuses(help_text: str) -> dict[int, str]:
    """Return {status: what the help says gives it} from a tool's --help."""
    found = re.search(r"exit\s+status:?\s(.*?)(?:\n\s*\n|$)", help_text,
                      re.IGNORECASE | re.DOTALL)
    assert found, "no exit status in --help"
    text = " ".join(found.group(1).split())
    parts = re.split(r"(?:(?<=[\s;,])|^)([0-9]) (?=[a-z(])", text)
    return {int(code): words for code, words in zip(parts[1::2], parts[2::2])}


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("cli_args")
    weak = tmp / "weak.yaml"    # no rest within 1000 m of soil: the prediction fails
    weak.write_text(PARAMS_FILE.read_text() + "/**/anchor_predictor:\n  ros__parameters:\n"
                    "    anchor: {mass: 1.0e7}\n    soil: {strength_gradient: 0.0}\n")
    params = load_parameters(PARAMS_FILE)
    table = tmp / "drops.csv"
    table.write_text("impact_speed_m_s,final_depth_m\n" + "".join(
        f"{u},{predict(params, impact_speed=u).final_depth}\n" for u in (5.0, 15.0, 25.0)))
    profile = tmp / "site.csv"
    profile.write_text("depth (m),strength (kPa)\n0,2\n10,17\n30,47\n")
    return {"tmp": tmp, "weak": weak, "table": table, "profile": profile}


def filled(args, files):
    return [a.format(**files) for a in args]


@pytest.mark.parametrize("tool", sorted(OUTCOMES))
def test_help_lists_each_exit_status_the_tool_returns(tool, files, capsys):
    status, help_text, _ = run(tool, ["--help"], capsys)
    assert status == 0
    statuses = exit_statuses(help_text)
    returned = set()
    for outcome, args, words in OUTCOMES[tool]:
        status, _, err = run(tool, filled(args, files), capsys)
        returned.add(status)
        assert status in statuses, (outcome, status, err)
        assert words in statuses[status], (outcome, status, statuses)
        if status:
            assert "Traceback" not in err and err.strip(), (outcome, err)
    assert set(statuses) == returned, (statuses, returned)


@pytest.mark.parametrize("tool", sorted(PARAMS_FILE_TOOLS))
def test_a_second_params_file_overlays_the_first(tool, files, capsys):
    # Was refused ("given twice"); now the node's overlay: the weak file holds the
    # bundled one and more, so the bundled one under it changes nothing
    # (test_params_overlay.py checks what each tool makes of a real overlay).
    args = filled(PARAMS_FILE_TOOLS[tool], files)
    both = run(tool, ["--params-file", str(PARAMS_FILE), "--params-file",
                      str(files["weak"])] + args, capsys)
    weak = run(tool, ["--params-file", str(files["weak"])] + args, capsys)
    assert both[0] == weak[0]
    assert [out.replace(f"{PARAMS_FILE} + ", "") for out in both[1:]] == list(weak[1:])
    status, _, err = run(tool, ["--params-file", str(PARAMS_FILE)] + args, capsys)
    assert status == 0, err
