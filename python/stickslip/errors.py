"""The exceptions of stickslip."""

from __future__ import annotations

from typing import Optional

__all__ = ["ProblemError", "ProblemFileError", "InfeasibleError"]


class ProblemError(ValueError):
    """Bad input: a problem that does not check, or a bad argument value.

    ``key`` is the dotted key (``"bounds.leg_length"``), the table of a missing key, or the
    argument to blame; ``line`` and ``column`` (from 1) say where in the file: for a missing
    table (``[robot]``, or the ``[bounds]`` that ``optimize`` needs), the start of the file's
    last line with text, where one is added; ``None`` for an argument, which has no place
    in the file. ``path`` is the file's, when it came from one.
    """

    def __init__(
        self,
        message: str,
        key: Optional[str] = None,
        line: Optional[int] = None,
        column: Optional[int] = None,
    ) -> None:
        super().__init__(message)
        self.key = key
        self.line = line
        self.column = column
        self.path: Optional[str] = None


class ProblemFileError(ProblemError):
    """A problem file that cannot be read: missing, unreadable, or not UTF-8 text."""


class InfeasibleError(RuntimeError):
    """No design meets the constraints, so there is nothing to report (a front's anchors)."""
