"""The executor-delay meter of the grasp node's status (max_callback_delay_ms), fed synthetic tick times."""
import pytest

from t2g_ros.callback_delay import CallbackDelay


def test_worst_lateness_since_the_last_take():
    meter = CallbackDelay(period_s=0.05)
    assert meter.take_ms() == 0.0  # no ticks yet
    for now in (10.0, 10.05, 10.13, 10.18):  # the third tick is 30 ms late
        meter.tick(now)
    assert meter.take_ms() == pytest.approx(30.0)
    assert meter.take_ms() == 0.0  # taken: starts over
    meter.tick(10.40)  # 170 ms late after the tick at 10.18
    assert meter.take_ms() == pytest.approx(170.0)


def test_the_first_tick_only_starts_the_clock_and_early_ticks_count_zero():
    meter = CallbackDelay(period_s=0.05)
    meter.tick(100.0)
    assert meter.take_ms() == 0.0
    meter.tick(100.02)  # 30 ms early
    assert meter.take_ms() == 0.0
