# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
The life of this package's ROS processes: stop signals, init and spinning.

The life of this package's ROS processes: stop signals caught as a flag from the very
start, rclpy initialised without its own handlers, and spinning until stopped.

Importing this module loads no rclpy: the node installs the handlers before rclpy,
numpy and scipy load (0.7-1.1 s measured, most of its start-up), so that a SIGINT or
SIGTERM arriving meanwhile also ends it with status 0 and no traceback. While it is still
loading (``early``: before :func:`init_with_stop_signals`) nothing of ROS exists yet, so
a signal ends the process at once instead of after the loading and the start it would
otherwise wait for (issue 9, defect 13: that took 0.7-1.7 s).
"""

from __future__ import annotations

import os
import signal
import sys
import threading

# Set by SIGINT/SIGTERM once the handlers are installed.
STOP = threading.Event()
# True while the process only loads modules (no rclpy context, no DDS entity yet).
_loading = False


def _on_stop_signal(signum, frame):
    if _loading:
        os._exit(0)   # nothing to clean up or flush yet: end now, status 0
    STOP.set()


def install_stop_handlers(early: bool = False) -> threading.Event:
    """
    Install SIGINT and SIGTERM handlers that set :data:`STOP`; return it.

    SIGINT and SIGTERM set :data:`STOP` from now on (instead of raising
    KeyboardInterrupt, which may land anywhere, even in a finalizer, and print a
    traceback); returns it. ``early``: the process is still loading, and a signal ends
    it at once (status 0) until :func:`init_with_stop_signals`.
    """
    global _loading
    _loading = early
    signal.signal(signal.SIGINT, _on_stop_signal)
    signal.signal(signal.SIGTERM, _on_stop_signal)
    return STOP


def init_with_stop_signals(args: list[str] | None) -> threading.Event:
    """
    rclpy.init without rclpy's signal handlers; SIGINT and SIGTERM set the returned event instead.

    Spin with :func:`spin_until`.
    """
    import rclpy
    from rclpy.signals import SignalHandlerOptions

    install_stop_handlers()
    rclpy.init(args=sys.argv if args is None else args,
               signal_handler_options=SignalHandlerOptions.NO)
    return STOP


def spin_until(executor, stop: threading.Event, done=lambda: False,
               period: float = 0.05) -> None:
    """
    Spin until a stop signal, ``done()`` or an external shutdown.

    Spin until a stop signal, ``done()`` or an external shutdown; a signal is seen
    within ``period`` s.
    """
    while not stop.is_set() and not done() and executor.context.ok():
        executor.spin_once(timeout_sec=period)
