# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
The life of this package's ROS processes: stop signals, init, spinning and shutdown.

Stop signals are caught as a flag from the very start, rclpy is initialised without its
own handlers, and :func:`run` is the one main of the three executables (node, drop
simulator, monitor): init, one node on rclpy's events executor, spin until stopped or
done, close, shut down, an exit status.

Importing this module loads no rclpy: the entry hook (:mod:`.entry`) installs the
handlers before rclpy, numpy and scipy load (0.7-1.1 s measured, most of the start-up),
so that a SIGINT or SIGTERM arriving meanwhile also ends it with status 0 and no
traceback. While it is still loading (``early``: before :func:`init_with_stop_signals`)
nothing of ROS exists yet, so a signal ends the process at once instead of after the
loading and the start it would otherwise wait for (issue 9, defect 13: that took 0.7-1.7 s).
"""

from __future__ import annotations

import os
import signal
import sys
import threading
from typing import Callable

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

    A signal is seen within ``period`` s.
    """
    while not stop.is_set() and not done() and executor.context.ok():
        executor.spin_once(timeout_sec=period)


def _fatal(name: str, exc: BaseException) -> None:
    import rclpy.logging

    text = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
    rclpy.logging.get_logger(name).fatal(text)


def run(name: str, make: Callable, args: list[str] | None = None, *,
        check: Callable[[list[str]], None] = lambda argv: None,
        refusals: tuple[type[Exception], ...] = (),
        done: Callable = lambda node: False,
        status: Callable = lambda node: 0) -> int:
    """
    Run one node process from init to shutdown; return its exit status.

    ``check(argv)`` runs before rclpy.init; ``make()`` builds the node after it; a
    ``refusals`` exception from either, or an error of rclpy.init (RuntimeError, which
    rcl's RCLError is), is one FATAL line of logger ``name`` and status 2. The node spins
    until a stop signal, an external shutdown or ``done(node)``, then is closed (its
    ``close()`` if it has one, else ``destroy_node()``); otherwise the status is
    ``status(node)`` (node None if it was never made).
    """
    import rclpy
    from rclpy.executors import ExternalShutdownException
    from rclpy.experimental import EventsExecutor

    argv = sys.argv if args is None else args
    try:
        check(argv)
        stop = init_with_stop_signals(argv)
    except (RuntimeError,) + refusals as exc:
        _fatal(name, exc)
        return 2
    node, code = None, None
    try:
        node = make()
        # rclpy's C++ events executor: the Python executor's wait-set rebuilding cost
        # ~1 ms of GIL per input at 400 inputs/s (docs/benchmarks.md, node latency).
        executor = EventsExecutor()
        executor.add_node(node)
        spin_until(executor, stop, lambda: done(node))
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except refusals as exc:
        _fatal(name, exc)
        code = 2
    finally:
        # Ending from here on. A stop signal now (the demo stopping a simulator that has
        # just finished, a second Ctrl-C) would kill the teardown: Python puts back the
        # default action of a handler it installed when the interpreter finalizes (exit
        # status -2 seen), but leaves an ignored signal ignored.
        for signum in (signal.SIGINT, signal.SIGTERM):
            signal.signal(signum, signal.SIG_IGN)
        if node is not None:
            getattr(node, "close", node.destroy_node)()
        rclpy.try_shutdown()
    return status(node) if code is None else code
