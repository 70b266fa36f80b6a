"""SIMM's preprocessor layer: C comments, ``#define``/``#if``/``#include``, and ``{...}`` arithmetic.

SIMM passes every joint and muscle file through ``acpp`` before reading it
(FORMAT_NOTES.md section 1). This module does the same in Python and keeps,
for every output line, the file and line it came from (an :class:`Origin`),
so that later errors name the original file and line, in included files too.

What is supported: ``/* */`` comments (across lines), backslash-newline in
directives, object-like ``#define NAME text`` and ``#undef``, ``#if``/``#elif``
(C conditions, ``defined``; an undefined name is 0 as in C), ``#ifdef``/
``#ifndef``/``#else``/``#endif``, ``#include "file"`` or ``<file>`` relative to
the including file, macro expansion of identifiers outside directives, and
brace expressions evaluated after macro expansion, innermost first, each
printed with ``%lf`` (6 decimals) as acpp prints it. Function-like macros
appear in no SIMM file seen and are refused rather than misread.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

from converters.errors import ParseError, UnsupportedElement
from converters.simm.expressions import ExpressionError, evaluate, format_lf

__all__ = ["Origin", "Line", "preprocess"]

_DIRECTIVE = re.compile(r"\s*#\s*(\w*)\s*(.*)$", re.DOTALL)
# pp-numbers first, so that the "e3" of 1.5e3 is never taken for an identifier.
_WORD = re.compile(r"\.?\d(?:[eE][+-]|[\w.])*|[A-Za-z_]\w*")
_DEFINED = re.compile(r"\bdefined\s*(?:\(\s*([A-Za-z_]\w*)\s*\)|([A-Za-z_]\w*))")
_MAX_INCLUDE_DEPTH = 50
_MAX_EXPANSIONS = 1000


@dataclass(frozen=True)
class Origin:
    """Where a line came from: the file (as opened) and its 1-based line number."""

    file: Path
    line: int

    @property
    def element(self) -> str:
        """The ``element`` of a :class:`~converters.errors.ConversionError`: ``"line N"``."""
        return f"line {self.line}"

    def __str__(self) -> str:
        return f"{self.file}:{self.line}"


@dataclass(frozen=True)
class Line:
    """One preprocessed line and where it came from."""

    text: str
    origin: Origin


@dataclass
class _Branch:
    """One open ``#if``: whether its enclosing text is live, whether a branch was taken, and the current one."""

    parent_live: bool
    taken: bool
    live: bool
    origin: Origin
    seen_else: bool = False


@dataclass
class _State:
    macros: dict[str, str]
    lines: list[Line] = field(default_factory=list)
    depth: int = 0


def preprocess(path: str | Path, *, defines: Mapping[str, str] | None = None) -> list[Line]:
    """The lines of ``path`` after SIMM's preprocessor, each with its :class:`Origin`.

    ``defines`` are predefined macros (as ``-D`` would give). Lines are returned
    with comments removed and directives dropped; empty lines are kept out.

    Raises:
        ParseError: an unreadable file, an unterminated comment, an unbalanced
            ``#if``/``#endif``, an ``#include`` whose file is not found, or a bad expression.
        UnsupportedElement: a function-like macro or an unknown directive.
    """
    state = _State(dict(defines or {}))
    _process_file(Path(path), state, None)
    return state.lines


def _read(path: Path, included_from: Origin | None) -> str:
    try:
        raw = path.read_bytes()
    except OSError as exc:
        if included_from is not None:
            raise ParseError(included_from.file, included_from.element, f"#include file not found: {path}") from exc
        raise ParseError(path, "line 0", f"cannot read the file: {exc.strerror}") from exc
    # SIMM files are 8-bit text of unknown encoding; latin-1 maps every byte and keeps ASCII as it is.
    return raw.decode("latin-1").replace("\r\n", "\n").replace("\r", "\n")


def _strip_comments(text: str, path: Path) -> str:
    """``/* ... */`` replaced by spaces, newlines kept so line numbers stay."""
    out: list[str] = []
    position = 0
    while True:
        start = text.find("/*", position)
        if start < 0:
            out.append(text[position:])
            return "".join(out)
        end = text.find("*/", start + 2)
        if end < 0:
            line = text.count("\n", 0, start) + 1
            raise ParseError(path, f"line {line}", "comment '/*' is never closed with '*/'")
        out.append(text[position:start])
        out.append(" " + "\n" * text.count("\n", start, end))
        position = end + 2


def _logical_lines(text: str) -> list[tuple[int, str]]:
    """``(first line number, text)`` with backslash-newline joined (cpp's line splicing)."""
    result: list[tuple[int, str]] = []
    pending: list[str] = []
    first = 0
    for number, line in enumerate(text.split("\n"), start=1):
        if not pending:
            first = number
        if line.endswith("\\"):
            pending.append(line[:-1])
            continue
        pending.append(line)
        result.append((first, " ".join(pending)))
        pending = []
    if pending:
        result.append((first, " ".join(pending)))
    return result


def _process_file(path: Path, state: _State, included_from: Origin | None) -> None:
    if state.depth > _MAX_INCLUDE_DEPTH:
        assert included_from is not None
        raise ParseError(
            included_from.file,
            included_from.element,
            f"#include nested deeper than {_MAX_INCLUDE_DEPTH} files (an include cycle?)",
        )
    text = _strip_comments(_read(path, included_from), path)
    branches: list[_Branch] = []
    for number, line in _logical_lines(text):
        origin = Origin(path, number)
        live = not branches or branches[-1].live
        directive = _DIRECTIVE.match(line)
        if directive is not None:
            _directive(directive.group(1), directive.group(2).strip(), origin, state, branches, live)
            continue
        if not live or not line.strip():
            continue
        expanded = _braces(_expand(line, state.macros, origin), origin)
        state.lines.append(Line(expanded, origin))
    if branches:
        opened = branches[-1].origin
        raise ParseError(opened.file, opened.element, "#if without a matching #endif")


def _directive(name: str, rest: str, origin: Origin, state: _State, branches: list[_Branch], live: bool) -> None:
    if name in ("if", "ifdef", "ifndef"):
        if not live:
            branches.append(_Branch(False, True, False, origin))
            return
        if name == "if":
            value = _condition(rest, state.macros, origin)
        else:
            word = _macro_name(rest, name, origin)
            value = (word in state.macros) == (name == "ifdef")
        branches.append(_Branch(True, value, value, origin))
        return
    if name in ("elif", "else", "endif"):
        if not branches:
            raise ParseError(origin.file, origin.element, f"#{name} without a matching #if")
        branch = branches[-1]
        if name == "endif":
            branches.pop()
        elif branch.seen_else:
            raise ParseError(
                origin.file, origin.element, f"#{name} after #else (the #if is at line {branch.origin.line})"
            )
        elif name == "else":
            branch.seen_else = True
            branch.live = branch.parent_live and not branch.taken
            branch.taken = True
        else:
            value = not branch.taken and branch.parent_live and _condition(rest, state.macros, origin)
            branch.live = value
            branch.taken = branch.taken or value
        return
    if not live:
        return  # cpp ignores every other directive in a skipped branch
    if name == "define":
        _define(rest, origin, state.macros)
    elif name == "undef":
        state.macros.pop(_macro_name(rest, name, origin), None)
    elif name == "include":
        _include(rest, origin, state)
    elif name == "":
        return  # a line holding only '#' is blank in cpp
    else:
        raise UnsupportedElement(
            origin.file,
            origin.element,
            f"preprocessor directive #{name}",
            ("define", "undef", "if", "ifdef", "ifndef", "elif", "else", "endif", "include"),
        )


def _macro_name(rest: str, directive: str, origin: Origin) -> str:
    match = re.match(r"([A-Za-z_]\w*)", rest)
    if match is None:
        raise ParseError(origin.file, origin.element, f"#{directive} needs a macro name, got {rest!r}")
    return match.group(1)


def _define(rest: str, origin: Origin, macros: dict[str, str]) -> None:
    name = _macro_name(rest, "define", origin)
    body = rest[len(name) :]
    if body.startswith("("):
        raise UnsupportedElement(origin.file, origin.element, f"function-like macro {name}(...)")
    macros[name] = body.strip()


def _include(rest: str, origin: Origin, state: _State) -> None:
    match = re.match(r'"([^"]+)"|<([^>]+)>', rest)
    if match is None:
        raise ParseError(origin.file, origin.element, f'#include needs "file" or <file>, got {rest!r}')
    target = origin.file.parent / (match.group(1) or match.group(2))
    if not target.is_file():
        raise ParseError(origin.file, origin.element, f"#include file not found: {target}")
    state.depth += 1
    _process_file(target, state, origin)
    state.depth -= 1


def _expand(text: str, macros: Mapping[str, str], origin: Origin, active: frozenset[str] = frozenset()) -> str:
    """Replace each macro name by its text, recursively, never re-expanding a macro inside itself (as cpp)."""
    if not macros:
        return text
    out: list[str] = []
    position = 0
    for match in _WORD.finditer(text):
        word = match.group(0)
        if word in macros and word not in active:
            if len(active) > _MAX_EXPANSIONS:
                raise ParseError(origin.file, origin.element, f"macro {word} expands without end")
            out.append(text[position : match.start()])
            out.append(_expand(macros[word], macros, origin, active | {word}))
            position = match.end()
    out.append(text[position:])
    return "".join(out)


def _condition(text: str, macros: Mapping[str, str], origin: Origin) -> bool:
    resolved = _DEFINED.sub(lambda m: "1" if (m.group(1) or m.group(2)) in macros else "0", text)
    expanded = _expand(resolved, macros, origin)
    # C: an identifier left after expansion is 0.
    expanded = re.sub(r"(?<![\w.])[A-Za-z_]\w*", "0", expanded)
    try:
        return evaluate(expanded, conditional=True) != 0.0
    except ExpressionError as exc:
        raise ParseError(origin.file, origin.element, f"bad #if condition {text!r}: {exc}") from None


def _braces(text: str, origin: Origin) -> str:
    """Evaluate ``{...}`` innermost first; each result is printed with ``%lf`` as acpp does."""
    while "{" in text or "}" in text:
        close = text.find("}")
        open_ = text.rfind("{", 0, close) if close >= 0 else -1
        if close < 0 or open_ < 0:
            brace = "{" if close < 0 else "}"
            raise ParseError(origin.file, origin.element, f"unbalanced '{brace}' in {text.strip()!r}")
        inner = text[open_ + 1 : close]
        try:
            value = evaluate(inner)
        except ExpressionError as exc:
            raise ParseError(origin.file, origin.element, f"bad expression {{{inner.strip()}}}: {exc}") from None
        text = text[:open_] + format_lf(value) + text[close + 1 :]
    return text
