# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
A console script's main(argv) run in this process, as the script would run it.

The result is a subprocess.CompletedProcess (exit status, stdout, stderr as text), so
that a test reads it as it reads a subprocess's. ``sys.argv[0]`` is the script's name
(argparse's usage line names it) and the working directory is the repository, as for
the subprocess form. An exception escapes (it fails the test with its traceback,
where the script would have exited 1). A few tests per script still run the installed
console script in a subprocess: those keep the entry points honest.
"""

from __future__ import annotations

import contextlib
import io
import os
import subprocess
import sys
from pathlib import Path
from typing import Callable, Sequence

from .helpers import REPO


def run_main(main: Callable[[Sequence[str]], int | None], prog: str, args: Sequence,
             cwd: Path | None = None) -> subprocess.CompletedProcess:
    """Run ``main(args)`` as the console script ``prog`` would; its status and output."""
    argv = [str(a) for a in args]
    out, err = io.StringIO(), io.StringIO()
    saved = sys.argv
    sys.argv = [prog, *argv]
    # argparse wraps --help to the terminal's width: 80 columns, as for a subprocess
    # whose output is a pipe (unless COLUMNS says otherwise, as it would there).
    env = contextlib.ExitStack()
    if "COLUMNS" not in os.environ:
        os.environ["COLUMNS"] = "80"
        env.callback(os.environ.pop, "COLUMNS", None)
    try:
        with contextlib.chdir(cwd or REPO), contextlib.redirect_stdout(out), \
                contextlib.redirect_stderr(err):
            try:
                code = main(argv)
            except SystemExit as exc:       # argparse's usage errors, --help
                code = exc.code
    finally:
        sys.argv = saved
        env.close()
    if code is None:
        code = 0
    elif not isinstance(code, int):         # sys.exit("message"): printed, status 1
        err.write(f"{code}\n")
        code = 1
    return subprocess.CompletedProcess([prog, *argv], code, out.getvalue(), err.getvalue())
