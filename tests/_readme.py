"""Read the figures README.md and docs/*.md print, so tests compare with what a reader sees.

- :func:`row`: the cells of the table row whose first cell starts with a given text.
- :func:`sentence`: the text of the prose containing a given phrase (joined lines).
- :func:`printed`: the numbers of a text as written (``−0.0455``, ``3.5e-6``, ``17.8``).
- :func:`assert_as_printed`: a computed value rounds to the printed figure at its last digit.
"""
from __future__ import annotations

import math
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
_NUMBER = re.compile(r"(?<![\w.])[-−]?\d+(?:\.\d+)?(?:e[-−+]?\d+)?")


def text(path="README.md"):
    """The Markdown file `path` (relative to the repository root) with its marks removed."""
    return re.sub(r"\s*<!--.*?-->", "", (ROOT / path).read_text(encoding="utf-8"), flags=re.S)


def row(first_cell, path="README.md"):
    """The cells (stripped) of the table row of `path` whose first cell starts with `first_cell`.

    A tuple `first_cell` matches the leading cells exactly (``("Couette", "gp-asm", "mvt")``).
    """
    for line in text(path).splitlines():
        cells = [c.strip() for c in re.split(r"(?<!\\)\|", line.strip())[1:-1]]
        if isinstance(first_cell, tuple):
            if tuple(cells[:len(first_cell)]) == first_cell:
                return cells
        elif cells and cells[0].startswith(first_cell):
            return cells
    raise AssertionError(f"{path} has no table row starting with {first_cell!r}")


def sentence(phrase, path="README.md"):
    """The paragraph or list item of `path` containing `phrase`, its lines joined."""
    blocks = re.split(r"\n\s*\n|\n(?=\s*[-*] )", text(path))
    found = [" ".join(b.split()) for b in blocks if phrase in " ".join(b.split())]
    assert found, f"{path} no longer says {phrase!r}"
    return found[0]


def printed(s):
    """The numbers written in `s`, as strings (the minus sign − read as -)."""
    return [m.group(0).replace("−", "-") for m in _NUMBER.finditer(s)]


def after(phrase, s, count=1):
    """The `count` numbers written right after `phrase` in `s`."""
    i = s.index(phrase) + len(phrase)
    nums = printed(s[i:])
    assert len(nums) >= count, f"fewer than {count} numbers after {phrase!r} in {s!r}"
    return nums[:count]


def half_unit(figure):
    """Half a unit of the last printed digit of `figure` (``"3.5e-6"`` -> 0.05e-6)."""
    mantissa, _, exponent = figure.lower().replace("−", "-").partition("e")
    decimals = len(mantissa.partition(".")[2])
    return 0.5 * 10.0 ** (-decimals + (int(exponent) if exponent else 0))


def assert_as_printed(value, figure, what=""):
    """`value` rounds to `figure` (a printed string) at its last digit."""
    __tracebackhide__ = True
    target = float(figure.replace("−", "-"))
    tol = half_unit(figure) * (1 + 1e-9)
    assert math.isfinite(value) and abs(value - target) <= tol, (
        f"{what or 'value'}: computed {value:.6g}, the document prints {figure} "
        f"(allowed ±{tol:.2g})")
