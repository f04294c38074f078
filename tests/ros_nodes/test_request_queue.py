"""The worker hand-over, without ROS."""
import threading
import time

import pytest

from t2g_ros.request_queue import LatestSlot, LatestWinsQueue, receipt_time


def test_latest_wins_drops_the_oldest_pending():
    q = LatestWinsQueue(2)
    assert q.put("a") == [] and q.put("b") == []
    assert q.put("c") == ["a"]
    assert len(q) == 2
    assert q.get() == "b" and q.get() == "c"
    assert q.get(timeout=0.01) is None


def test_resize_returns_what_no_longer_fits():
    q = LatestWinsQueue(3)
    for item in "abc":
        q.put(item)
    assert q.resize(1) == ["a", "b"]
    assert q.put("d") == ["c"]
    with pytest.raises(ValueError):
        q.resize(0)


def test_close_wakes_a_blocked_worker():
    q = LatestWinsQueue(1)
    got = []
    worker = threading.Thread(target=lambda: got.append(q.get()))
    worker.start()
    deadline = time.monotonic() + 5.0
    while not q._cond._waiters:  # until the worker waits inside get()
        assert time.monotonic() < deadline, "the worker never blocked in get()"
        time.sleep(0.005)
    assert q.close() == []
    worker.join(2.0)
    assert not worker.is_alive() and got == [None]


def test_get_waits_for_a_put_from_another_thread():
    q = LatestWinsQueue(1)
    threading.Timer(0.05, q.put, args=("x",)).start()
    assert q.get(timeout=2.0) == "x"


def test_slot_returns_fresh_values_at_once_and_waits_for_newer():
    slot = LatestSlot()
    assert slot.latest() == (None, float("-inf"))
    start = time.monotonic()
    assert slot.wait_newer(start - 1.0, start + 0.05) is None  # nothing yet: times out
    assert time.monotonic() - start >= 0.05
    slot.put("old")
    _, received = slot.latest()
    assert slot.wait_newer(received - 0.1, time.monotonic()) == "old"  # fresh enough: no wait
    later = time.monotonic()
    threading.Timer(0.05, slot.put, args=("new",)).start()
    assert slot.wait_newer(later, later + 2.0) == "new"
    assert slot.wait_newer(time.monotonic() + 10, time.monotonic() + 0.02) is None


def test_slot_close_wakes_waiters():
    slot = LatestSlot()
    threading.Timer(0.05, slot.close).start()
    start = time.monotonic()
    assert slot.wait_newer(start, start + 5.0) is None
    assert time.monotonic() - start < 2.0


def test_receipt_time_is_when_the_middleware_got_the_message():
    now = time.monotonic()
    assert abs(receipt_time({"received_timestamp": time.time_ns() - 1_500_000_000}) - (now - 1.5)) < 0.05
    assert abs(receipt_time(None) - now) < 0.05 and abs(receipt_time({"received_timestamp": 0}) - now) < 0.05
    assert abs(receipt_time({"received_timestamp": time.time_ns() - 3600 * 10**9}) - (now - 5.0)) < 0.05  # clock step
    assert abs(receipt_time({"received_timestamp": time.time_ns() + 10**9}) - now) < 0.05  # stamped ahead


def test_a_slot_keeps_the_receipt_time_it_is_given():
    slot = LatestSlot()
    slot.put("cloud", received=time.monotonic() - 3.0)
    assert slot.wait_newer(time.monotonic() - 2.0, time.monotonic() + 0.05) is None  # older than 2 s
    assert slot.wait_newer(time.monotonic() - 4.0, time.monotonic() + 0.05) == "cloud"
