"""Ideal sensor noise: every face within the reported 3 sigma both ways, and unbiased on average."""

from __future__ import annotations

import numpy as np
from sim_fixtures import FT, IN, pipe_along_x

from rex_bt.interface import ScanCommand
from rex_bt.sim.sensors import NOISE_CLIP_SIGMA, detect
from rex_bt.world.geometry import Cuboid
from rex_bt.world.scenario_types import SensorSpec

RADAR = SensorSpec("radar", max_range_m=2.5, accuracy_m=0.03, min_size_at_1m_m=0.03)
# A thick pipe wholly under the scanned footprint, so no face is clipped or collapsed.
PIPE = pipe_along_x("target", "target", "steel", 2.5 * FT, 3 * FT, side_m=12 * IN,
                    length_m=4 * FT)
DOMAIN = Cuboid((-0.5, -0.5, -1.5), (2.0, 2.0, 0.0))
SEEDS = range(1000)  # about 3 faces in 1000 pass 3 sigma each way before the clip


def _face_errors_over_seeds() -> tuple[np.ndarray, np.ndarray]:
    """Each seed's six face errors (reported minus true, lo then hi) [m] and its uncertainty."""
    truth = np.array([*PIPE.bounds.lo, *PIPE.bounds.hi])
    command = ScanCommand(DOMAIN, ("radar",), 0.1, duration_s=1.0)
    errors, uncertainty = [], []
    for seed in SEEDS:
        (d,) = detect((PIPE,), (RADAR,), command, seed)
        errors.append(np.array([*d.bounds.lo, *d.bounds.hi]) - truth)
        uncertainty.append(d.uncertainty_m)
    return np.array(errors), np.array(uncertainty)


def test_every_face_lies_within_the_uncertainty_both_ways_and_is_unbiased() -> None:
    """No face is farther than the uncertainty (3 sigma) out or in; the mean error is near zero.

    Some faces sit at the bound; averaged over seeds each face's error is under a quarter of
    sigma. One test computes the readings once: a cache would keep them from a process's first run.
    """
    errors, uncertainty = _face_errors_over_seeds()
    assert np.all(np.abs(errors) <= uncertainty[:, None] + 1e-12)
    # the bound is met both ways: some faces sit at it, where unclipped noise would pass it
    at_bound = np.abs(np.abs(errors) - uncertainty[:, None]) < 1e-12
    assert (at_bound & (errors > 0)).any() and (at_bound & (errors < 0)).any()
    sigma = float(uncertainty.mean()) / NOISE_CLIP_SIGMA
    # the mean of 1000 unit normals has a standard deviation of 0.032: 0.25 is 8 of them
    assert np.all(np.abs(errors.mean(axis=0)) < 0.25 * sigma)
