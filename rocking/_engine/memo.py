"""Per-object caches: a value derived from an immutable object, kept while that object lives.

``simulate()`` derives the same model terms and output plan from its structure on every call;
a structure is a frozen dataclass, so what is derived from one object cannot go stale. The
cache is keyed on the object's identity (checked through a weak reference, so that an id reused
by a later object never hits an old entry) and an entry is dropped when its object is
collected. Equal structures built anew are derived anew: that costs what it did before the cache.
"""

from __future__ import annotations

import functools
import weakref
from collections.abc import Callable
from typing import Any, TypeVar

T = TypeVar("T")


def per_object(derive: Callable[[Any], T]) -> Callable[[Any], T]:
    """``derive(obj)`` computed once per live object ``obj`` (which must be immutable).

    Parameters
    ----------
    derive : callable
        A pure function of one immutable object (e.g. a frozen dataclass).

    Returns
    -------
    callable
        ``derive`` with its results kept per object while the object lives; an object that
        takes no weak reference is derived on every call. ``.cache_clear()`` empties the cache.
    """
    entries: dict[int, tuple[weakref.ref, Any]] = {}

    def forget(ref: weakref.ref, key: int) -> None:
        entry = entries.get(key)
        if entry is not None and entry[0] is ref:
            del entries[key]

    @functools.wraps(derive)
    def cached(obj: Any) -> T:
        key = id(obj)
        entry = entries.get(key)
        if entry is not None and entry[0]() is obj:
            return entry[1]
        value = derive(obj)
        try:
            ref = weakref.ref(obj, functools.partial(forget, key=key))
        except TypeError:  # no weak references (e.g. a class with __slots__): not cached
            return value
        entries[key] = (ref, value)
        return value

    cached.cache_clear = entries.clear  # type: ignore[attr-defined]
    cached.cache_size = entries.__len__  # type: ignore[attr-defined]
    return cached


def is_frozen(obj: Any) -> bool:
    """Whether ``obj`` is an instance of a frozen dataclass (so what is derived from it cannot go
    stale): the built-in structures and excitations are; a user model's structure is not."""
    params = getattr(type(obj), "__dataclass_params__", None)
    return params is not None and bool(params.frozen)


def per_frozen_object(derive: Callable[[Any], T]) -> Callable[[Any], T]:
    """``derive`` kept per object (:func:`per_object`) for frozen dataclasses, and computed on every
    call for any other object (which might change between calls).

    Parameters
    ----------
    derive : callable
        A pure function of one object.

    Returns
    -------
    callable
        With ``.cache_clear()``, ``.cache_size()`` and ``.__wrapped__`` (``derive``).
    """
    kept = per_object(derive)

    @functools.wraps(derive)
    def cached(obj: Any) -> T:
        return kept(obj) if is_frozen(obj) else derive(obj)

    cached.cache_clear = kept.cache_clear  # type: ignore[attr-defined]
    cached.cache_size = kept.cache_size  # type: ignore[attr-defined]
    return cached
