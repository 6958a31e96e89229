"""Warnings attributed to the user's line: the first frame outside the rocking package, however
deep inside it the warning is raised (a fixed stacklevel is right for one entry point only)."""

from __future__ import annotations

import os
import sys
import warnings

_PACKAGE = os.path.dirname(os.path.abspath(__file__)) + os.sep


def warn_the_caller(message: str, category: type[Warning] = RuntimeWarning) -> None:
    """``warnings.warn(message, category)`` at the innermost frame outside the rocking package
    (the caller's own code; the outermost frame if every frame is the package's)."""
    frame = sys._getframe(1)
    level = 2  # the frame that called this function
    while frame.f_back is not None and os.path.abspath(frame.f_code.co_filename).startswith(_PACKAGE):
        frame = frame.f_back
        level += 1
    warnings.warn(message, category, stacklevel=level)
