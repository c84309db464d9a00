"""The fixed-rate clock: integer ticks, exact times, an accumulator without drift."""

import pytest

from varteng import Clock, VartengError


def test_time_is_tick_over_rate_exactly():
    c = Clock(60)
    c.step(7)
    assert c.tick == 7
    assert c.time == 7 / 60


def test_advance_accumulates_fractions_of_a_tick():
    c = Clock(60)
    assert c.advance(0.5 / 60) == 0
    assert c.tick == 0
    assert c.advance(0.5 / 60) == 1
    assert c.advance(2.25 / 60) == 2
    assert c.advance(0.75 / 60) == 1
    assert c.tick == 4


def test_no_drift_over_an_hour_of_frames():
    # 216,000 ticks at 60 Hz: an hour of 1/60 s real frames ends at exactly tick 216000
    c = Clock(60)
    for _ in range(216_000):
        c.advance(1 / 60)
    assert c.tick == 216_000
    assert c.time == 3600.0


def test_no_drift_with_uneven_frames():
    # frames of 1/144 s on a 60 Hz clock: the count follows the real time, never a float sum
    c = Clock(60)
    for _ in range(144 * 100):
        c.advance(1 / 144)
    assert c.tick == 6000


def test_replay_identical():
    a, b = Clock(50), Clock(50)
    frames = [0.013, 0.021, 0.0, 0.017, 0.05, 0.003] * 1000
    ta = [a.advance(f) for f in frames]
    tb = [b.advance(f) for f in frames]
    assert ta == tb and a.tick == b.tick


@pytest.mark.parametrize("bad", [0, -1, float("nan"), float("inf")])
def test_bad_rate(bad):
    with pytest.raises(VartengError):
        Clock(bad)


def test_bad_advance():
    c = Clock(60)
    with pytest.raises(VartengError):
        c.advance(-0.1)
    with pytest.raises(VartengError):
        c.advance(float("nan"))
    assert c.tick == 0
