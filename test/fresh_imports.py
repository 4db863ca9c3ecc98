# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
Which of rclpy, rosbags and matplotlib a piece of code loads, run from a clean state.

One helper interpreter per test process, started at the first call: it imports numpy and
the scipy packages the physics modules load at their top (none of the three, asserted),
nothing of anchor_predictor, and then runs each piece of code in a forked child of
itself, so that every piece starts as a fresh interpreter would after those imports.
A fresh interpreter per check costs about a second of start-up and imports; a fork, a
few milliseconds plus what the code itself imports.
"""

import atexit
import json
import subprocess
import sys
import threading

from .helpers import REPO

WATCHED = ("rclpy", "rosbags", "matplotlib")

_SERVER = """
import json, os, sys
import numpy, scipy, scipy.integrate, scipy.interpolate, scipy.optimize, scipy.special
WATCHED = %r
assert not set(WATCHED) & set(sys.modules), sorted(set(WATCHED) & set(sys.modules))
for line in sys.stdin:
    code = json.loads(line)
    read, write = os.pipe()
    pid = os.fork()
    if pid == 0:
        os.close(read)
        # The code's own output must not reach the answers on stdout.
        os.dup2(os.open(os.devnull, os.O_WRONLY), 1)
        try:
            exec(compile(code, '<probe>', 'exec'), {'__name__': '__probe__'})
            text = json.dumps(sorted(m for m in WATCHED if m in sys.modules))
        except BaseException as exc:
            text = json.dumps('failed: ' + repr(exc))
        with os.fdopen(write, 'w') as out:
            out.write(text)
        os._exit(0)
    os.close(write)
    with os.fdopen(read) as pipe:
        answer = pipe.read() or json.dumps('no answer')
    os.waitpid(pid, 0)
    print(answer, flush=True)
""" % (WATCHED,)

_server: list = []
_lock = threading.Lock()


def _start() -> subprocess.Popen:
    proc = subprocess.Popen([sys.executable, "-c", _SERVER], stdin=subprocess.PIPE,
                            stdout=subprocess.PIPE, text=True, cwd=REPO)
    atexit.register(proc.kill)
    return proc


def loaded_by(code: str):
    """
    Run ``code`` in a fresh child; return the WATCHED packages loaded after it (sorted).

    A failure in the code (an exception, an assert) comes back as the text
    ``"failed: <repr of the exception>"`` instead of a list.
    """
    with _lock:
        if not _server or _server[0].poll() is not None:
            _server[:] = [_start()]
        proc = _server[0]
        proc.stdin.write(json.dumps(code) + "\n")
        proc.stdin.flush()
        line = proc.stdout.readline()
    if not line:
        raise RuntimeError(f"the import probe ended (exit {proc.wait()})")
    return json.loads(line)
