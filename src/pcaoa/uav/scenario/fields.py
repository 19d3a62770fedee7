"""The typed field-reading layer every scenario reader goes through.

A scenario document is read through :class:`Field` (one value and its dotted path,
e.g. ``threats[2].radius``) and :class:`Obj` (a JSON object whose keys were checked
against an allowed set). Every accessor checks the JSON type (a boolean or a string is
never a number), the length of vectors, finiteness and magnitude of numbers, and the
range the caller asks for, and raises :class:`~pcaoa.errors.ScenarioError` naming the
field, what was found and what is accepted. Readers never call ``float()`` on a raw
document value: that is what makes "a string accepted as a number" impossible.

:func:`loads` parses scenario JSON text with hooks that keep overflowing numbers
(``1e400``, an integer of 5,000 digits) and ``NaN``/``Infinity`` as values the field
layer refuses with the field's name, and refuses documents nested deeper than
:data:`MAX_DEPTH` (instead of a ``RecursionError``).
"""

from __future__ import annotations

import json
import math
import numbers
from collections.abc import Iterable, Mapping, Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ...errors import ScenarioError

__all__ = ["Field", "Obj", "loads", "check_depth", "show", "MAX_MAGNITUDE", "MAX_DEPTH", "MISSING",
           "MIN_BOX_WIDTH", "read_bounds"]

#: largest magnitude of any number in a scenario (coordinates, heights, widths ...): far
#: beyond any real mission, small enough that sums, squares and box widths never overflow
MAX_MAGNITUDE = 1e12
#: deepest nesting of lists/objects a scenario document may have (the schema needs 4)
MAX_DEPTH = 32
#: smallest width of a scenario box on any axis (scenario units)
MIN_BOX_WIDTH = 1e-6
#: integers with more digits than this are not converted (they exceed MAX_MAGNITUDE anyway)
_MAX_INT_DIGITS = 300


class _Unrepresentable:
    """A JSON number that no float can hold (kept so the field layer can name the field)."""

    __slots__ = ("text",)

    def __init__(self, text: str) -> None:
        self.text = text

    def __repr__(self) -> str:
        return f"a number of {len(self.text)} characters" if len(self.text) > 24 else self.text


class _Missing:
    def __repr__(self) -> str:
        return "MISSING"


MISSING: Any = _Missing()


def _parse_float(text: str) -> float | _Unrepresentable:
    v = float(text)
    return v if math.isfinite(v) else _Unrepresentable(text)


def _parse_int(text: str) -> int | _Unrepresentable:
    if len(text.lstrip("-")) > _MAX_INT_DIGITS:
        return _Unrepresentable(text)
    return int(text)


def _parse_constant(text: str) -> float:
    return float(text)  # NaN, Infinity, -Infinity: refused by Field.number with the field's name


def _no_duplicates(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for key, value in pairs:
        if key in out:  # json's default keeps the last one silently: a hand-edited file may mean either
            raise ScenarioError(f"key {key!r} appears twice in the same object; keep one")
        out[key] = value
    return out


def check_depth(doc: Any, limit: int = MAX_DEPTH) -> None:
    """Refuse a document nested deeper than ``limit`` (iteratively: no recursion)."""
    stack: list[tuple[Any, int]] = [(doc, 1)]
    while stack:
        value, depth = stack.pop()
        if isinstance(value, Mapping):
            children: Iterable[Any] = value.values()
        elif isinstance(value, list | tuple):
            children = value
        else:
            continue
        if depth > limit:
            raise ScenarioError(f"the scenario is nested more than {limit} levels deep; a scenario document "
                                "needs 4 (see pcaoa scenario show paper)")
        stack.extend((c, depth + 1) for c in children)


def loads(text: str) -> Any:
    """Parse scenario JSON text.

    Raises
    ------
    ScenarioError
        Not JSON, a key twice in one object, or nested deeper than :data:`MAX_DEPTH`. Numbers no float can hold
        and ``NaN``/``Infinity`` are parsed into values that :class:`Field` refuses.
    """
    try:
        doc = json.loads(text, parse_float=_parse_float, parse_int=_parse_int, parse_constant=_parse_constant,
                         object_pairs_hook=_no_duplicates)
    except json.JSONDecodeError as exc:
        raise ScenarioError(f"not valid JSON (line {exc.lineno}, column {exc.colno}: {exc.msg})") from None
    except RecursionError:
        raise ScenarioError(f"the scenario is nested too deeply to read; a scenario document needs 4 levels "
                            f"(at most {MAX_DEPTH} are accepted)") from None
    check_depth(doc)
    return doc


def show(value: Any, limit: int = 40) -> str:
    """A short, safe description of a document value for error messages."""
    if isinstance(value, Mapping):
        return "an object"
    if isinstance(value, list | tuple):
        if len(value) <= 4 and all(_is_scalar(v) for v in value):
            return "[" + ", ".join(show(v, 16) for v in value) + "]"
        return f"a list of {len(value)} item{'s' if len(value) != 1 else ''}"
    if value is None:
        return "null"
    if isinstance(value, bool | np.bool_):
        return "true" if value else "false"
    text = repr(value) if not isinstance(value, str) else json.dumps(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."


def _is_scalar(v: Any) -> bool:
    return v is None or isinstance(v, str | bool | numbers.Number | _Unrepresentable)


def _is_number(v: Any) -> bool:
    return isinstance(v, numbers.Real) and not isinstance(v, bool | np.bool_)


class Field:
    """One document value and its dotted path (``""`` for the document itself)."""

    __slots__ = ("value", "path")

    def __init__(self, value: Any, path: str) -> None:
        self.value = value
        self.path = path

    def fail(self, message: str) -> ScenarioError:
        """The error naming this field."""
        if not self.path:
            return ScenarioError(f"scenario: {message}")
        return ScenarioError(f"scenario field {self.path!r}: {message}")

    def child(self, key: str | int) -> str:
        if isinstance(key, int):
            return f"{self.path}[{key}]"
        return f"{self.path}.{key}" if self.path else key

    # ------------------------------------------------------------------ scalars
    def number(self, *, low: float | None = None, high: float | None = None, low_open: bool = False,
               high_open: bool = False, unit: str = "") -> float:
        """The value as a finite float within ``[low, high]`` (open ends on request)."""
        v = self.value
        if isinstance(v, _Unrepresentable):
            raise self.fail(f"{v!r} is too large for a float; numbers must have magnitude <= {MAX_MAGNITUDE:g}")
        if not _is_number(v):
            raise self.fail(f"must be a number, got {show(v)}" + (" (remove the quotes)" if _numeric_text(v) else ""))
        try:
            x = float(v)
        except OverflowError:
            raise self.fail(f"{show(v)} is too large for a float; numbers must have magnitude <= "
                            f"{MAX_MAGNITUDE:g}") from None
        if not math.isfinite(x):
            raise self.fail(f"must be a finite number, got {show(v)}")
        if abs(x) > MAX_MAGNITUDE:
            raise self.fail(f"{x:g} is absurdly large: numbers must have magnitude <= {MAX_MAGNITUDE:g}")
        u = f" {unit}" if unit else ""
        below = low is not None and (x <= low if low_open else x < low)
        above = high is not None and (x >= high if high_open else x > high)
        if (below or above) and low is not None and high is not None:
            raise self.fail(f"must be in {'(' if low_open else '['}{low:g}, {high:g}{')' if high_open else ']'}{u}, "
                            f"got {x:g}")
        if below:
            raise self.fail(f"must be {'>' if low_open else '>='} {low:g}{u}, got {x:g}")
        if above:
            raise self.fail(f"must be {'<' if high_open else '<='} {high:g}{u}, got {x:g}")
        return x

    def string(self, *, choices: Sequence[str] | None = None, nonempty: bool = False) -> str:
        """The value as a string (one of ``choices`` if given)."""
        v = self.value
        if not isinstance(v, str):
            raise self.fail(f"must be a string, got {show(v)}")
        if nonempty and not v.strip():
            raise self.fail("must be a non-empty string")
        if choices is not None and v not in choices:
            names = [repr(c) for c in choices]
            alts = names[0] if len(names) == 1 else ", ".join(names[:-1]) + " or " + names[-1]
            raise self.fail(f"must be {alts}, got {show(v)}")
        return v

    # ---------------------------------------------------------------- containers
    def items(self) -> list[Field]:
        """The elements of a list, each with its indexed path."""
        if not isinstance(self.value, list | tuple):
            raise self.fail(f"must be a list, got {show(self.value)}")
        return [Field(v, self.child(i)) for i, v in enumerate(self.value)]

    def vector(self, n: int, what: str, **number_kw: Any) -> NDArray[np.float64]:
        """A list of exactly ``n`` numbers (``what`` names them, e.g. ``"[x, y, z]"``)."""
        if not isinstance(self.value, list | tuple) or len(self.value) != n:
            got = show(self.value)
            raise self.fail(f"must be a list of {n} numbers {what}, got {got}")
        return np.array([f.number(**number_kw) for f in self.items()], dtype=float)

    def interval(self, *, min_width: float = 0.0) -> tuple[float, float]:
        """A ``[low, high]`` pair with ``low < high`` (and ``high - low >= min_width``)."""
        lo, hi = self.vector(2, "[low, high]")
        if not lo < hi:
            raise self.fail(f"low must be < high, got [{lo:g}, {hi:g}]")
        if hi - lo < min_width:
            raise self.fail(f"[{lo:g}, {hi:g}] is narrower than {min_width:g}; widen it")
        return float(lo), float(hi)

    def obj(self, allowed: Iterable[str], required: Iterable[str] = ()) -> Obj:
        """The value as an object with only ``allowed`` keys and every ``required`` one."""
        return Obj(self, allowed, required)

    def is_object(self) -> bool:
        return isinstance(self.value, Mapping)


def _numeric_text(v: Any) -> bool:
    if not isinstance(v, str):
        return False
    try:
        float(v)
    except ValueError:
        return False
    return True


class Obj:
    """A document object whose keys were checked; typed accessors by key."""

    __slots__ = ("field", "data")

    def __init__(self, field: Field, allowed: Iterable[str], required: Iterable[str] = ()) -> None:
        v = field.value
        if not isinstance(v, Mapping):
            raise field.fail(f"must be an object {{...}}, got {show(v)}")
        allowed = tuple(allowed)
        for key in v:
            if not isinstance(key, str):
                raise field.fail(f"keys must be strings, got {show(key)}")
        unknown = sorted(set(v) - set(allowed))
        if unknown:
            raise Field(v[unknown[0]], field.child(unknown[0])).fail(
                f"unknown key; allowed keys are {', '.join(sorted(allowed))}")
        for key in required:
            if key not in v:
                raise Field(None, field.child(key)).fail("is required")
        self.field = field
        self.data: Mapping[str, Any] = v

    def has(self, key: str) -> bool:
        return key in self.data

    def __getitem__(self, key: str) -> Field:
        return Field(self.data[key] if key in self.data else MISSING, self.field.child(key))

    def number(self, key: str, default: Any = MISSING, *, nullable: bool = False, **kw: Any) -> Any:
        """``self[key].number(**kw)``; ``default`` if absent, ``None`` if null and ``nullable``."""
        if key not in self.data:
            if default is MISSING:
                raise self[key].fail("is required")
            return default
        if nullable and self.data[key] is None:
            return None
        return self[key].number(**kw)

    def string(self, key: str, default: Any = MISSING, **kw: Any) -> Any:
        if key not in self.data:
            if default is MISSING:
                raise self[key].fail("is required")
            return default
        return self[key].string(**kw)


def read_bounds(f: Field, *, z_optional: bool = False) -> NDArray[np.float64]:
    """``{"x": [lo, hi], "y": [lo, hi], "z": [lo, hi]}`` as a ``(3, 2)`` array (NaN z row if absent)."""
    obj = f.obj(("x", "y", "z"), ("x", "y") if z_optional else ("x", "y", "z"))
    rows = [obj[a].interval(min_width=MIN_BOX_WIDTH) for a in "xy"]
    if obj.has("z") and obj.data["z"] is not None:
        rows.append(obj["z"].interval(min_width=MIN_BOX_WIDTH))
    elif z_optional:
        rows.append((np.nan, np.nan))
    else:
        raise obj["z"].fail("must be a list [low, high], got null")
    return np.array(rows, dtype=float)
