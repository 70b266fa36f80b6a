"""Errors raised while reading a model file or writing MJCF.

Every error names the file, the element (as an XPath-like path such as
``/OpenSimDocument/Model/BodySet/objects/Body[@name='humerus']``, or a line
for text formats) and what is wrong, so a user can find the spot in an
editor.
"""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path

__all__ = ["UpexdynError", "ConversionError", "ParseError", "UnsupportedElement", "ModelError"]


class UpexdynError(Exception):
    """The root of every error a user can cause (a bad file, option or setting) in this project.

    It lives here, in the package with no dependencies of its own, so that
    :class:`ConversionError` can sit under it; :mod:`upexdyn_mj.errors` adds the
    harness's own. The command line catches this class only: anything else is
    a bug and keeps its traceback.
    """


class ConversionError(UpexdynError):
    """A model could not be converted.

    Args:
        file: The model file the problem is in.
        element: Path of the offending element, or ``"line N"``.
        reason: What is wrong, in words.
        alternatives: Valid values, listed in the message where they help.
    """

    def __init__(
        self,
        file: str | Path,
        element: str,
        reason: str,
        alternatives: Iterable[str] = (),
    ) -> None:
        self.file = str(file)
        self.element = element
        self.reason = reason
        self.alternatives = tuple(alternatives)
        message = f"{self.file}: {element}: {reason}"
        if self.alternatives:
            message += f" (valid: {', '.join(self.alternatives)})"
        super().__init__(message)


class ParseError(ConversionError):
    """The file is not well formed, or a value cannot be read."""


class UnsupportedElement(ConversionError):
    """The file is valid but uses an element the converter does not handle."""


class ModelError(ConversionError):
    """The elements are readable but do not make a consistent model."""
