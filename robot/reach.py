"""Reach: the share of a site each tool can work from the truck, per heading, and where not.

A grid of cell centres is decided with the tool axis along the heading: by the arm's closed-form
reachability (robot.reach_geometry) where that is certain, else by IK in serpentine order, each
solve seeded by the last reached cell. Kinematic reach only: clearance depends on what has been
excavated, which motion planning checks later.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from robot.clearance import Box
from robot.ik import ToolIk
from robot.model import HEADINGS, RexArm
from robot.reach_geometry import ArmChain, Reach, classify, tool_is_on_roll_axis


@dataclass(frozen=True)
class DepthBand:
    """One layer of the grid: its z range [m] and the share of its cells reached."""

    z_lo_m: float
    z_hi_m: float
    share: float
    missed_bounds: Box | None  # bounding box of the missed cells in this band


@dataclass(frozen=True)
class ReachShare:
    """Kinematic reach of one tool along one heading over a site box."""

    tool: str
    heading: str
    share: float  # reached cells / all cells
    cells: int
    resolution_m: float
    bands: tuple[DepthBand, ...]  # top first

    @property
    def missed_bands(self) -> tuple[DepthBand, ...]:
        """Return the bands with any cell out of reach."""
        return tuple(b for b in self.bands if b.share < 1.0)


def _cells(lo: float, hi: float, res: float) -> np.ndarray:
    n = max(1, round((hi - lo) / res))
    return lo + (np.arange(n) + 0.5) * (hi - lo) / n


def _serpentine(xs: np.ndarray, ys: np.ndarray, zs: np.ndarray) -> np.ndarray:
    """Cell centres (N, 3) in solving order: rows along x, alternating, layers top down."""
    kz = np.arange(len(zs))[:, None, None]
    ky = np.arange(len(ys))[None, :, None]
    kx = np.arange(len(xs))[None, None, :]
    iy = np.where(kz % 2 == 0, ky, len(ys) - 1 - ky)  # odd layers walk the rows backwards
    ix = np.where((ky + kz) % 2 == 0, kx, len(xs) - 1 - kx)  # and alternate rows' direction
    shape = (len(zs), len(ys), len(xs))
    return np.stack([np.broadcast_to(xs[ix], shape), np.broadcast_to(ys[iy], shape),
                     np.broadcast_to(zs[kz], shape)], axis=-1).reshape(-1, 3)


def reach_share(arm: RexArm, site: Box, tool: str, heading: str, resolution_m: float = 0.1,
                ik: ToolIk | None = None,
                on_row: Callable[[int], None] | None = None,
                full_ik: bool = False) -> ReachShare:
    """Decide every cell centre of `site` with the tool axis along `heading`.

    The closed form (robot.reach_geometry) decides most cells; IK, seeded by the last reached
    cell in serpentine order, decides the rest. `full_ik` solves IK at every cell instead.
    `on_row(cells)` is called after each row of the grid with the number of cells it decided.

    Args:
        arm: the arm model.
        site: the box whose cells are decided [m].
        tool: the tool.
        heading: one of HEADINGS, the tool axis.
        resolution_m: the cells' side (rounded per axis to fit the site) [m].
        ik: the IK solver for the undecided cells (None: 40 iterations, one restart).
        on_row: called with a row's cell count after each row.
        full_ik: solve IK at every cell (no closed form).

    Returns:
        The share of cells reached, overall and per depth band (top first), and the bounds of
        each band's missed cells.

    Raises:
        KeyError: `heading` is not one of HEADINGS.
        UnknownTool: `tool` is not a registered tool.
    """
    solver = ik or ToolIk(arm, max_iterations=40, restarts=1)
    axis = np.array(HEADINGS[heading])
    xs = _cells(site.lo[0], site.hi[0], resolution_m)
    ys = _cells(site.lo[1], site.hi[1], resolution_m)
    zs = _cells(site.lo[2], site.hi[2], resolution_m)[::-1]
    points = _serpentine(xs, ys, zs)
    chain = None if full_ik or not tool_is_on_roll_axis(arm, tool) else ArmChain.of_arm(arm)
    if chain is None:
        verdict, q_closed = np.full(len(points), Reach.UNDECIDED), np.zeros((len(points), 7))
    else:
        verdict, q_closed = classify(arm, chain, tool, points, axis)
    reached = verdict == Reach.REACHED
    # The IK's seed is the last reached cell before it in solving order, as when every cell
    # was solved: the closed form's configuration or an earlier IK solution, else the stow.
    last_closed = np.maximum.accumulate(np.where(reached, np.arange(len(points)), -1))
    undecided = np.flatnonzero(verdict == Reach.UNDECIDED).tolist()
    last_ik, q_ik = -1, arm.q_stow.copy()
    row = len(xs)
    next_k = 0
    for end in range(row, len(points) + 1, row):
        while next_k < len(undecided) and undecided[next_k] < end:
            k = undecided[next_k]
            next_k += 1
            j = int(last_closed[k])
            seed = q_ik if last_ik > j or j < 0 else q_closed[j]
            res = solver.solve(tool, points[k], axis, seed)
            if res.converged:
                reached[k], last_ik, q_ik = True, k, res.q
        if on_row is not None:
            on_row(row)
    bands = []
    total = 0
    layer = row * len(ys)
    for kz, z in enumerate(zs):
        missed = points[kz * layer:(kz + 1) * layer][~reached[kz * layer:(kz + 1) * layer]]
        n = layer
        total += n - len(missed)
        half = (site.hi[2] - site.lo[2]) / len(zs) / 2
        bounds = None
        if len(missed):
            bounds = Box((float(missed[:, 0].min()), float(missed[:, 1].min()), float(z - half)),
                         (float(missed[:, 0].max()), float(missed[:, 1].max()), float(z + half)),
                         "missed")
        bands.append(DepthBand(float(z - half), float(z + half), 1.0 - len(missed) / n, bounds))
    cells = len(xs) * len(ys) * len(zs)
    return ReachShare(tool, heading, total / cells, cells, resolution_m, tuple(bands))


def reach_table(arm: RexArm, site: Box, resolution_m: float = 0.1) -> list[ReachShare]:
    """Return reach for every tool and heading (the scanner only looks down).

    Args:
        arm: the arm model.
        site: the box whose cells are decided [m].
        resolution_m: the cells' side [m].

    Returns:
        One `ReachShare` per (tool, heading), the tools in the arm's order.
    """
    out = []
    for tool in arm.tool_names:
        for heading in HEADINGS if tool != "scanner" else ("down",):
            out.append(reach_share(arm, site, tool, heading, resolution_m))
    return out


REACH_STEP_M = 0.05  # radial spacing of the IK probes along a bearing [m]


@dataclass(frozen=True)
class ParkingAdvice:
    """Where the truck would have to park for `tool` to reach a point it cannot reach now."""

    tool: str
    beyond_m: float  # how far the point lies beyond the tool's reach [m]
    radius_m: float  # the tool's horizontal reach from the slew axis at the point's depth [m]
    point_xy_m: tuple[float, float]  # the point, in the site frame [m]
    side: str  # the site direction from the point toward the truck, e.g. "-x"

    def sentence(self, what: str) -> str:
        """The advice as the listing says it.

        Args:
            what: the point's name in the sentence, e.g. "target".

        Returns:
            One sentence: how far beyond the reach, and where to park along which side.
        """
        x, y = self.point_xy_m
        return (f"the {what} lies {self.beyond_m:.1f} m beyond the {self.tool}'s reach; park the "
                f"truck within {self.radius_m:.1f} m of ({x:.1f}, {y:.1f}) along {self.side}")


def slew_axis_xy(arm: RexArm) -> np.ndarray:
    """The slew axis's position on the ground, in the site frame [m].

    Args:
        arm: the arm model.

    Returns:
        The axis's (x, y) [m].
    """
    return np.asarray(arm.model.jointPlacements[1].translation[:2], dtype=float)


def reach_radius(arm: RexArm, tool: str, z_m: float, bearing_rad: float,
                 heading: str = "down", ik: ToolIk | None = None) -> float:
    """How far from the slew axis [m] the tool reaches at height `z_m` along a site bearing.

    IK probes step outwards from the axis, each seeded by the last solution; the reach is the
    farthest probe that converged (0 when none did).

    Args:
        arm: the arm model.
        tool: the tool.
        z_m: the height of the probes [m] (negative below ground).
        bearing_rad: the site bearing from the slew axis, from +x toward +y [rad].
        heading: one of HEADINGS, the tool axis.
        ik: the IK solver (None: 40 iterations, one restart).

    Returns:
        The reach [m], a multiple of `REACH_STEP_M`.

    Raises:
        KeyError: `heading` is not one of HEADINGS.
        UnknownTool: `tool` is not a registered tool.
    """
    solver = ik or ToolIk(arm, max_iterations=40, restarts=1)
    axis = np.array(HEADINGS[heading])
    centre = slew_axis_xy(arm)
    direction = np.array([np.cos(bearing_rad), np.sin(bearing_rad)])
    limit = arm.envelope.max_radius_m + arm.tool_reach_from_wrist_m(tool)
    q = arm.q_stow.copy()
    best = 0.0
    for r in np.arange(REACH_STEP_M, limit + REACH_STEP_M, REACH_STEP_M):
        xy = centre + r * direction
        res = solver.solve(tool, np.array([xy[0], xy[1], z_m]), axis, q)
        if res.converged:
            q, best = res.q, float(r)
    return best


def parking_advice(arm: RexArm, tool: str, point_in_site: tuple[float, float, float],
                   heading: str = "down") -> ParkingAdvice | None:
    """Where to park so `tool` reaches `point_in_site`; None when it reaches it from here.

    Args:
        arm: the arm model, on the truck where it stands.
        tool: the tool.
        point_in_site: the point to reach [m].
        heading: one of HEADINGS, the tool axis.

    Returns:
        How far beyond the reach the point is and from which side to approach it, or None.

    Raises:
        KeyError: `heading` is not one of HEADINGS.
        UnknownTool: `tool` is not a registered tool.
    """
    centre = slew_axis_xy(arm)
    offset = np.asarray(point_in_site[:2], dtype=float) - centre
    distance = float(np.hypot(offset[0], offset[1]))
    bearing = float(np.arctan2(offset[1], offset[0]))
    radius = reach_radius(arm, tool, point_in_site[2], bearing, heading)
    if distance <= radius:
        return None
    back = -offset  # from the point toward the truck
    side = (("+x" if back[0] >= 0 else "-x") if abs(back[0]) >= abs(back[1])
            else ("+y" if back[1] >= 0 else "-y"))
    return ParkingAdvice(tool, distance - radius, radius,
                         (float(point_in_site[0]), float(point_in_site[1])), side)
