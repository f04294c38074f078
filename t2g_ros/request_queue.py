"""Hand-over between ROS callbacks and a worker thread: a latest-wins request queue and a
latest-message slot. Plain threading, no ROS, so callbacks never wait for inference."""
from __future__ import annotations

import threading
import time
from collections import deque
from typing import Generic, TypeVar

T = TypeVar("T")


class LatestWinsQueue(Generic[T]):
    """A bounded FIFO where a new item pushes out the oldest pending one when full.

    :meth:`put` never blocks and returns what it pushed out, so the caller can
    answer those requests ("superseded"). :meth:`get` blocks for the oldest
    pending item, or returns None once the queue is closed.
    """

    def __init__(self, maxsize: int) -> None:
        self._cond = threading.Condition()
        self._items: deque[T] = deque()
        self._maxsize = self._check(maxsize)
        self._closed = False

    @staticmethod
    def _check(maxsize: int) -> int:
        if int(maxsize) < 1:
            raise ValueError(f"queue size must be at least 1, got {maxsize}")
        return int(maxsize)

    def put(self, item: T) -> list[T]:
        """Add ``item``; return the pending items dropped to make room (oldest first)."""
        with self._cond:
            self._items.append(item)
            dropped = self._trim()
            self._cond.notify()
            return dropped

    def resize(self, maxsize: int) -> list[T]:
        """Change the bound; return the oldest pending items that no longer fit."""
        with self._cond:
            self._maxsize = self._check(maxsize)
            return self._trim()

    def _trim(self) -> list[T]:
        dropped = []
        while len(self._items) > self._maxsize:
            dropped.append(self._items.popleft())
        return dropped

    def get(self, timeout: float | None = None) -> T | None:
        """The oldest pending item; None when closed, or after ``timeout`` seconds without one."""
        with self._cond:
            self._cond.wait_for(lambda: self._items or self._closed, timeout)
            if self._closed or not self._items:
                return None
            return self._items.popleft()

    def close(self) -> list[T]:
        """Wake every waiter with None; return the items still pending."""
        with self._cond:
            self._closed = True
            pending = list(self._items)
            self._items.clear()
            self._cond.notify_all()
            return pending

    def __len__(self) -> int:
        with self._cond:
            return len(self._items)


class LatestSlot(Generic[T]):
    """The newest value put, with its receipt time (``time.monotonic()`` seconds)."""

    def __init__(self) -> None:
        self._cond = threading.Condition()
        self._value: T | None = None
        self._received = float("-inf")
        self._closed = False

    def put(self, value: T, received: float | None = None) -> None:
        """Keep ``value``, received at the monotonic time ``received`` (default: now)."""
        with self._cond:
            self._value, self._received = value, time.monotonic() if received is None else received
            self._cond.notify_all()

    def latest(self) -> tuple[T | None, float]:
        """(value or None, receipt time; -inf when nothing came yet)."""
        with self._cond:
            return self._value, self._received

    def wait_newer(self, since: float, until: float) -> T | None:
        """The newest value received at or after ``since``, waiting until the monotonic
        time ``until`` for one; None when none came in time or the slot is closed."""
        with self._cond:
            while not self._closed and self._received < since:
                remaining = until - time.monotonic()
                if remaining <= 0:
                    return None
                self._cond.wait(remaining)
            return None if self._closed else self._value

    def close(self) -> None:
        """Wake every waiter with None."""
        with self._cond:
            self._closed = True
            self._cond.notify_all()


# A DDS receipt stamp further back than this is a clock step, not a late callback.
MAX_CALLBACK_DELAY_S = 5.0


def receipt_time(info: dict | None) -> float:
    """When the middleware received a message, on ``time.monotonic()``'s clock (s), from the
    ``received_timestamp`` (ns, system clock) of rclpy's message info; now when it has none.

    A callback may run seconds after its message arrived (a busy executor): stamping at the
    arrival keeps a cloud that came just before its prompt from looking older than it is.
    """
    stamp = 0 if info is None else int(info.get("received_timestamp", 0) or 0)
    now = time.monotonic()
    if stamp <= 0:
        return now
    late = (time.time_ns() - stamp) / 1e9
    return now - min(max(late, 0.0), MAX_CALLBACK_DELAY_S)
