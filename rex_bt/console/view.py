"""The console's 3-D view: the viz package's scene drawn live into meshcat, never sleeping.

The console paces the run itself (after each tick), so the view only shows each motion's end.
"""

from __future__ import annotations

import meshcat
import numpy as np

from rex_bt.viz.listener import MotionSamples, SceneListener
from rex_bt.viz.live import LiveSink


class ConsoleView(SceneListener):
    """The scene of `rex_bt.viz`, updated as events arrive; the arm jumps to each motion's end."""

    def __init__(self, vis: meshcat.Visualizer) -> None:
        super().__init__(LiveSink(vis))

    def play(self, motion: MotionSamples) -> None:
        """Show where the motion ends (the run thread must not wait on the drawing)."""
        qs = np.asarray(motion.q)
        if len(qs):
            self.scene.robot_pose(qs[-1], motion.t0_s + motion.duration_s)
