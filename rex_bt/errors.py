"""The supervisor's exception family: every failure a user can cause is one of these."""

from __future__ import annotations

import os
import unicodedata

STRICT_ENV = "REX_STRICT"  # 1: an error that is not the project's own propagates (tests, --strict)


# Characters a terminal acts on or reorders rather than shows: C0/C1 controls and DEL (Cc), and
# the format characters (Cf) that include the bidi overrides U+202A-U+202E and U+2066-U+2069,
# plus the line and paragraph separators.
_HIDDEN_CATEGORIES = frozenset({"Cc", "Cf", "Zl", "Zp"})


def printable(text: str) -> str:
    """Return `text` with every control, bidi or invisible format character escaped.

    A name from a file or the command line is echoed in errors: a NUL as `x00` and U+202E as
    `u202e`, each after a backslash, show what is there instead of acting on the terminal.
    Tab, newline and the like are escaped too: an error is one line.
    """
    if text.isprintable():  # the common case, fast: no Cc, Cf, Zl, Zp (nor other separators)
        return text
    out = []
    for char in text:
        code = ord(char)
        if unicodedata.category(char) in _HIDDEN_CATEGORIES:
            out.append(f"\\x{code:02x}" if code < 0x100 else f"\\u{code:04x}" if code < 0x10000
                       else f"\\U{code:08x}")
        else:
            out.append(char)
    return "".join(out)


class RexError(Exception):
    """Base of every error the `rex` command reports as one sentence."""


class WorldFileError(RexError):
    """A world file is malformed; the message names the file, the field and what was expected."""

    def __init__(self, path: str, field: str, expected: str, found: str, line: int | None = None):
        self.path = path
        self.field = field
        self.expected = expected
        self.found = found
        self.line = line
        where = f"{path}:{line}" if line is not None else path
        super().__init__(f"{where}: {field}: expected {expected}, found {found}")


class RulebookError(RexError):
    """A rulebook file is malformed or names an unknown rule."""


class GeometryError(RexError, ValueError):
    """A cuboid or conversion was given impossible values."""


class GroundError(RexError):
    """The ground disagrees with the supervisor (the arm is not where it was commanded)."""


def project_errors() -> tuple[type[Exception], ...]:
    """The failures a run may end `halted` on: ours and the robot model's (else: a bug)."""
    from robot.errors import RobotError

    return (RexError, RobotError)


def strict_mode(strict: bool | None = None) -> bool:
    """`strict` if given, else the REX_STRICT environment variable (set, and not 0)."""
    if strict is not None:
        return strict
    return os.environ.get(STRICT_ENV, "") not in ("", "0")
