"""ROS_DOMAIN_ID claiming: one lock file per domain id, so that concurrent test runs,
demos and benchmarks on one machine never share a domain.

No rclpy import (nor anything that imports it): test/conftest.py uses this before rclpy
loads, since the domain id must be in the environment by then. A claim is an open
file holding an exclusive ``flock``; it lasts until the file is closed or the process
ends, so a crashed run never leaves a domain taken.
"""

from __future__ import annotations

import fcntl
import tempfile
from pathlib import Path
from typing import Iterable, TextIO

LOCK_DIR = Path(tempfile.gettempdir()) / "anchor_predictor_test_domains"
# The ids handed out: the tests use all of them, the demo 101..200.
FIRST, LAST = 1, 200


def domain_rotation(start: int, step: int = 1, first: int = FIRST,
                    last: int = LAST) -> list[int]:
    """Every id in [first, last] once, from ``start`` on in steps of ``step`` (coprime
    with the number of ids), wrapping around."""
    count = last - first + 1
    return [first + (start - first + k * step) % count for k in range(count)]


def claim_domain(candidates: Iterable[int]) -> tuple[int, TextIO]:
    """(domain id, open lock file): the first of ``candidates`` no other claim holds.
    Close the file to give the domain back. RuntimeError if all are taken."""
    LOCK_DIR.mkdir(exist_ok=True)
    for domain in candidates:
        handle = open(LOCK_DIR / f"{domain}.lock", "w")
        try:
            fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            handle.close()
            continue
        return domain, handle
    raise RuntimeError(f"no free ROS_DOMAIN_ID (all claimed in {LOCK_DIR})")
