"""Derived objects cached on the (frozen) object they are derived from."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, TypeVar

__all__ = ["cached_on"]

T = TypeVar("T")


def cached_on(owner: Any, name: str, build: Callable[[], T], valid: Callable[[Any], bool]) -> T:
    """``owner.<name>`` if ``valid`` accepts it, else ``build()`` stored there (when ``owner`` allows it)."""
    cached = getattr(owner, name, None)
    if cached is not None and valid(cached):
        return cached  # type: ignore[no-any-return]
    value = build()
    try:
        object.__setattr__(owner, name, value)  # frozen dataclasses too: the value derives from the fields
    except (AttributeError, TypeError):
        pass
    return value
