"""One registry per model family; ``resolve`` turns a public id into a model."""
from __future__ import annotations

from typing import Callable, Generic, TypeVar

from ._validate import choice

T = TypeVar("T")


class Registry(Generic[T]):
    """Models of one family by id; ``resolve`` is the only way in.

    Every model carries ``id`` (the public word) and ``label`` (its display name in
    tables and figures). ``where`` filters select a sub-family, e.g. the walls a
    solver accepts: ``WALLS.ids(where=lambda w: w.discrete)``.

    Parameters
    ----------
    family : str
        The family's name in messages ("wall", "kernel", ...).
    base : type
        The model base class: :meth:`resolve` accepts its instances as they are.
    """

    def __init__(self, family: str, base: type):
        self.family = family
        self.base = base
        self._by_id: dict[str, T] = {}

    def register(self, model: T) -> T:
        """Add `model` under its ``id`` and return it.

        Parameters
        ----------
        model : T
            A model with an ``id`` not yet registered.

        Raises
        ------
        ValueError
            A duplicate id (a bug, not an override).
        """
        if self._by_id.setdefault(model.id, model) is not model:  # a duplicate id is a bug
            raise ValueError(f"{self.family} id {model.id!r} is already registered")
        return model

    def ids(self, where: Callable[[T], bool] | None = None) -> list[str]:
        """Sorted ids, of the models for which `where` is true when it is given.

        Parameters
        ----------
        where : callable, optional
            ``where(model) -> bool``: the sub-family to list.
        """
        return sorted(k for k, m in self._by_id.items() if where is None or where(m))

    def resolve(self, spec: "str | T", name: str | None = None, *,
                where: Callable[[T], bool] | None = None) -> T:
        """The model of id `spec` (or `spec` itself if it is a model).

        Parameters
        ----------
        spec : str or T
            An id or a model of the family.
        name : str, optional
            The argument's name in messages (default: the family).
        where : callable, optional
            ``where(model) -> bool``: only models passing it are accepted (and listed).

        Raises
        ------
        InputError
            Naming the argument `name` and listing the valid ids (those passing `where`), for
            an unknown id or a model `where` refuses.
        TypeError
            For anything that is neither an id nor a model of the family.
        """
        arg = name or self.family
        if isinstance(spec, str):
            model = self._by_id[choice(arg, spec, self.ids(where), what=self.family)]
        elif isinstance(spec, self.base):
            model = spec
        else:
            raise TypeError(f"`{arg}` must be a {self.family} id ({', '.join(self.ids(where))}) "
                            f"or a {self.base.__name__}, got {type(spec).__name__}")
        if where is not None and not where(model):
            choice(arg, getattr(model, "id", repr(model)), self.ids(where), what=self.family)
        return model

    def __iter__(self):
        return (self._by_id[k] for k in self.ids())

    def __contains__(self, key: str) -> bool:
        return key in self._by_id
