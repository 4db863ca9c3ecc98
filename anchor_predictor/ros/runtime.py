"""The life of this package's ROS processes: stop signals caught as a flag from the very
start, rclpy initialised without its own handlers, and spinning until stopped.

Importing this module loads no rclpy: the node installs the handlers before rclpy,
numpy and scipy load (~0.5 s), so that a SIGINT or SIGTERM arriving meanwhile also ends
it with status 0 and no traceback.
"""

from __future__ import annotations

import signal
import sys
import threading

# Set by SIGINT/SIGTERM once the handlers are installed.
STOP = threading.Event()


def _on_stop_signal(signum, frame):
    STOP.set()


def install_stop_handlers() -> threading.Event:
    """SIGINT and SIGTERM set :data:`STOP` from now on (instead of raising
    KeyboardInterrupt, which may land anywhere, even in a finalizer, and print a
    traceback); returns it."""
    signal.signal(signal.SIGINT, _on_stop_signal)
    signal.signal(signal.SIGTERM, _on_stop_signal)
    return STOP


def init_with_stop_signals(args: list[str] | None) -> threading.Event:
    """rclpy.init without rclpy's signal handlers; SIGINT and SIGTERM set the returned
    event instead. Spin with :func:`spin_until`."""
    import rclpy
    from rclpy.signals import SignalHandlerOptions

    install_stop_handlers()
    rclpy.init(args=sys.argv if args is None else args,
               signal_handler_options=SignalHandlerOptions.NO)
    return STOP


def spin_until(executor, stop: threading.Event, done=lambda: False,
               period: float = 0.05) -> None:
    """Spin until a stop signal, ``done()`` or an external shutdown; a signal is seen
    within ``period`` s."""
    while not stop.is_set() and not done() and executor.context.ok():
        executor.spin_once(timeout_sec=period)
