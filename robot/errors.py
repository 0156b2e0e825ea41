"""The machine layer's exception family: every failure a caller can cause is a RobotError."""

from __future__ import annotations

from collections.abc import Iterable


class RobotError(Exception):
    """Base of every error raised by `robot`; the message says what to change."""


class FrameNotFound(RobotError, KeyError):  # noqa: N818 (the name the callers know)
    """A frame, link or tool name that the model does not have."""

    def __init__(self, name: str, frames: Iterable[str]):
        self.name = name
        self.frames = tuple(frames)
        super().__init__(f"no frame {name!r}; valid names: {', '.join(self.frames)}")

    def __str__(self) -> str:
        return str(self.args[0])


class UnknownTool(RobotError, ValueError):  # noqa: N818
    """A tool name that is not one of RexArm.tool_names."""

    def __init__(self, name: str, tools: Iterable[str]):
        self.name = name
        super().__init__(f"no tool {name!r}; choose one of: {', '.join(tools)}")


class UnknownHeading(RobotError, ValueError):  # noqa: N818
    """A heading that is not one of the five the tools work along."""

    def __init__(self, heading: str, headings: Iterable[str]):
        super().__init__(f"no heading {heading!r}; choose one of: {', '.join(headings)}")


class ShapeError(RobotError, ValueError):
    """An array of the wrong shape, e.g. a configuration whose length is not nq."""


class UrdfError(RobotError):
    """The URDF file is missing or does not parse."""
