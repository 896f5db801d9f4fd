"""The plugin's options: one table, each option a ``--flag`` and an ini key of the same name.

A value is taken from the command line, else the ini file, else the default.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

from .._validate import choice
from ..errors import InputError
from ._inputs import ladder

__all__ = ["OPTIONS", "LEVELS", "DEFAULT_LADDERS", "Settings", "resolve"]

LEVELS = ("quick", "full")
DEFAULT_LADDERS = {"quick": (0.1, 0.05, 0.025), "full": (0.1, 0.05, 0.025, 0.0125, 0.00625)}


@dataclass(frozen=True)
class Option:
    name: str          # ini key and argparse dest; the flag is --name with '-' for '_'
    help: str
    kind: str          # "choice", "bool", "text"
    default: object

    @property
    def flag(self) -> str:
        return "--" + self.name.replace("_", "-")


OPTIONS = (
    Option("sph_level", "h-ladder of convergence studies: quick (CI) or full (nightly); "
           "default quick", "choice", "quick"),
    Option("sph_ladder_quick", "h values of the quick ladder, space- or comma-separated, "
           "strictly decreasing; default 0.1 0.05 0.025", "text", None),
    Option("sph_ladder_full", "h values of the full ladder; default 0.1 0.05 0.025 0.0125 0.00625",
           "text", None),
    Option("sph_regen", "rewrite convergence baselines instead of comparing with them", "bool", False),
    Option("sph_report", "write the convergence summary to PATH.json and PATH.md", "text", None),
)


@dataclass(frozen=True)
class Settings:
    level: str
    ladders: dict
    regen: bool
    report: str | None

    @property
    def ladder(self) -> tuple:
        return self.ladders[self.level]


def _ladder(name: str, text) -> tuple:
    if isinstance(text, (list, tuple)):
        text = " ".join(map(str, text))
    try:
        vals = [float(t) for t in str(text).replace(",", " ").split()]
    except ValueError:
        raise InputError(f"`{name}` must be numbers separated by spaces or commas, got {text!r}") from None
    arr = ladder(name, vals)
    if not (arr[1:] < arr[:-1]).all():
        raise InputError(f"`{name}` must be strictly decreasing (coarse to fine), got {text!r}")
    return tuple(map(float, arr))


def resolve(cli: Callable[[str], object], ini: Callable[[str], object]) -> Settings:
    """Settings from ``cli(name)`` (None when not given) and ``ini(name)`` (None or "" when unset).

    Parameters
    ----------
    cli : callable
        ``cli(name)``: the command-line value of option `name` (``config.getoption``).
    ini : callable
        ``ini(name)``: its ini value (``config.getini``).

    Raises
    ------
    InputError
        An unknown level, a bad ladder or a `sph_regen` that is not a boolean word.
    """
    raw = {}
    for opt in OPTIONS:
        value = cli(opt.name)
        if value is None:
            value = ini(opt.name)
            if value in (None, "", []):
                value = opt.default
        raw[opt.name] = value
    choice("sph_level", raw["sph_level"], LEVELS, what="level")
    ladders = {lv: DEFAULT_LADDERS[lv] if raw[f"sph_ladder_{lv}"] is None
               else _ladder(f"sph_ladder_{lv}", raw[f"sph_ladder_{lv}"]) for lv in LEVELS}
    regen = raw["sph_regen"]
    if isinstance(regen, str):                 # an ini string: pytest's own boolean words
        if regen.strip().lower() not in ("true", "false", "1", "0", "yes", "no"):
            raise InputError(f"`sph_regen` must be true or false, got {regen!r}")
        regen = regen.strip().lower() in ("true", "1", "yes")
    return Settings(level=raw["sph_level"], ladders=ladders, regen=bool(regen),
                    report=raw["sph_report"] or None)
