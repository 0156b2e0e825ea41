"""A command whose report is late: wait for it in steps, and give up on it after a while.

The simulator reports a command the instant its planned time is over; a real arm (or a replay
of another run) may take longer. Past the planned end the supervisor waits in short steps of
simulated time, so a tick still ends, and a report more than `OVERDUE_AFTER_S` late is a fault:
the run halts with the world model and the log kept, and says how late the ground is.
"""

from __future__ import annotations

from rex_bt.errors import GroundError

LATE_STEP_S = 0.5  # while a report is overdue, time passes in steps this long [s]
OVERDUE_AFTER_S = 60.0  # a report this long past the command's planned end is a fault [s]
_EPS_S = 1e-9


def wait_s(budget_s: float, remaining_s: float) -> float:
    """How long to let pass now: the command's planned rest, or a step once it is over.

    Args:
        budget_s: what is left of the tick's time [s].
        remaining_s: the command's planned time still to run; at or below 0 once it is over [s].

    Returns:
        The time to spend [s], never more than the budget.
    """
    return min(budget_s, remaining_s if remaining_s > _EPS_S else LATE_STEP_S)


def check(kind: str, remaining_s: float) -> None:
    """A fault once the report is more than `OVERDUE_AFTER_S` past the planned end.

    Args:
        kind: what is under way ("command"), for the message.
        remaining_s: the planned time still to run; negative: how late the report is [s].

    Raises:
        GroundError: the ground has not reported for too long.
    """
    if -remaining_s > OVERDUE_AFTER_S:
        raise GroundError(f"the ground's report of the {kind} is {-remaining_s:.0f} s overdue "
                          "(past its planned end); the arm is halted")
