"""A token stream over preprocessed SIMM lines; every token knows its file and line.

SIMM's readers split on whitespace and compare keywords case-sensitively
(FORMAT_NOTES.md section 1). A few values run to the end of their line
(``name``, ``bone_path``, a bone's optional drawmode): :meth:`Tokens.rest_of_line`
gives those. Errors raised through :meth:`Tokens.error` name the original
file and line of the offending token.
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

from converters.errors import ConversionError, ParseError
from converters.simm.preprocess import Line, Origin

__all__ = ["Token", "Tokens", "BOOLEAN_WORDS"]

# Case matters, as in SIMM's strcmp (FORMAT_NOTES.md section 1).
BOOLEAN_WORDS = {"yes": True, "on": True, "true": True, "no": False, "off": False, "false": False}
_SPACE = re.compile(r"\S+")


@dataclass(frozen=True)
class Token:
    text: str
    origin: Origin
    line_index: int
    end: int
    """offset just past the token in its line"""


class Tokens:
    """Whitespace-separated tokens of ``lines``, read front to back."""

    def __init__(self, lines: list[Line], file: str | Path) -> None:
        self.lines = lines
        self.file = Path(file)
        self._tokens = list(self._split(lines))
        self._position = 0

    @staticmethod
    def _split(lines: list[Line]) -> Iterator[Token]:
        for index, line in enumerate(lines):
            for match in _SPACE.finditer(line.text):
                yield Token(match.group(0), line.origin, index, match.end())

    # --- reading -------------------------------------------------------------

    def peek(self) -> Token | None:
        return self._tokens[self._position] if self._position < len(self._tokens) else None

    def at_end(self) -> bool:
        return self._position >= len(self._tokens)

    def next(self, what: str, after: Token | None = None) -> Token:
        """The next token; ParseError naming ``what`` if the file ends first."""
        token = self.peek()
        if token is None:
            if after is not None:  # name the line that opened what is unfinished, as a block's end is missing
                raise ParseError(
                    after.origin.file,
                    after.origin.element,
                    f"{after.text!r} is unfinished: the file ends where {what} was expected",
                )
            where = self._last_origin()
            raise ParseError(where.file, where.element, f"file ends where {what} was expected")
        self._position += 1
        return token

    def number(self, what: str, after: Token | None = None) -> float:
        token = self.next(what, after)
        return self.to_number(token, what)

    def numbers(self, count: int, what: str, after: Token | None = None) -> tuple[float, ...]:
        return tuple(self.number(what, after) for _ in range(count))

    def to_number(self, token: Token, what: str) -> float:
        try:
            value = float(token.text)
        except ValueError:
            raise self.error(token, f"{what} must be a number, got {token.text!r}") from None
        if not math.isfinite(value):
            raise self.error(token, f"{what} must be finite, got {token.text!r}")
        return value

    def is_number(self) -> bool:
        """Whether the next token reads as a number (it is not consumed)."""
        token = self.peek()
        if token is None:
            return False
        try:
            float(token.text)
        except ValueError:
            return False
        return True

    def flag(self, what: str, after: Token | None = None) -> bool:
        token = self.next(what, after)
        if token.text not in BOOLEAN_WORDS:
            raise self.error(
                token,
                f"{what} must be yes/no, on/off or true/false, got {token.text!r}",
                alternatives=tuple(BOOLEAN_WORDS),
            )
        return BOOLEAN_WORDS[token.text]

    def rest_of_line(self, token: Token) -> str:
        """The text after ``token`` on its line (stripped); the tokens in it are consumed."""
        line = self.lines[token.line_index]
        while (following := self.peek()) is not None and following.line_index == token.line_index:
            self._position += 1
        return line.text[token.end :].strip()

    def until(self, end: str, opened: Token, what: str) -> list[Token]:
        """Tokens up to (not including) the token ``end``, which is consumed.

        Raises ParseError at ``opened`` if the file ends first: an unbalanced block.
        """
        tokens: list[Token] = []
        while (token := self.peek()) is not None:
            self._position += 1
            if token.text == end:
                return tokens
            tokens.append(token)
        raise self.error(opened, f"{what} {opened.text!r} is never closed with {end!r}")

    # --- errors --------------------------------------------------------------

    def error(
        self, token: Token, reason: str, cls: type[ConversionError] = ParseError, alternatives: tuple[str, ...] = ()
    ) -> ConversionError:
        return cls(token.origin.file, token.origin.element, reason, alternatives)

    def _last_origin(self) -> Origin:
        if self.lines:
            return self.lines[-1].origin
        return Origin(self.file, 0)
