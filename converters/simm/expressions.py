"""Arithmetic of SIMM's preprocessor: ``{...}`` brace expressions and ``#if`` conditions.

SIMM's ``acpp`` (a MusculoGraphics-modified GNU cpp) evaluates the text inside
braces as a floating-point expression (``+ - * /``, unary signs, parentheses;
no functions) and prints the result with C's ``%lf``, that is rounded to 6
decimals. ``#if`` takes C's integer conditions; here they are evaluated in
floating point too, with C's comparisons and logic, which agrees for the
integers real files compare. Both are parsed by the one recursive-descent
parser below: nothing is handed to Python's ``eval``.
"""

from __future__ import annotations

import re

__all__ = ["ExpressionError", "evaluate", "format_lf"]

_TOKEN = re.compile(r"\s*(?:(\d+\.?\d*(?:[eE][+-]?\d+)?|\.\d+(?:[eE][+-]?\d+)?)|(&&|\|\||==|!=|<=|>=|[-+*/()<>!%]))")


class ExpressionError(ValueError):
    """The text is not an expression this parser accepts; the message says where."""


def format_lf(value: float) -> str:
    """``value`` as C's ``printf("%lf")`` writes it: fixed point, 6 decimals (acpp's brace output)."""
    return f"{value:f}"


def evaluate(text: str, *, conditional: bool = False) -> float:
    """The value of ``text``.

    ``conditional`` admits ``#if``'s operators too (``! && || == != < > <= >= %``);
    a brace expression takes only ``+ - * /`` and parentheses.

    Raises:
        ExpressionError: an unknown character, a missing operand or parenthesis, or division by zero.
    """
    tokens = _tokenize(text, conditional)
    parser = _Parser(tokens, text)
    value = parser.expression()
    if parser.position != len(tokens):
        raise ExpressionError(f"unexpected {tokens[parser.position]!r} in {text.strip()!r}")
    return value


def _tokenize(text: str, conditional: bool) -> list[str]:
    tokens: list[str] = []
    position = 0
    allowed = set("+-*/()")
    while position < len(text):
        if text[position:].strip() == "":
            break
        match = _TOKEN.match(text, position)
        if match is None:
            raise ExpressionError(f"cannot read {text[position:].strip()!r} in {text.strip()!r}")
        token = match.group(1) or match.group(2)
        if match.group(2) and not conditional and token not in allowed:
            raise ExpressionError(f"operator {token!r} is not arithmetic, in {text.strip()!r}")
        tokens.append(token)
        position = match.end()
    if not tokens:
        raise ExpressionError("empty expression")
    return tokens


class _Parser:
    """Precedence climbing over C's binary operators (lowest first)."""

    _LEVELS: tuple[tuple[str, ...], ...] = (
        ("||",),
        ("&&",),
        ("==", "!="),
        ("<", ">", "<=", ">="),
        ("+", "-"),
        ("*", "/", "%"),
    )

    def __init__(self, tokens: list[str], text: str) -> None:
        self.tokens, self.text, self.position = tokens, text, 0

    def _peek(self) -> str | None:
        return self.tokens[self.position] if self.position < len(self.tokens) else None

    def _take(self) -> str:
        token = self._peek()
        if token is None:
            raise ExpressionError(f"expression ends early: {self.text.strip()!r}")
        self.position += 1
        return token

    def expression(self) -> float:
        return self._binary(0)

    def _binary(self, level: int) -> float:
        if level == len(self._LEVELS):
            return self._unary()
        left = self._binary(level + 1)
        while self._peek() in self._LEVELS[level]:
            operator = self._take()
            right = self._binary(level + 1)
            left = _apply(operator, left, right, self.text)
        return left

    def _unary(self) -> float:
        token = self._take()
        if token == "-":
            return -self._unary()
        if token == "+":
            return self._unary()
        if token == "!":
            return float(self._unary() == 0.0)
        if token == "(":
            value = self._binary(0)  # a brace expression's tokens hold no logic, so level 0 is safe
            if self._take() != ")":
                raise ExpressionError(f"missing ')' in {self.text.strip()!r}")
            return value
        try:
            return float(token)
        except ValueError:
            raise ExpressionError(f"expected a number, got {token!r} in {self.text.strip()!r}") from None


def _apply(operator: str, left: float, right: float, text: str) -> float:
    if operator in ("/", "%") and right == 0.0:
        raise ExpressionError(f"division by zero in {text.strip()!r}")
    table = {
        "+": lambda: left + right,
        "-": lambda: left - right,
        "*": lambda: left * right,
        "/": lambda: left / right,
        "%": lambda: float(int(left) % int(right)),
        "==": lambda: float(left == right),
        "!=": lambda: float(left != right),
        "<": lambda: float(left < right),
        ">": lambda: float(left > right),
        "<=": lambda: float(left <= right),
        ">=": lambda: float(left >= right),
        "&&": lambda: float(left != 0.0 and right != 0.0),
        "||": lambda: float(left != 0.0 or right != 0.0),
    }
    return table[operator]()
