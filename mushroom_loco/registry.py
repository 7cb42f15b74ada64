"""One registry helper for every name lookup (robots, environments, algorithms, backends, ...):
duplicates are refused and an unknown name raises an error that lists the valid ones."""

from __future__ import annotations

from collections.abc import Iterator
from typing import Generic, TypeVar

T = TypeVar("T")


class UnknownNameError(KeyError, ValueError):
    """An unknown registry name; the message lists the registered ones.

    Both a failed lookup (``KeyError``) and a bad argument value (``ValueError``), so code that
    validates its arguments with ``except ValueError`` catches it too.
    """

    def __str__(self) -> str:  # KeyError would wrap the message in quotes
        return str(self.args[0])


class Registry(Generic[T]):
    """Name → object map for one kind of thing (``kind`` appears in error messages)."""

    def __init__(self, kind: str, error: type[KeyError] = UnknownNameError) -> None:
        self._kind = kind
        self._error = error
        self._items: dict[str, T] = {}

    def register(self, name: str, item: T) -> T:
        if name in self._items:
            raise ValueError(f"{self._kind} {name!r} is already registered")
        self._items[name] = item
        return item

    def get(self, name: str) -> T:
        try:
            return self._items[name]
        except KeyError:
            raise self._error(
                f"unknown {self._kind} {name!r}; expected one of: {', '.join(self.names())}"
            ) from None

    def names(self) -> tuple[str, ...]:
        return tuple(sorted(self._items))

    def __contains__(self, name: object) -> bool:
        return name in self._items

    def __iter__(self) -> Iterator[str]:
        return iter(self.names())
