"""Model disagreement (issue 22, defect 10): the believed target is held to the true target."""

from __future__ import annotations

from rex_bt.run.result import model_disagreement
from rex_bt.world.geometry import Cuboid
from rex_bt.world_model.model import WorldModel
from rex_bt.world_model.objects import KnownObject

FT, IN = 0.3048, 0.0254
SITE = Cuboid((0.0, 0.0, -5 * FT), (5 * FT, 5 * FT, 0.0))


def _pipe(y_m: float, side_m: float) -> Cuboid:
    return Cuboid((0.0, y_m - side_m / 2, -1.1 - side_m / 2), (5 * FT, y_m + side_m / 2,
                                                                 -1.1 + side_m / 2))


def test_the_wrong_pipe_uncovered_reads_as_the_distance_to_the_true_target() -> None:
    """A 2 in service believed to be the main, the main 2 ft away: 2 ft of disagreement, not 0."""
    model = WorldModel(SITE, "gas_main")
    decoy = _pipe(0.45, 2 * IN)
    model.objects["gas_main"] = KnownObject("gas_main", "target", decoy, 0.0127, "exposed",
                                            "exposure")
    model.target_identified = True
    truth = {"gas_main": _pipe(0.45 + 2 * FT, 6 * IN), "service": decoy}
    assert model_disagreement(model, truth) >= 2 * FT - 1e-9


def test_a_right_belief_reads_its_own_error() -> None:
    """The main believed where it is, 0.2 in off: that error, not another object's."""
    model = WorldModel(SITE, "gas_main")
    main = _pipe(0.9, 6 * IN)
    model.objects["gas_main"] = KnownObject("gas_main", "target", main.translated((0, 0.005, 0)),
                                            0.0127, "exposed", "exposure")
    model.target_identified = True
    assert abs(model_disagreement(model, {"gas_main": main}) - 0.005) < 1e-9  # type: ignore[operator]
