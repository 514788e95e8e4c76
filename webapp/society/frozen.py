"""Read-only containers for the society spec: one spec object serves every request, so no caller may change it.

A frozen mapping or list is still a dict or a list (JSON, templates and comparisons see no difference); every
method that would change it raises. A deep copy is a plain, mutable one: a copy is its owner's to change.
"""

from __future__ import annotations

import copy
import dataclasses
from typing import Any, NoReturn

from pydantic import BaseModel


def _refuse(*_args: Any, **_kwargs: Any) -> NoReturn:
    raise TypeError("the society spec is shared by every request and cannot be changed; change a deep copy")


class FrozenDict(dict):
    __slots__ = ()
    __setitem__ = __delitem__ = __ior__ = _refuse
    clear = pop = popitem = setdefault = update = _refuse

    def __reduce__(self):
        return (FrozenDict, (dict(self),))

    def __copy__(self) -> dict:
        return dict(self)

    def __deepcopy__(self, memo) -> dict:
        return {copy.deepcopy(k, memo): copy.deepcopy(v, memo) for k, v in self.items()}


class FrozenList(list):
    __slots__ = ()
    __setitem__ = __delitem__ = __iadd__ = __imul__ = _refuse
    append = extend = insert = pop = remove = clear = sort = reverse = _refuse

    def __reduce__(self):
        return (FrozenList, (list(self),))

    def __copy__(self) -> list:
        return list(self)

    def __deepcopy__(self, memo) -> list:
        return [copy.deepcopy(v, memo) for v in self]


def freeze(value: Any) -> Any:
    """The value with every dict and list inside it made read-only, frozen dataclasses and models included."""
    if isinstance(value, FrozenDict | FrozenList):
        return value
    if isinstance(value, dict):
        return FrozenDict({k: freeze(v) for k, v in value.items()})
    if isinstance(value, list):
        return FrozenList(freeze(v) for v in value)
    if isinstance(value, tuple) and not hasattr(value, "_fields"):
        items = tuple(freeze(v) for v in value)
        return value if all(a is b for a, b in zip(items, value, strict=True)) else items
    if isinstance(value, BaseModel):
        names: Any = type(value).model_fields
    elif dataclasses.is_dataclass(value) and not isinstance(value, type):
        names = [f.name for f in dataclasses.fields(value)]
    else:
        return value
    for name in names:
        current = getattr(value, name)
        frozen = freeze(current)
        if frozen is not current:
            # a frozen model or dataclass refuses setattr; its own containers are made read-only once, here
            object.__setattr__(value, name, frozen)
    return value
