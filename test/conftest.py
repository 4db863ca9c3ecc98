"""Test-wide ROS isolation: loopback discovery only, a ROS_DOMAIN_ID of this test
process's own (locked so that concurrent test runs never share one), logs in a temporary
folder. Set before anything imports rclpy; child processes inherit it."""

import fcntl
import os
import tempfile
from pathlib import Path

os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
os.environ.pop("ROS_STATIC_PEERS", None)
os.environ["ROS_LOG_DIR"] = tempfile.mkdtemp(prefix="anchor_predictor_roslog_")

_LOCK_DIR = Path(tempfile.gettempdir()) / "anchor_predictor_test_domains"
_LOCK_DIR.mkdir(exist_ok=True)
_held = None


def _claim_domain() -> int:
    """Lock the first free domain id in 1..200 for the life of this process."""
    global _held
    start = os.getpid() % 200
    for offset in range(200):
        domain = 1 + (start + offset) % 200
        handle = open(_LOCK_DIR / f"{domain}.lock", "w")
        try:
            fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            handle.close()
            continue
        _held = handle
        return domain
    raise RuntimeError("no free ROS_DOMAIN_ID for the tests")


os.environ["ROS_DOMAIN_ID"] = str(_claim_domain())
