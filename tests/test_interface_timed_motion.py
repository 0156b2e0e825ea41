"""Tests for rex_bt.interface.TimedMotion.deferred: samples made when read, the same motion."""

from __future__ import annotations

import copy
import pickle

import pytest

from rex_bt.interface import Samples, TimedMotion
from rex_bt.run.state_codec import encode_graph

TIMES = (0.0, 0.5, 1.0)
Q = ((0.1, 0.2), (0.3, 0.4), (0.5, 0.6))


def _deferred(calls: list[int]) -> TimedMotion:
    def make() -> Samples:
        calls.append(1)
        return TIMES, Q
    return TimedMotion.deferred("primary", 1.0, make)


def test_samples_are_made_once_when_first_read() -> None:
    """Nothing is sampled until times_s or q is read, and then only once."""
    calls: list[int] = []
    motion = _deferred(calls)
    assert calls == []
    assert motion.q == Q and motion.times_s == TIMES and motion.q[-1] == Q[-1]
    assert calls == [1]


def test_a_deferred_motion_is_the_eager_one() -> None:
    """Equality, hash, repr, pickling, copies and the state file see the same four fields."""
    eager = TimedMotion("primary", 1.0, TIMES, Q)
    assert _deferred([]) == eager and hash(_deferred([])) == hash(eager)
    assert repr(_deferred([])) == repr(eager)
    assert pickle.loads(pickle.dumps(_deferred([]))) == eager
    assert copy.deepcopy(_deferred([])) == eager
    assert encode_graph(_deferred([])) == encode_graph(eager)
    assert vars(pickle.loads(pickle.dumps(_deferred([])))) == vars(eager)


def test_with_duration_stays_deferred_and_shares_the_samples() -> None:
    """The published copy (rounded duration) samples nothing until read, then reads the same."""
    calls: list[int] = []
    motion = _deferred(calls)
    published = motion.with_duration(1.0)
    assert calls == []
    assert published.q is motion.q and calls == [1]
    assert TimedMotion("s", 2.0, TIMES, Q).with_duration(1.5) == TimedMotion("s", 1.5, TIMES, Q)


def test_other_missing_attributes_still_raise() -> None:
    """Only the two sample fields are deferred: any other name is an AttributeError."""
    with pytest.raises(AttributeError, match="no attribute 'speed'"):
        _deferred([]).speed  # type: ignore[attr-defined]  # noqa: B018
