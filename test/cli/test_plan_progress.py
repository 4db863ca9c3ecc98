# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
anchor-plan shows a long plan's progress on a terminal, and only there (issue 31, item 11).

A terminal (stderr a tty) gets one status line, rewritten in place, once the plan has
taken PROGRESS_AFTER_S (set to 0 here, so that a short plan shows it), and cleared at
the end; a pipe gets the plan's output only.
"""

from __future__ import annotations

import io

from anchor_predictor.cli import plan as plan_cli

from ..cli_run import run_main
from ..helpers import REPO

UNCERTAIN = REPO / "config" / "scenarios" / "figure3_uncertain.yaml"


class Terminal(io.StringIO):
    def isatty(self):
        return True


def test_a_terminal_sees_the_plan_under_way_and_a_pipe_does_not(monkeypatch):
    monkeypatch.setattr(plan_cli, "PROGRESS_AFTER_S", 0.0)
    monkeypatch.setattr(plan_cli, "PROGRESS_EVERY_S", 0.01)
    args = ["--params-file", UNCERTAIN, "--target-depth", "35", "--confidence", "0.9"]
    piped = run_main(plan_cli.main, "anchor-plan", args)
    assert piped.returncode == 0 and piped.stderr == ""
    terminal = Terminal()
    monkeypatch.setattr("sys.stderr", terminal)
    code = plan_cli.main([str(a) for a in args])
    assert code == 0
    shown = terminal.getvalue()
    assert "\ranchor-plan: planning (" in shown and "evaluations" in shown
    assert shown.endswith("\r\033[K")       # cleared before the plan is printed
