"""AABB culling's squared gaps are numpy's norm of the clamped axis gaps, rooted, bit for bit."""

from __future__ import annotations

import numpy as np

from robot.culling import Candidates, aabb_sq_gaps


def _norm_gaps(glo: np.ndarray, ghi: np.ndarray, blo: np.ndarray, bhi: np.ndarray) -> np.ndarray:
    """The gaps as the culling measured them before: (N, G * B), norm of each clamped gap."""
    gap = np.maximum(blo - ghi[..., None, :], glo[..., None, :] - bhi)
    rows = np.linalg.norm(np.maximum(gap, 0.0), axis=-1)  # (G, N, B)
    return rows.transpose(1, 0, 2).reshape(glo.shape[1], -1)


def _random_boxes(rng: np.random.Generator, shape: tuple[int, ...]) -> tuple[np.ndarray, ...]:
    centre = rng.uniform(-3.0, 3.0, (*shape, 3))
    half = rng.uniform(0.01, 1.0, (*shape, 3))
    return centre - half, centre + half


def test_the_root_of_a_squared_gap_is_the_norm_of_the_clamped_gaps() -> None:
    """Every entry, and each row's smallest, equals the norm form's bits."""
    rng = np.random.default_rng(7)
    for g, n, b in ((9, 140, 3), (1, 1, 1), (11, 7, 12), (4, 300, 1)):
        glo, ghi = _random_boxes(rng, (g, n))
        blo, bhi = _random_boxes(rng, (b,))
        want = _norm_gaps(glo, ghi, blo, bhi)
        sq = aabb_sq_gaps(glo, ghi, blo, bhi)
        assert sq.shape == (n, g * b)
        assert np.array_equal(np.sqrt(sq), want)
        # a row's smallest gap is the root of its smallest square
        assert np.array_equal(np.sqrt(sq.min(axis=1)), want.min(axis=1))


def test_a_sample_measures_its_pairs_in_the_order_of_the_whole_arrays_argsort() -> None:
    """One row rooted and sorted gives that row of the 2-d gaps and argsort, ties included."""
    rng = np.random.default_rng(8)
    glo, ghi = _random_boxes(rng, (9, 60))
    blo, bhi = _random_boxes(rng, (5,))
    # touching boxes give equal (zero) gaps: ties must fall as the 2-d argsort has them
    ghi[:, ::3] += 4.0
    sq = aabb_sq_gaps(glo, ghi, blo, bhi)
    want = _norm_gaps(glo, ghi, blo, bhi)
    assert (want == 0.0).sum() > 10
    cand = Candidates([], sq, [], [])
    orders = np.argsort(want, axis=1)
    for k in range(len(sq)):
        gaps, order = cand.gaps_at(k)
        assert gaps == want[k].tolist()
        assert order == orders[k].tolist()
