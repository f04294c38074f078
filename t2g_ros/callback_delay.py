"""How late an executor runs callbacks: a timer that measures its own lateness.

A node that must stay responsive (the grasp node under 30 Hz clouds) reports
the worst delay since its previous status as ``max_callback_delay_ms``.
"""
from __future__ import annotations

import threading
import time

from rclpy.node import Node

PERIOD_S = 0.05


class CallbackDelay:
    """The worst lateness (ms) of a ``period_s`` timer's ticks since the last :meth:`take_ms`.

    Thread-safe: the executor ticks, any thread takes. The first tick only starts
    the clock; a tick that comes early counts as 0.
    """

    def __init__(self, period_s: float = PERIOD_S) -> None:
        self.period_s = period_s
        self._lock = threading.Lock()
        self._worst_s = 0.0
        self._last: float | None = None

    def attach(self, node: Node) -> "CallbackDelay":
        """Tick on a timer of ``node`` (its executor's delays are measured)."""
        node.create_timer(self.period_s, lambda: self.tick(time.monotonic()))
        return self

    def tick(self, now: float) -> None:
        """One timer callback at ``now`` (monotonic s)."""
        with self._lock:
            if self._last is not None:
                self._worst_s = max(self._worst_s, now - self._last - self.period_s)
            self._last = now

    def take_ms(self) -> float:
        """The worst delay in ms since the previous call, and start over."""
        with self._lock:
            worst, self._worst_s = self._worst_s, 0.0
        return worst * 1e3
