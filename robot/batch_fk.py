"""Forward kinematics for many configurations at once, in numpy (the clearance culling's FK).

Each joint's 4x4 in its parent is a fixed combination of (1, cos q, sin q, q), so a batch of
configurations is a few large products instead of one pinocchio call per configuration. It agrees
with pinocchio's oMi to rounding (~1e-14); use pinocchio where bit-exact placements matter.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Final

import numpy as np
import pinocchio as pin

from robot.errors import UrdfError


@dataclass(frozen=True, eq=False)
class BatchFk:
    """Batched FK's constant parts: a joint's 4x4 in its parent is sum_k coef_k(q) * basis_k.

    coef = (1, cos q, sin q, q): the placement M times a revolute joint's Rodrigues
    I + s [k]x + (1 - c) [k]x^2 = (I + [k]x^2) + c (-[k]x^2) + s [k]x, or a prismatic joint's
    I + q [axis as translation]; each M-times-basis product is made once, here.
    """

    iq: np.ndarray | None  # (J,) index in q of joints 1..J (J = njoints - 1); None: 0..J-1
    parents: tuple[int, ...]  # each joint's parent (0 = universe)
    basis: np.ndarray  # (J, 4, 16): coef -> the joint's 4x4 in its parent, flattened


_EYE4: Final = np.eye(4)
_AXES: Final = {"X": (1.0, 0.0, 0.0), "Y": (0.0, 1.0, 0.0), "Z": (0.0, 0.0, 1.0)}


def batch_fk(model: pin.Model) -> BatchFk:
    """The model's joints as BatchFk parts (RX/RY/RZ, revolute unaligned, PX/PY/PZ only).

    Args:
        model: the arm's Pinocchio model.

    Returns:
        Its joints' constant parts, made once per arm.

    Raises:
        UrdfError: a joint of another kind than those above.
    """
    basis = np.zeros((model.njoints - 1, 4, 4, 4))
    for i in range(1, model.njoints):
        joint = model.joints[i]
        name = joint.shortname()
        if name == "JointModelRevoluteUnaligned":
            axis, revolute = np.asarray(joint.extract().axis, dtype=float), True
        elif name[-2:-1] in "RP" and name[-1] in _AXES and name[:-2] == "JointModel":
            axis, revolute = np.array(_AXES[name[-1]]), name[-2] == "R"
        else:
            raise UrdfError(f"joint {model.names[i]}: {name} is not supported by batched FK")
        placement = model.jointPlacements[i].homogeneous
        parts = np.zeros((4, 4, 4))  # [1, c, s, q] -> the joint's motion
        if revolute:
            k = np.zeros((4, 4))
            k[:3, :3] = [[0.0, -axis[2], axis[1]], [axis[2], 0.0, -axis[0]],
                         [-axis[1], axis[0], 0.0]]
            parts[0] = np.eye(4) + k @ k
            parts[1] = -(k @ k)
            parts[2] = k
        else:
            parts[0] = np.eye(4)
            parts[3, :3, 3] = axis
        basis[i - 1] = placement @ parts
    iq = [int(model.idx_qs[i]) for i in range(1, model.njoints)]
    return BatchFk(None if iq == list(range(model.nq)) else np.array(iq),
                   tuple(int(model.parents[i]) for i in range(1, model.njoints)),
                   basis.reshape(model.njoints - 1, 4, 16))


def transforms(fk: BatchFk, nq: int, qs: np.ndarray) -> np.ndarray:
    """Every joint frame's placement in the site frame for each configuration, as 4x4 products.

    Args:
        fk: the arm's constant parts (`batch_fk`).
        nq: the model's configuration size.
        qs: configurations, shape (N, nq) or anything that reshapes to it [rad, m].

    Returns:
        Shape (njoints, N, 4, 4), index 0 the universe, joint-major (each joint's N products
        are one call).
    """
    x = np.asarray(qs, dtype=float).reshape(-1, nq).T
    if fk.iq is not None:
        x = x[fk.iq]
    nj, n = x.shape
    coef = np.empty((nj, n, 1, 4))
    coef[..., 0, 0] = 1.0
    np.cos(x, out=coef[..., 0, 1])
    np.sin(x, out=coef[..., 0, 2])
    coef[..., 0, 3] = x
    local = (coef.reshape(nj, n, 4) @ fk.basis).reshape(nj, n, 4, 4)  # each in its parent
    out = np.empty((nj + 1, n, 4, 4))
    out[0] = _EYE4
    for i, parent in enumerate(fk.parents, start=1):
        if parent == 0:
            out[i] = local[i - 1]
        else:
            np.matmul(out[parent], local[i - 1], out=out[i])
    return out
