"""A listener that raises is detached and named; the run goes on to the same result."""

from __future__ import annotations

from functools import cache
from typing import Any

import pytest

from rex_bt.record.event_kinds import CommandEvent, ListenerFailedEvent, TreeEvent
from rex_bt.record.events import AttachingListener, Event, EventBus
from rex_bt.run.config import RunConfig
from rex_bt.run.runner import PAPER_EXAMPLE, run_world


class BrokenViewer:
    """Raises on the first `command` event (a viewer bug), counting every call it gets."""

    def __init__(self) -> None:
        self.calls = 0

    def __call__(self, event: Event) -> None:
        """Count the event; fail on a command."""
        self.calls += 1
        if isinstance(event.payload, CommandEvent):
            raise ValueError("the viewer cannot draw this command")


class BrokenAttach:
    """Raises in `attach`, before the first tick."""

    def __init__(self) -> None:
        self.calls = 0

    def __call__(self, event: Event) -> None:
        """Count the event."""
        self.calls += 1

    def attach(self, **_: Any) -> None:
        """Fail to draw the scene."""
        raise RuntimeError("no scene")


@cache
def plain_result() -> dict[str, Any]:
    """The paper example's result without any listener."""
    return run_world(PAPER_EXAMPLE).as_json()


def test_a_listener_raising_on_a_command_never_halts_the_run(
        capsys: pytest.CaptureFixture[str]) -> None:
    """Same result JSON as without it; detached after its one failure; stderr and an event tell."""
    broken, no_scene, events = BrokenViewer(), BrokenAttach(), []
    result = run_world(PAPER_EXAMPLE, RunConfig(strict=True),
                       listeners=[no_scene, broken, events.append])
    assert result.as_json() == plain_result()
    first_command = next(i for i, e in enumerate(events) if e.kind == "command")
    assert broken.calls == first_command + 1  # every event up to that command, then none
    assert no_scene.calls == 0  # detached at attach, before any event
    failed = [e.payload for e in events if isinstance(e.payload, ListenerFailedEvent)]
    assert [(f.listener, f.error) for f in failed] == [("BrokenAttach", "RuntimeError"),
                                                      ("BrokenViewer", "ValueError")]
    err = capsys.readouterr().err
    assert "listener BrokenViewer raised ValueError: the viewer cannot draw this command" in err
    assert "listener BrokenAttach raised RuntimeError: no scene" in err


def test_the_bus_isolates_and_keeps_the_others() -> None:
    """The others get every event, the failure notice after it; the bus lists who is left."""
    bus, seen = EventBus(), []

    def boom(event: Event) -> None:
        raise KeyError(event.kind)

    bus.subscribe(boom)
    bus.subscribe(seen.append)
    bus.publish(TreeEvent("Start", "REX"))
    bus.publish(TreeEvent("Preplan", "REX"))
    assert [e.kind for e in seen] == ["tree", "listener_failed", "tree"]
    assert bus.listeners == (seen.append,)
    assert isinstance(BrokenAttach(), AttachingListener)
    assert not isinstance(BrokenViewer(), AttachingListener)
