"""The base of the flat result records of the experiments."""
from __future__ import annotations

import dataclasses


class Record:
    """Mixin of a flat frozen dataclass: ``as_dict()`` gives its fields in order (the JSON layout)."""

    def as_dict(self) -> dict:
        """The fields as a dict, in their order (JSON-serialisable)."""
        return dataclasses.asdict(self)


def fields_of(record) -> dict:
    """The fields of the dataclass instance `record` by name, in order, not converted (a shallow ``asdict``).

    Parameters
    ----------
    record : dataclass instance
        The record.
    """
    return {f.name: getattr(record, f.name) for f in dataclasses.fields(record)}
