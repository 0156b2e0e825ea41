"""Output paths checked before a run starts: writable, regular, and never one of its inputs.

A run may take minutes before it writes its log, HTML or state; a path that cannot be written
must fail at once (one line, exit 2), not after the work, and an output must never overwrite
the world, the rulebook or the state it was given.
"""

from __future__ import annotations

import os
import stat
from collections.abc import Mapping
from pathlib import Path

from rex_bt.errors import RexError

PathArg = str | os.PathLike[str] | None


class OutputPathError(RexError):
    """An output path cannot be written, or would overwrite an input."""


def _same_file(a: Path, b: Path) -> bool:
    try:
        return a.resolve() == b.resolve() or (a.exists() and b.exists() and a.samefile(b))
    except OSError:
        return False


def check_output_file(option: str, path: PathArg) -> Path | None:
    """`path` as a Path when it can be written as a regular file; else OutputPathError.

    Args:
        option: the option's name, for the message.
        path: the path given (None or empty: no output).

    Returns:
        The path, or None when none was given.

    Raises:
        OutputPathError: a folder, an unwritable place, or a special file.
    """
    if path is None:
        return None
    target = Path(path)
    if str(path) == "":
        raise OutputPathError(f"{option}: expected a file name, found an empty path")
    try:
        info = target.stat()
    except FileNotFoundError:
        info = None
    except OSError as err:
        raise OutputPathError(f"{option} {path}: cannot use it: {err.strerror}") from err
    if info is not None:
        if stat.S_ISDIR(info.st_mode):
            raise OutputPathError(f"{option} {path}: expected a file name, found a directory")
        if not stat.S_ISREG(info.st_mode):
            raise OutputPathError(f"{option} {path}: expected a regular file, found a special "
                                  "file (device, FIFO or socket)")
        if not os.access(target, os.W_OK):
            raise OutputPathError(f"{option} {path}: the file is not writable")
    folder = target.resolve().parent
    if not folder.is_dir():
        raise OutputPathError(f"{option} {path}: the folder {folder} does not exist")
    if not os.access(folder, os.W_OK | os.X_OK):
        raise OutputPathError(f"{option} {path}: the folder {folder} is not writable")
    return target


def check_output_dir(option: str, path: PathArg) -> None:
    """A folder to write into: an existing writable directory, or a new one a writable one holds.

    Args:
        option: the option's name, for the message.
        path: the folder given.

    Raises:
        OutputPathError: not a folder that can be written into or made.
    """
    if path is None:
        return
    target = Path(path)
    if target.exists():
        if not target.is_dir():
            raise OutputPathError(f"{option} {path}: expected a folder, found a file")
        if not os.access(target, os.W_OK | os.X_OK):
            raise OutputPathError(f"{option} {path}: the folder is not writable")
        return
    parent = target.resolve().parent
    while not parent.exists() and parent != parent.parent:
        parent = parent.parent  # the folder is made with its parents
    if not parent.is_dir() or not os.access(parent, os.W_OK | os.X_OK):
        raise OutputPathError(f"{option} {path}: cannot create it: {parent} is not a writable "
                              "folder")


def check_outputs(outputs: Mapping[str, PathArg], inputs: Mapping[str, PathArg]) -> None:
    """Every output writable and distinct, and none the same file as an input (OutputPathError).

    Args:
        outputs: option -> path of each output.
        inputs: the input files the run reads.

    Raises:
        OutputPathError: an output unwritable, two the same, or one an input.
    """
    checked: dict[str, Path] = {}
    for option, path in outputs.items():
        target = check_output_file(option, path)
        if target is None:
            continue
        for name, given in inputs.items():
            if given is not None and str(given) and _same_file(target, Path(given)):
                raise OutputPathError(f"{option} {path}: refusing to overwrite the input "
                                      f"{name} {given}")
        for other, other_path in checked.items():
            if _same_file(target, other_path):
                raise OutputPathError(f"{option} {path}: the same file as {other}")
        checked[option] = target
