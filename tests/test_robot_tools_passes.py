"""Tests for robot.tools.passes: the serpentine order and the x-y exchange keep the same work."""

from __future__ import annotations

import itertools

import pytest

from robot.clearance import Box
from robot.tools import secondary
from robot.tools.passes import PassPlan, serpentine, transposed

VOLUME = Box((0.0, 0.0, -0.6), (0.9, 0.6, 0.0), "v")
ELEMENT = (0.3, 0.3, 0.2)


def _boxes(plans: list[PassPlan]) -> set[tuple[tuple[float, ...], tuple[float, ...]]]:
    return {(tuple(round(v, 9) for v in p.swept.lo), tuple(round(v, 9) for v in p.swept.hi))
            for p in plans}


def test_serpentine_works_the_same_passes_layer_by_layer() -> None:
    """Every pass is kept, layers still go top-down, and each layer's passes stay together."""
    plans = secondary.plan_passes(VOLUME, "down", ELEMENT)
    ordered = serpentine(plans)
    assert _boxes(ordered) == _boxes(plans) and len(ordered) == len(plans)
    floors = [p.swept.lo[2] for p in ordered]
    assert floors == sorted(floors, reverse=True)


def test_each_serpentine_layer_starts_where_the_one_above_ended() -> None:
    """The first target of every layer is, in plan, the last target of the layer above it."""
    ordered = serpentine(secondary.plan_passes(VOLUME, "down", ELEMENT))
    layers: dict[float, list[PassPlan]] = {}
    for p in ordered:
        layers.setdefault(p.swept.lo[2], []).append(p)
    stack = list(layers.values())
    assert len(stack) == 3
    for above, below in itertools.pairwise(stack):
        end, start = above[-1].targets[-1].position_m, below[0].targets[0].position_m
        assert start[:2] == pytest.approx(end[:2])


def test_the_forward_order_crosses_back_between_layers() -> None:
    """Without serpentine the next layer starts at the first corner again (what it saves)."""
    plans = secondary.plan_passes(VOLUME, "down", ELEMENT)
    per_layer = len(plans) // 3
    end, start = plans[per_layer - 1].targets[-1].position_m, plans[per_layer].targets[0].position_m
    assert start[:2] != pytest.approx(end[:2])


def test_transposed_exchanges_x_and_y_and_twice_is_the_identity() -> None:
    """Boxes, points, axes and slides change x for y; exchanging twice gives the passes back."""
    plans = secondary.plan_passes(VOLUME, "-y", ELEMENT)
    once = transposed(plans)
    assert once[0].swept.lo == (plans[0].swept.lo[1], plans[0].swept.lo[0], plans[0].swept.lo[2])
    assert once[0].targets[0].axis == (-1.0, 0.0, 0.0)
    assert transposed(once) == plans
