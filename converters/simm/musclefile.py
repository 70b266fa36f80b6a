"""Read a SIMM muscle file (``.msl``) into muscle records, with ``defaultmuscle`` inheritance.

As SIMM's ``readmuscles.c`` reads it (FORMAT_NOTES.md section 4): an optional
``begindynamicparameters`` list, a ``defaultmuscle`` whose values every later
muscle starts from (its points are not used), muscles, ligaments and function
blocks. Values stay in file units here (pennation in degrees, conditional
ranges in gencoord units). An unknown keyword is an error naming its line.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field, replace

from converters.simm.functions import FUNCTION_TAGS, SimmFunction, function_number, read_function, read_pairs
from converters.simm.preprocess import Line, Origin
from converters.simm.records import Skipped
from converters.simm.tokens import Token, Tokens

__all__ = ["SimmPoint", "SimmWrapUse", "SimmMuscle", "MuscleFile", "read_muscle_file", "MUSCLE_NUMBERS", "CURVES"]

MUSCLE_NUMBERS = (
    "max_force",
    "optimal_fiber_length",
    "tendon_slack_length",
    "pennation_angle",
    "max_contraction_velocity",
)
# begin tag -> (curve name, end tag); also "<curve name> fN" points at a numbered function.
CURVES = {
    "begintendonforcelengthcurve": ("tendon_force_length_curve", "endtendonforcelengthcurve"),
    "beginactiveforcelengthcurve": ("active_force_length_curve", "endactiveforcelengthcurve"),
    "beginpassiveforcelengthcurve": ("passive_force_length_curve", "endpassiveforcelengthcurve"),
    "beginforcevelocitycurve": ("force_velocity_curve", "endforcevelocitycurve"),
}
_CURVE_NAMES = tuple(name for name, _ in CURVES.values())
# Display and Pipeline-input settings of a muscle, read and not converted (excitations are a run's input).
_MUSCLE_IGNORED_1 = (
    "min_thickness",
    "max_thickness",
    "min_material",
    "max_material",
    "activation",
    "visible",
    "output",
    "excitation_format",
)
_MOVING = re.compile(r"f(\d+)\(([^()\s]+)\)$")
_RANGE = re.compile(r"\(\s*([^,()]+?)\s*,\s*([^,()]+?)\s*\)")


@dataclass(frozen=True)
class SimmPoint:
    """A path point in the frame of ``segment``: each coordinate a number [m] or ``(function, gencoord)``."""

    coordinates: tuple[float | tuple[int, str], ...]
    segment: str
    active_range: tuple[str, float, float] | None
    """(gencoord, lo, hi) in gencoord units"""
    origin: Origin


@dataclass(frozen=True)
class SimmWrapUse:
    name: str
    method: str | None
    point_range: tuple[int, int]
    origin: Origin


@dataclass(frozen=True)
class SimmMuscle:
    """One muscle with the default muscle's values filled in where it gives none."""

    name: str
    numbers: dict[str, tuple[float, Origin]]
    curves: dict[str, SimmFunction | tuple[int, Origin]]
    model: tuple[int, Origin] | None
    dynamic: dict[str, tuple[float, Origin]]
    points: tuple[SimmPoint, ...]
    wraps: tuple[SimmWrapUse, ...]
    origin: Origin


@dataclass
class MuscleFile:
    muscles: list[SimmMuscle] = field(default_factory=list)
    functions: dict[int, SimmFunction] = field(default_factory=dict)
    skipped: list[Skipped] = field(default_factory=list)


def read_muscle_file(lines: list[Line], file: str) -> MuscleFile:
    """The muscles of a preprocessed muscle file, each inheriting from ``defaultmuscle``.

    Raises:
        ParseError: an unknown keyword, an unbalanced block, an undeclared dynamic parameter, a bad point.
    """
    tokens = Tokens(lines, file)
    out = MuscleFile()
    declared: list[str] = []
    default: SimmMuscle | None = None
    while not tokens.at_end():
        token = tokens.next("a keyword")
        word = token.text
        if word.startswith("#"):
            tokens.rest_of_line(token)
        elif word == "begindynamicparameters":
            declared.extend(t.text for t in tokens.until("enddynamicparameters", token, "block"))
        elif word == "beginmuscle":
            name = tokens.next("a muscle name", token)
            muscle = _muscle(tokens, token, name.text, declared, default)
            if name.text == "defaultmuscle":
                default = replace(muscle, points=())  # the default muscle's points are not used ([RMU])
            else:
                out.muscles.append(muscle)
        elif word in ("beginligament", "beginmusclesurface"):
            end = "endligament" if word == "beginligament" else "endmusclesurface"
            body = tokens.until(end, token, "block")
            out.skipped.append(
                Skipped(
                    word[len("begin") :],
                    body[0].text if body else "",
                    "SIMM ligaments and muscle surfaces are not converted",
                    token.origin,
                )
            )
        elif word in FUNCTION_TAGS:
            function = read_function(tokens, token)
            out.functions[function.number] = function
        else:
            raise tokens.error(token, f"unknown keyword {word!r} in a muscle file")
    return out


def _muscle(tokens: Tokens, begin: Token, name: str, declared: list[str], default: SimmMuscle | None) -> SimmMuscle:
    numbers = dict(default.numbers) if default else {}
    curves = dict(default.curves) if default else {}
    dynamic = dict(default.dynamic) if default else {}
    model = default.model if default else None
    points: list[SimmPoint] = []
    wraps: list[SimmWrapUse] = []
    while (token := tokens.next("endmuscle", begin)).text != "endmuscle":
        word = token.text
        if word == "beginpoints":
            points = _points(tokens, token)
        elif word == "begingroups":
            tokens.until("endgroups", token, "block")
        elif word in CURVES:
            curve, end = CURVES[word]
            x, y = read_pairs(tokens, token, end, "curve")
            if x:  # an empty block (s26.msl's default muscle) leaves the curve as it was
                curves[curve] = SimmFunction(-1, "natural_cubic", x, y, token.origin)  # SIMM: always natural cubic
        elif word in _CURVE_NAMES:
            ref = tokens.next("a function name f<number>", token)
            curves[word] = (function_number(tokens, ref), ref.origin)
        elif word in MUSCLE_NUMBERS:
            numbers[word] = (tokens.number(word, token), token.origin)
        elif word == "muscle_model":
            value = tokens.number(word, token)
            if value != int(value) or value < 1:
                raise tokens.error(token, f"muscle_model must be an integer >= 1, got {value}")
            model = (int(value), token.origin)
        elif word == "wrapobject":
            wraps.append(_wrap_use(tokens, token))
        elif word == "wrapobjects":
            raise tokens.error(
                token, "the old keyword 'wrapobjects' is refused by SIMM too; use one 'wrapobject' line per object"
            )
        elif word == "beginexcitation":
            tokens.until("endexcitation", token, "block")
        elif word == "excitation":
            tokens.rest_of_line(token)
        elif word in _MUSCLE_IGNORED_1:
            tokens.next(word, token)
        elif word in declared:
            dynamic[word] = (tokens.number(word, token), token.origin)
        else:
            hint = " (not declared in begindynamicparameters)" if tokens.is_number() else ""
            raise tokens.error(token, f"unknown keyword {word!r} in muscle {name!r}{hint}")
    return SimmMuscle(name, numbers, curves, model, dynamic, tuple(points), tuple(wraps), begin.origin)


def _wrap_use(tokens: Tokens, token: Token) -> SimmWrapUse:
    words = tokens.rest_of_line(token).split()
    if not words:
        raise tokens.error(token, "wrapobject names no object")
    method: str | None = None
    point_range = (-1, -1)
    rest = words[1:]
    if rest and rest[0] in ("hybrid", "midpoint", "axial"):
        method, rest = rest[0], rest[1:]
    if rest:
        if rest[0] != "range" or len(rest) != 3:
            raise tokens.error(
                token,
                f"wrapobject {words[0]}: expected [hybrid|midpoint|axial] [range START END], "
                f"got {' '.join(words[1:])!r}",
            )
        try:
            start, end = int(rest[1]), int(rest[2])
        except ValueError:
            raise tokens.error(token, f"wrapobject {words[0]}: range needs two integers") from None
        # A value < 1 means open; start > end is corrected to end - 1 ([RMU]).
        start, end = (start if start >= 1 else -1), (end if end >= 1 else -1)
        if start > 0 and end > 0 and start > end:
            start = end - 1
        point_range = (start, end)
    return SimmWrapUse(words[0], method, point_range, token.origin)


def _coordinate(tokens: Tokens, token: Token) -> float | tuple[int, str]:
    moving = _MOVING.match(token.text)
    if moving:
        return int(moving.group(1)), moving.group(2)
    return tokens.to_number(token, "a point coordinate (a number or fN(gencoord))")


def _points(tokens: Tokens, begin: Token) -> list[SimmPoint]:
    points = []
    while (token := tokens.next("endpoints", begin)).text != "endpoints":
        # One point per line: X Y Z segment SEG [range GC (a, b) | ranges 1 GC (a, b)].
        rest = tokens.rest_of_line(token)
        words = rest.split()
        if len(words) < 4 or words[2] != "segment":
            raise tokens.error(
                token,
                f"a path point is 'X Y Z segment NAME [range GC (a, b)]', got {(token.text + ' ' + rest).strip()!r}",
            )
        xyz = (
            _coordinate(tokens, token),
            *(_coordinate(tokens, Token(w, token.origin, token.line_index, token.end)) for w in words[:2]),
        )
        active = None
        extra = words[4:]
        if extra:
            if extra[0] == "ranges":
                if len(extra) < 2 or extra[1] != "1":
                    raise tokens.error(
                        token, "'ranges' with a count other than 1 (SIMM: multiple ranges are no longer supported)"
                    )
                extra = extra[1:]
                extra[0] = "range"
            text = " ".join(extra[2:])
            match = _RANGE.fullmatch(text)
            if extra[0] != "range" or len(extra) < 3 or match is None:
                raise tokens.error(
                    token, f"after the segment a point takes only 'range GC (a, b)', got {' '.join(words[4:])!r}"
                )
            a = tokens.to_number(Token(match.group(1), token.origin, 0, 0), "a range value")
            b = tokens.to_number(Token(match.group(2), token.origin, 0, 0), "a range value")
            active = (extra[1], min(a, b), max(a, b))
        points.append(SimmPoint(xyz, words[3], active, token.origin))
    return points
