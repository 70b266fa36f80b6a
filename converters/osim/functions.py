"""OpenSim function elements (Constant, LinearFunction, splines, ...) to converters.functions."""

from __future__ import annotations

from lxml import etree

from converters import functions as fn
from converters.errors import UnsupportedElement
from converters.osim.xml import Source

__all__ = ["FUNCTION_TAGS", "read_function", "find_function"]

_Element = etree._Element

FUNCTION_TAGS = (
    "Constant",
    "LinearFunction",
    "SimmSpline",
    "NaturalCubicSpline",
    "PiecewiseLinearFunction",
    "MultiplierFunction",
    "PolynomialFunction",
)
# Tags that look like functions but that we do not evaluate: an error, never a silent zero.
_KNOWN_UNSUPPORTED = (
    "GCVSpline",
    "StepFunction",
    "Sine",
    "PiecewiseConstantFunction",
    "MultivariatePolynomialFunction",
)


def find_function(src: Source, owner: _Element, wrapper: str | None = None) -> fn.Function:
    """The single function element under ``owner`` (optionally inside ``<wrapper>``)."""
    parent = owner
    if wrapper is not None and owner.find(wrapper) is not None:
        parent = owner.find(wrapper)
    candidates = [c for c in parent if isinstance(c.tag, str) and _looks_like_function(c.tag)]
    if not candidates:
        raise src.error(owner, "no function element", UnsupportedElement)
    return read_function(src, candidates[0])


def _looks_like_function(tag: str) -> bool:
    return tag in FUNCTION_TAGS or tag in _KNOWN_UNSUPPORTED or tag.endswith(("Function", "Spline"))


def read_function(src: Source, element: _Element) -> fn.Function:
    tag = element.tag
    if tag == "Constant":
        return fn.Constant(src.number(element, "value"))
    if tag == "LinearFunction":
        slope, intercept = src.floats(element, "coefficients", 2)
        return fn.Linear(slope, intercept)
    if tag in ("SimmSpline", "NaturalCubicSpline", "PiecewiseLinearFunction"):
        x = src.floats(element, "x")
        y = src.floats(element, "y")
        if len(x) != len(y) or len(x) < 2:
            raise src.error(element, f"needs at least 2 points and as many x as y, got {len(x)} x and {len(y)} y")
        if any(b <= a for a, b in zip(x, x[1:], strict=False)):
            raise src.error(element, "x values must increase strictly")
        if tag == "PiecewiseLinearFunction":
            return fn.PiecewiseLinear(x, y)
        return fn.CubicSpline(x, y, kind=tag)
    if tag == "MultiplierFunction":
        scale = src.number(element, "scale", default=1.0)
        return fn.Multiplier(find_function(src, element, wrapper="function"), scale)
    if tag == "PolynomialFunction":
        return fn.Polynomial(src.floats(element, "coefficients"))
    raise src.error(element, f"unsupported function <{tag}>", UnsupportedElement)
