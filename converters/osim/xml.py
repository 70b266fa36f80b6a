"""Reading typed values out of OpenSim XML, with errors that name file and element."""

from __future__ import annotations

from pathlib import Path

from lxml import etree

from converters.errors import ParseError

__all__ = ["Source", "element_path", "parse_document", "set_objects"]

_Element = etree._Element


def element_path(element: _Element) -> str:
    """XPath-like path of ``element``, e.g. ``/OpenSimDocument/Model/.../Body[@name='x']``."""
    parts = []
    node: _Element | None = element
    while node is not None:
        if isinstance(node.tag, str):
            name = node.get("name")
            parts.append(f"{node.tag}[@name='{name}']" if name else node.tag)
        node = node.getparent()
    return "/" + "/".join(reversed(parts))


def parse_document(path: Path) -> _Element:
    """Parse ``path`` and return its root, raising ParseError with the line."""
    try:
        return etree.parse(str(path)).getroot()
    except OSError as exc:
        raise ParseError(path, "/", f"cannot read file: {exc}") from exc
    except etree.XMLSyntaxError as exc:
        raise ParseError(path, f"line {exc.lineno}", f"not well-formed XML: {exc.msg}") from exc


class Source:
    """Typed access to the children of elements of one file."""

    def __init__(self, file: Path) -> None:
        self.file = file

    def error(self, element: _Element, reason: str, cls: type[ParseError] = ParseError) -> ParseError:
        return cls(self.file, element_path(element), reason)

    def child(self, element: _Element, tag: str) -> _Element:
        found = element.find(tag)
        if found is None:
            raise self.error(element, f"missing <{tag}>")
        return found

    def text(self, element: _Element, tag: str, default: str | None = None) -> str:
        found = element.find(tag)
        if found is None or found.text is None:
            if default is not None:
                return default
            raise self.error(element, f"missing <{tag}>")
        return found.text.strip()

    def floats(
        self, element: _Element, tag: str, count: int | None = None, default: tuple[float, ...] | None = None
    ) -> tuple[float, ...]:
        found = element.find(tag)
        if found is None:
            if default is not None:
                return default
            raise self.error(element, f"missing <{tag}>")
        return self.numbers(found, count)

    def numbers(self, element: _Element, count: int | None = None) -> tuple[float, ...]:
        tokens = (element.text or "").split()
        try:
            values = tuple(_to_float(t) for t in tokens)
        except ValueError as exc:
            raise self.error(element, f"not a number: {exc}") from exc
        if count is not None and len(values) != count:
            raise self.error(element, f"expected {count} numbers, got {len(values)}")
        return values

    def number(self, element: _Element, tag: str, default: float | None = None) -> float:
        default_tuple = None if default is None else (default,)
        return self.floats(element, tag, 1, default_tuple)[0]

    def flag(self, element: _Element, tag: str, default: bool) -> bool:
        found = element.find(tag)
        if found is None or found.text is None:
            return default
        word = found.text.strip().lower()
        if word in ("true", "1"):
            return True
        if word in ("false", "0"):
            return False
        raise self.error(found, f"expected true or false, got {word!r}")


def _to_float(token: str) -> float:
    lowered = token.lower()
    if lowered in ("inf", "infinity", "+infinity"):
        return float("inf")
    if lowered in ("-inf", "-infinity"):
        return float("-inf")
    try:
        return float(token)
    except ValueError:
        raise ValueError(repr(token)) from None


def set_objects(model_el: etree._Element, set_tag: str) -> list[etree._Element]:
    """The elements of ``<set_tag><objects>`` (comments left out)."""
    return [e for e in model_el.findall(f"{set_tag}/objects/*") if isinstance(e.tag, str)]
