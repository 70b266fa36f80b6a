"""Constraints and forces of an ``.osim`` model: couplers, restraints, muscles; the rest kept raw."""

from __future__ import annotations

from lxml import etree

from converters.errors import UnsupportedElement
from converters.model import CoordinateCoupler, CoordinateLimitForce, RawComponent
from converters.muscles import Muscle
from converters.osim.functions import find_function
from converters.osim.muscles import MUSCLE_TAGS, read_muscle
from converters.osim.xml import Source, element_path, set_objects

__all__ = ["read_constraints_and_forces"]

_Element = etree._Element


def _enabled(src: Source, element: _Element, flag_40000: str) -> bool:
    if element.find("isDisabled") is not None:
        return not src.flag(element, "isDisabled", False)
    return src.flag(element, flag_40000, True)


def read_constraints_and_forces(
    src: Source, model_el: _Element, version: int
) -> tuple[list[CoordinateCoupler], list[CoordinateLimitForce], list[Muscle], list[RawComponent]]:
    couplers, limits, muscles, unconverted = [], [], [], []
    for el in set_objects(model_el, "ConstraintSet"):
        if el.tag != "CoordinateCouplerConstraint":
            raise UnsupportedElement(
                src.file, element_path(el), f"constraint type <{el.tag}>", ("CoordinateCouplerConstraint",)
            )
        if not _enabled(src, el, "isEnforced"):
            unconverted.append(_raw(el, "not enforced"))
            continue
        independents = src.text(el, "independent_coordinate_names").split()
        if len(independents) != 1:
            raise src.error(
                el, f"coupler of {len(independents)} independent coordinates is not supported", UnsupportedElement
            )
        couplers.append(
            CoordinateCoupler(
                name=el.get("name", ""),
                dependent=src.text(el, "dependent_coordinate_name"),
                independent=independents[0],
                function=find_function(src, src.child(el, "coupled_coordinates_function")),
                scale_factor=src.number(el, "scale_factor", default=1.0),
                source=element_path(el),
            )
        )
    for el in set_objects(model_el, "ForceSet"):
        if el.tag in MUSCLE_TAGS:
            muscles.append(read_muscle(src, el, version))
        elif el.tag != "CoordinateLimitForce":
            unconverted.append(_raw(el))
        elif not _enabled(src, el, "appliesForce"):
            unconverted.append(_raw(el, "disabled"))
        else:
            limits.append(_read_limit_force(src, el))
    return couplers, limits, muscles, unconverted


def _read_limit_force(src: Source, el: _Element) -> CoordinateLimitForce:
    # Defaults are OpenSim's (CoordinateLimitForce::constructProperties).
    return CoordinateLimitForce(
        name=el.get("name", ""),
        coordinate=src.text(el, "coordinate"),
        upper_stiffness=src.number(el, "upper_stiffness", default=1.0),
        upper_limit=src.number(el, "upper_limit", default=0.0),
        lower_stiffness=src.number(el, "lower_stiffness", default=1.0),
        lower_limit=src.number(el, "lower_limit", default=0.0),
        damping=src.number(el, "damping", default=0.001),
        transition=src.number(el, "transition", default=0.1),
        source=element_path(el),
    )


def _raw(element: _Element, note: str = "") -> RawComponent:
    kind = element.tag if not note else f"{element.tag} ({note})"
    return RawComponent(
        kind, element.get("name", ""), etree.tostring(element, encoding="unicode"), element_path(element)
    )
