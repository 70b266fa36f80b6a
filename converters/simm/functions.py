"""SIMM's numbered functions (``f<N>``): reading their blocks and turning them into converters.functions.

A function block is ``begin<kind> fN`` followed by ``(x, y)`` pairs and the
matching end tag (FORMAT_NOTES.md section 3). The joint and muscle files share
one table of functions, and a later definition of a number replaces an earlier
one, as in SIMM ([FN] ``enter_function``).

SIMM functions work in file units: x in the gencoord's unit (degrees for a
rotational gencoord), y in the unit of what they drive (degrees for a joint
rotation). :func:`to_model_function` rescales both axes to the intermediate
model's SI units. Every kind here is equivariant under such a rescaling (a
spline of scaled knots is the scaled spline), so rescaling the knots is exact.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from converters import functions as fn
from converters.errors import ModelError, ParseError
from converters.simm.preprocess import Origin
from converters.simm.tokens import Token, Tokens

__all__ = [
    "SimmFunction",
    "FUNCTION_TAGS",
    "read_function",
    "read_pairs",
    "to_model_function",
    "function_number",
    "resolve",
]

# begin tag -> (kind, end tag). "beginfunction" is the old style, read as a natural cubic spline ([FN]).
FUNCTION_TAGS = {
    "beginfunction": ("natural_cubic", "endfunction"),
    "beginnaturalcubicspline": ("natural_cubic", "endnaturalcubicspline"),
    "beginlinearfunction": ("linear", "endlinearfunction"),
    "beginstepfunction": ("step", "endstepfunction"),
    "begingcvspline": ("gcv", "endgcvspline"),
}
_NUMBER = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"
_PAIR = re.compile(rf"\(\s*({_NUMBER})\s*,\s*({_NUMBER})\s*\)")
_NAME = re.compile(r"f(\d+)$")


@dataclass(frozen=True)
class SimmFunction:
    """One numbered function as written: knots in file units."""

    number: int
    kind: str
    """natural_cubic, linear, step or gcv"""
    x: tuple[float, ...]
    y: tuple[float, ...]
    origin: Origin


def function_number(tokens: Tokens, token: Token, text: str | None = None) -> int:
    """The N of ``fN`` (N >= 0); ParseError naming the token otherwise."""
    match = _NAME.match(text if text is not None else token.text)
    if match is None:
        raise tokens.error(token, f"a function name must be f<number>, got {token.text!r}")
    return int(match.group(1))


def read_pairs(tokens: Tokens, opened: Token, end: str, what: str) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """``(x, y)`` pairs up to the token ``end``; spaces may sit anywhere inside a pair."""
    xs: list[float] = []
    ys: list[float] = []
    buffer, start = "", None
    for token in tokens.until(end, opened, what):
        if start is None:
            start = token
        buffer += token.text
        while ")" in buffer:
            head, _, buffer = buffer.partition(")")
            match = _PAIR.fullmatch(head + ")")
            if match is None:
                assert start is not None
                raise tokens.error(start, f"{what} {opened.text}: expected a pair '(x, y)', got {head + ')'!r}")
            xs.append(float(match.group(1)))
            ys.append(float(match.group(2)))
            start = None if not buffer else token
    if buffer.strip():
        assert start is not None
        raise tokens.error(start, f"{what} {opened.text}: unfinished pair {buffer!r} before {end!r}")
    return tuple(xs), tuple(ys)


def read_function(tokens: Tokens, begin: Token) -> SimmFunction:
    """The function block opened by ``begin`` (one of :data:`FUNCTION_TAGS`)."""
    kind, end = FUNCTION_TAGS[begin.text]
    name = tokens.next("a function name f<number>", begin)
    number = function_number(tokens, name)
    x, y = read_pairs(tokens, name, end, "function")
    if len(x) < 2:
        raise tokens.error(name, f"function {name.text} needs at least 2 points, got {len(x)}")
    if kind == "gcv" and len(x) < 6:
        raise tokens.error(name, f"GCV spline {name.text} needs at least 6 points, got {len(x)}")
    if any(b < a for a, b in zip(x, x[1:], strict=False)):
        raise tokens.error(name, f"function {name.text}: x values must not decrease")
    return SimmFunction(number, kind, x, y, name.origin)


def to_model_function(function: SimmFunction, *, x_scale: float = 1.0, y_scale: float = 1.0) -> fn.Function:
    """``function`` with its x multiplied by ``x_scale`` and y by ``y_scale`` (file units to SI)."""
    x = tuple(v * x_scale for v in function.x)
    y = tuple(v * y_scale for v in function.y)
    if x_scale < 0:
        raise ValueError("x_scale must be positive: it converts units, it does not mirror")
    try:
        if function.kind == "natural_cubic":
            # SIMM's natural cubic is OpenSim's NaturalCubicSpline/SimmSpline (the same algorithm), which
            # extrapolates linearly with the end slopes.
            return fn.CubicSpline(x, y, kind="NaturalCubicSpline")
        if function.kind == "linear":
            return fn.PiecewiseLinear(x, y)
        if function.kind == "step":
            return fn.Step(x, y)
        return fn.QuinticSpline(x, y)
    except ValueError as exc:
        raise ParseError(function.origin.file, function.origin.element, f"function f{function.number}: {exc}") from None


def resolve(functions: dict[int, SimmFunction], number: int, origin: Origin) -> SimmFunction:
    """Function ``number``, used at ``origin``; ModelError if neither file defines it."""
    if number not in functions:
        defined = ", ".join(f"f{n}" for n in sorted(functions)[:20]) + (", ..." if len(functions) > 20 else "")
        raise ModelError(
            origin.file,
            origin.element,
            f"function f{number} is used but defined in neither the joint nor the muscle file"
            + (f" (defined: {defined})" if functions else ""),
        )
    return functions[number]
