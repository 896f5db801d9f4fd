"""Figures of ``sphverify reproduce`` (analogs of the paper's Figures 4-11, and more).

Figures are built on ``matplotlib.figure.Figure`` objects rendered by the Agg
canvas, never through ``pyplot``: no window, no global figure registry, nothing
left open whatever happens (``plt.get_fignums()`` stays empty).

Every function takes ``get(case) -> result`` (the stored JSON results, so the
figures can be redrawn without recomputing), the :class:`~sphverify.reports.cases.Plan`
and the output path, and returns the figure's caption.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from ..fields import FIELDS
from ..operators import OPERATORS
from ..verification.convergence import observed_order
from ..verification.norms import error_norms
from ..walls import WALLS
from .cases import FIELDS_STUDIED, OPERATORS_STUDIED, SLIP_UW, WALLS_STUDIED, profile_case, slip_case
from .discrete_cases import GAP_H, gap_case, gap_settings
from .solver_cases import (COMPANION_KERNEL, COUETTE_EXACT_TOL, KERNEL, PROFILE_H, SLOPE_STEPS,
                           couette_cases, couette_companion_cases, initial_slope, poiseuille_cases,
                           profile_cases, solver_settings)

__all__ = ["profile_figure", "norms_figure", "takeda_figure", "norm_table", "couette_energy_figure",
           "poiseuille_energy_figure", "poiseuille_takeda_figure", "poiseuille_profile_figure",
           "discrete_gap_figure", "DPI"]

DPI = 110
#: One colour per wall model, the same in every figure.
_WALL_COLORS = {"gp-asm": "C0", "gp-u0m": "C3", "takeda": "C2"}
#: One line style and marker per rung of an h (or dx/h) ladder, coarsest first; curves that
#: coincide (the continuous error depends on y/h only) stay visible: thick under thin.
_STYLES = ("-", "--", ":", "-.", (0, (5, 1, 1, 1)))
_MARKERS = ("o", "s", "^", "v", "D")
#: Profiles are drawn up to this y/h (the gaussian3 support is 3; beyond, all models are exact).
_Q_SHOW = 4.0


def _wall_name(wall: str) -> str:
    """Display name of a wall model (its ``label``)."""
    return WALLS.resolve(wall).label


def _field_name(field: str) -> str:
    """Display name of a manufactured field (its ``label``: ``u = y``, ``u = y²/2``)."""
    return FIELDS.resolve(field).label


def _operator_name(operator: str) -> str:
    """Display name of a viscous operator (its ``label``)."""
    return OPERATORS.resolve(operator).label


def _rung(i: int) -> dict:
    """Line style of the i-th h (or dx/h) of a ladder."""
    return {"ls": _STYLES[i % len(_STYLES)], "marker": _MARKERS[i % len(_MARKERS)],
            "lw": max(0.9, 2.6 - 0.6 * i), "ms": 3.5}


def _new(ncols: int, width=5.2, height=3.9) -> Figure:
    fig = Figure(figsize=(width * ncols, height), layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def _label(ax, xlabel, ylabel, title, *, fontsize=8, log=False, legend=True) -> None:
    """Axis labels, title, grid (minor lines too on log axes) and legend: every panel alike."""
    ax.set(xlabel=xlabel, ylabel=ylabel, title=title)
    ax.grid(alpha=0.3, which="both" if log else "major")
    if legend:
        ax.legend(fontsize=fontsize)


def _note(ax, text) -> None:
    """A measured number at the middle of the panel's right edge (clear of the wall layer)."""
    ax.text(0.97, 0.55, text, transform=ax.transAxes, fontsize=7, ha="right", va="center",
            bbox={"boxstyle": "round", "fc": "white", "ec": "0.8", "alpha": 0.9})


def _log_limits(ax, values, floor=1e-17) -> None:
    """y limits of a log panel from its positive values (none positive: a fixed decade range)."""
    v = np.concatenate([np.ravel(x) for x in values]) if values else np.array([])
    v = v[np.isfinite(v) & (v > 0)]
    lo, hi = (max(v.min() / 3, floor), v.max() * 3) if v.size else (floor, 1.0)
    ax.set_ylim(lo, max(hi, lo * 10))


def _save(fig: Figure, path) -> None:
    fig.savefig(Path(path), dpi=DPI)


def _profiles(ax, get, plan, field, wall, op):
    """One curve per h of L against y/h, and the exact f'' dashed."""
    worst = 0.0
    for i, h in enumerate(plan.ladder):
        r = get(profile_case(field, wall, op, h, points=plan.points))
        q, L = np.asarray(r["q"]), np.asarray(r["value"])
        show = q <= _Q_SHOW
        ax.plot(q[show], L[show], **_rung(i), markevery=(2 * i, 8), label=f"h = {h:g}")
        worst = max(worst, float(np.max(np.abs(L - np.asarray(r["exact"])))))
    ax.plot(q[show], np.asarray(r["exact"])[show], "k--", lw=1.2, label="exact")
    _note(ax, f"max |L − f″| = {worst:.2g}" + (" (rounding)" if worst < 1e-9 else ""))
    _label(ax, "y / h", r"SPH Laplacian $\langle u_{yy}\rangle$",
           f"{_operator_name(op)}, {_wall_name(wall)}, {_field_name(field)}")


def profile_figure(get, plan, path, *, field: str, wall: str) -> str:
    """L(y) against y/h, one curve per h, for MVT and MCGVT side by side (Figures 4-7).

    Parameters
    ----------
    get : callable
        ``get(case) -> dict``: the stored result of a case (raises NotRun when it has none).
    plan : Plan
        The resolution of the report.
    path : path-like
        The PNG file to write.
    field : str
        Id of the manufactured field.
    wall : str
        Id of the wall model.

    Returns
    -------
    str
        The caption.
    """
    fig = _new(len(OPERATORS_STUDIED))
    for ax, op in zip(fig.subplots(1, len(OPERATORS_STUDIED), squeeze=False)[0], OPERATORS_STUDIED):
        _profiles(ax, get, plan, field, wall, op)
    _save(fig, path)
    return (f"Continuous SPH Laplacian of the {field} field next to the wall (y = 0), "
            f"{_wall_name(wall)}, gaussian3 kernel, one curve per h (they coincide where the "
            "error is a function of y/h alone); dashed: exact.")


def norm_table(get, plan, *, operator="mvt") -> list[dict]:
    """L∞, L2, L1 of L − f'' over 0 <= y <= 6h per field, wall (U0M, ASM) and h, with fitted slopes.

    Parameters
    ----------
    get : callable
        ``get(case) -> dict``: the stored result of a case (raises NotRun when it has none).
    plan : Plan
        The resolution of the report.
    operator : str, optional
        Id of the viscous operator.

    Returns
    -------
    list of dict
        One per (field, wall): ``field, wall, h, linf, l2, l1`` (lists over h) and
        ``slope`` (norm -> fitted p in norm ~ C h^p, None where the errors are rounding).
    """
    rows = []
    for field in FIELDS_STUDIED:
        for wall in ("gp-u0m", "gp-asm"):
            norms = []
            for h in plan.ladder:
                r = get(profile_case(field, wall, operator, h, points=plan.points))
                norms.append(error_norms(r["y"], r["value"], r["exact"]))
            row = {"field": field, "wall": wall, "operator": operator, "h": list(plan.ladder),
                   "slope": {}}
            for name in ("linf", "l2", "l1"):
                e = np.array([getattr(n, name) for n in norms])
                row[name] = e.tolist()
                # a slope of rounding noise (ASM on the linear field) means nothing: leave it out
                row["slope"][name] = (observed_order(plan.ladder, e).order
                                      if np.all(e > 1e-12) else None)
            rows.append(row)
    return rows


def norms_figure(get, plan, path) -> str:
    """Error norms against h with fitted slopes (not in the paper).

    Parameters
    ----------
    get : callable
        ``get(case) -> dict``: the stored result of a case (raises NotRun when it has none).
    plan : Plan
        The resolution of the report.
    path : path-like
        The PNG file to write.

    Returns
    -------
    str
        The caption.
    """
    rows = norm_table(get, plan)
    fig = _new(3, width=4.4)
    for ax, name, title in zip(fig.subplots(1, 3), ("linf", "l2", "l1"),
                               (r"$L_\infty$", r"$L_2$", r"$L_1$")):
        for row in rows:
            slope = row["slope"][name]
            if slope is None:
                continue
            ax.loglog(row["h"], row[name], marker="o",
                      label=f"{_wall_name(row['wall'])}, {row['field']}: slope {slope:+.2f}")
        _label(ax, "h", f"{title} of L − f″ over 0 ≤ y ≤ 6h", f"{title}, MVT", fontsize=7, log=True)
    _save(fig, path)
    return ("Error norms of the continuous Laplacian over the wall layer against h, MVT, "
            "gaussian3; legend: fitted slope p in norm ~ C h^p (GP-ASM on the linear field is "
            "exact to rounding and not drawn).")


def takeda_figure(get, plan, path) -> str:
    """Takeda: quadratic-field profiles, and the 1/y growth when u(0+) != Uw (slip).

    Parameters
    ----------
    get : callable
        ``get(case) -> dict``: the stored result of a case (raises NotRun when it has none).
    plan : Plan
        The resolution of the report.
    path : path-like
        The PNG file to write.

    Returns
    -------
    str
        The caption.
    """
    fig = _new(2)
    ax1, ax2 = fig.subplots(1, 2)
    _profiles(ax1, get, plan, "quadratic", "takeda", "mvt")
    for wall, style in (("takeda", "-"), ("gp-u0m", ":")):
        for h in plan.ladder:
            r = get(slip_case(wall, "mvt", h, plan.points))
            q, L = np.asarray(r["q"]), np.asarray(r["value"])
            ax2.loglog(q, np.abs(L), style, label=f"{_wall_name(wall)}, h = {h:g}")
    # the 1/y reference passes through the last Takeda curve at its smallest y (shape, not size)
    anchor = abs(get(slip_case("takeda", "mvt", plan.ladder[-1], plan.points))["value"][0])
    ax2.loglog(q, anchor * q[0] / q, "k--", lw=1, label="∝ 1/y")
    ax2.set_ylim(bottom=1e-1)
    _label(ax2, "y / h", r"$|\langle u_{yy}\rangle|$", f"slip: u = y, Uw = {SLIP_UW:g}, MVT",
           fontsize=7, log=True)
    _save(fig, path)
    return ("Takeda's imaginary particles. Left: quadratic field, half the exact value at the "
            "wall. Right: with slip (u(0+) = 0 ≠ Uw) |L| grows like 1/y towards the wall for "
            "Takeda and stays finite for GP-U0M.")


# ----------------------------------------------------------------------------- solver level

def _exact_zero(ax) -> None:
    """The exact deviation of a run started from the exact steady state: 0."""
    ax.axhline(0.0, color="k", ls="--", lw=1.0, label="exact (0)")


def couette_energy_figure(get, plan, path) -> str:
    """Couette E_k/E_k(0) − 1 per wall model and h (Fig. 8), the first steps, and ASM/Takeda up close.

    Left: the whole run. Middle: the first SLOPE_STEPS steps of the coarsest h (Fig. 8(b)),
    with the fitted initial slopes the U0M claim measures. Right: |dev| of GP-ASM and Takeda
    on a log axis, gaussian3 (the paper's kernel) against the untruncated Gaussian.

    Parameters
    ----------
    get : callable
        ``get(case) -> dict``: the stored result of a case (raises NotRun when it has none).
    plan : Plan
        The resolution of the report.
    path : path-like
        The PNG file to write.

    Returns
    -------
    str
        The caption.
    """
    ladder = list(solver_settings(plan.level)["ladder"])
    fig = _new(3, width=4.6, height=4.0)
    ax1, ax2, ax3 = fig.subplots(1, 3)
    cases = couette_cases(plan)
    coarse = get(next(c for c in cases if c.p["h"] == ladder[0]))
    t_zoom = coarse["t"][min(SLOPE_STEPS, len(coarse["t"]) - 1)]
    for c in cases:
        r = get(c)
        t, dev = np.asarray(r["t"]), np.asarray(r["dev"])
        i, wall = ladder.index(c.p["h"]), c.p["wall"]
        style = dict(_rung(i), color=_WALL_COLORS[wall])
        ax1.plot(t, dev, **{**style, "marker": None})
        first = t <= t_zoom * (1 + 1e-9)
        ax2.plot(t[first], dev[first], **style)
        if wall == "gp-u0m":
            n = min(SLOPE_STEPS, t.size - 1)
            ax2.plot(t[:n + 1], initial_slope(t, dev) * t[:n + 1], color="k", lw=0.8, ls=":")
    # compact legends: colour = wall model, line style (and marker) = h
    walls = list(dict.fromkeys(c.p["wall"] for c in cases))
    for ax, markers in ((ax1, False), (ax2, True)):
        _exact_zero(ax)
        for wall in walls:
            ax.plot([], [], color=_WALL_COLORS[wall], lw=2.0, label=_wall_name(wall))
        for i, h in enumerate(ladder):
            ax.plot([], [], color="0.3", **{**_rung(i), "marker": _rung(i)["marker"] if markers
                                           else None}, label=f"h = {h:g}")
    ax2.plot([], [], color="k", lw=0.8, ls=":", label=f"fitted slope, first {SLOPE_STEPS} steps")
    _label(ax1, "t", r"$E_k/E_k(0) - 1$", f"Couette, MVT, {KERNEL}", fontsize=7)
    _label(ax2, "t", r"$E_k/E_k(0) - 1$",
           f"first {SLOPE_STEPS} steps of h = {ladder[0]:g} (Fig. 8(b))", fontsize=7)
    shown = []
    for kernel, group in ((KERNEL, couette_cases(plan, ("gp-asm", "takeda"))),
                          (COMPANION_KERNEL, couette_companion_cases(plan))):
        for c in group:
            r = get(c)
            t, dev = np.asarray(r["t"])[1:], np.abs(np.asarray(r["dev"])[1:])
            i, wall = ladder.index(c.p["h"]), c.p["wall"]
            ax3.semilogy(t, np.where(dev > 0, dev, np.nan), color=f"C{i}",
                         ls="-" if kernel == KERNEL else "--", lw=2.0 if wall == "gp-asm" else 1.0)
            shown.append(dev)
    # compact legend: colour = h, line style = kernel, width = wall model
    for i, h in enumerate(ladder):
        ax3.plot([], [], color=f"C{i}", lw=1.5, label=f"h = {h:g}")
    for kernel, ls in ((KERNEL, "-"), (COMPANION_KERNEL, "--")):
        ax3.plot([], [], color="0.3", ls=ls, lw=1.5, label=kernel)
    for wall, lw in (("gp-asm", 2.0), ("takeda", 1.0)):
        ax3.plot([], [], color="0.3", lw=lw, label=f"{_wall_name(wall)} (width)")
    ax3.axhline(COUETTE_EXACT_TOL, color="k", ls=":", lw=1.0,
                label=f"claim threshold {COUETTE_EXACT_TOL:g}")
    _log_limits(ax3, shown + [np.array([COUETTE_EXACT_TOL])])
    _label(ax3, "t", r"$|E_k/E_k(0) - 1|$", "GP-ASM and Takeda: gaussian3 vs gaussian",
           fontsize=6, log=True)
    _save(fig, path)
    return ("Couette flow from the exact steady state, MVT, dx/h = 0.5: kinetic-energy "
            "deviation (exact: 0, dashed). Middle: the first steps (as Fig. 8(b)), whose "
            "slope the U0M claim measures (dotted: fitted). Right: GP-ASM and Takeda are exact "
            "to rounding with the untruncated Gaussian (dashed) but not with gaussian3 (solid): "
            "the ghosts keep their fluid particle's x while the lattice shears, and pairs cross "
            "gaussian3's derivative jump at q = 3.")


def poiseuille_energy_figure(get, plan, path) -> str:
    """Poiseuille E_k/E_k(0) − 1 against t, GP-ASM, GP-U0M (Figs. 9-10) and Takeda, one curve per h.

    Parameters
    ----------
    get : callable
        ``get(case) -> dict``: the stored result of a case (raises NotRun when it has none).
    plan : Plan
        The resolution of the report.
    path : path-like
        The PNG file to write.

    Returns
    -------
    str
        The caption.
    """
    ladder = list(solver_settings(plan.level)["ladder"])
    walls = ("gp-asm", "gp-u0m", "takeda")
    fig = _new(len(walls), width=4.6)
    axes = dict(zip(walls, fig.subplots(1, len(walls))))
    for c in poiseuille_cases(plan, walls):
        r = get(c)
        i = ladder.index(c.p["h"])
        axes[c.p["wall"]].plot(r["t"], r["dev"], **{**_rung(i), "marker": None}, color=f"C{i}",
                               label=f"h = {c.p['h']:g}")
    for wall, ax in axes.items():
        _exact_zero(ax)
        _label(ax, "t", r"$E_k/E_k(0) - 1$", f"Poiseuille, MVT, {_wall_name(wall)}")
    _save(fig, path)
    return ("Poiseuille flow from the exact steady state (MVT, gaussian3, dx/h = 0.5): "
            "kinetic-energy deviation, one curve per h (exact: 0, dashed); note the U0M scale. "
            "Takeda (right) is not in the paper.")


def poiseuille_takeda_figure(get, plan, path) -> str:
    """|E_k/E_k(0) − 1| of Takeda next to GP-ASM and GP-U0M on Poiseuille, one panel per h.

    Parameters
    ----------
    get : callable
        ``get(case) -> dict``: the stored result of a case (raises NotRun when it has none).
    plan : Plan
        The resolution of the report.
    path : path-like
        The PNG file to write.

    Returns
    -------
    str
        The caption.
    """
    ladder = list(solver_settings(plan.level)["ladder"])
    fig = _new(len(ladder), width=4.2)
    axes = fig.subplots(1, len(ladder), squeeze=False)[0]
    finals = {}
    for ax, h in zip(axes, ladder):
        shown = []
        for c in poiseuille_cases(plan, ("gp-asm", "gp-u0m", "takeda")):
            if c.p["h"] != h:
                continue
            r = get(c)
            wall = c.p["wall"]
            t, dev = np.asarray(r["t"])[1:], np.abs(np.asarray(r["dev"])[1:])
            # Takeda nearly coincides with GP-ASM: dashed and dark, drawn over ASM's thick line
            ax.semilogy(t, np.where(dev > 0, dev, np.nan),
                        color="darkgreen" if wall == "takeda" else _WALL_COLORS[wall],
                        ls="--" if wall == "takeda" else "-", lw=3.0 if wall == "gp-asm" else 1.3,
                        label=_wall_name(wall))
            shown.append(dev)
            finals.setdefault(wall, []).append(float(dev[-1]) if dev.size else float("nan"))
        _log_limits(ax, shown)
        _label(ax, "t", r"$|E_k/E_k(0) - 1|$", f"Poiseuille, MVT, h = {h:g}", log=True)
    _save(fig, path)
    ratio = ", ".join(f"h = {h:g}: {t / a:.3g}" for h, t, a in
                      zip(ladder, finals.get("takeda", []), finals.get("gp-asm", [])))
    return ("Takeda's imaginary particles on Poiseuille flow (not in the paper), next to GP-ASM "
            "and GP-U0M: |E_k/E_k(0) − 1| on a log axis, one panel per h. Takeda/ASM final "
            f"deviation: {ratio}.")


def poiseuille_profile_figure(get, plan, path) -> str:
    """Final Poiseuille velocity against the exact profile at h = 0.02, dx/h = 0.5 (Fig. 11), and its error.

    Parameters
    ----------
    get : callable
        ``get(case) -> dict``: the stored result of a case (raises NotRun when it has none).
    plan : Plan
        The resolution of the report.
    path : path-like
        The PNG file to write.

    Returns
    -------
    str
        The caption.
    """
    fig = _new(2, width=4.8)
    ax1, ax2 = fig.subplots(1, 2)
    for c in profile_cases(plan):
        r = get(c)
        wall = c.p["wall"]
        y, u, ue = np.asarray(r["y"]), np.asarray(r["u"]), np.asarray(r["u_exact"])
        ax1.plot(y, u, marker=".", ms=3, lw=0.8, color=_WALL_COLORS[wall], label=_wall_name(wall))
        ax2.plot(y, (u - ue) / np.max(np.abs(ue)), marker=".", ms=3, lw=0.8,
                 color=_WALL_COLORS[wall], label=_wall_name(wall))
    ax1.plot(y, ue, "k--", lw=1.2, label="exact")
    _exact_zero(ax2)
    _label(ax1, "y / B", "u", f"Poiseuille, MVT, h/B = {PROFILE_H:g}, dx/h = 0.5")
    _label(ax2, "y / B", r"$(u - u_{exact}) / \max u_{exact}$", "error of the profile")
    _save(fig, path)
    return (f"Poiseuille velocity at the end of the run against the exact profile, "
            f"h/B = {PROFILE_H:g} (left), and its error relative to the centre-line velocity "
            "(right).")


# ----------------------------------------------------------------------------- discrete level

def discrete_gap_figure(get, plan, path, *, field: str) -> str:
    """Discrete lattice Laplacian near one wall against the continuous one, per wall and kernel.

    Rows: gaussian3 values, gaussian values (markers: row means on the lattice, one series per
    dx/h; line: the continuous ``sphverify.laplacian``; dashed: exact f''), and the gap
    |discrete − continuous| on a log axis for both kernels. Columns: wall models.

    Parameters
    ----------
    get : callable
        ``get(case) -> dict``: the stored result of a case (raises NotRun when it has none).
    plan : Plan
        The resolution of the report.
    path : path-like
        The PNG file to write.
    field : str
        Id of the manufactured field.

    Returns
    -------
    str
        The caption.
    """
    s = gap_settings(plan.level)
    ratios, kernels = s["dx_over_h"], s["kernels"]
    fig = _new(len(WALLS_STUDIED), width=4.4, height=3.2 * (len(kernels) + 1) / 1.0)
    grid = fig.subplots(len(kernels) + 1, len(WALLS_STUDIED), squeeze=False)
    worst = {(w, k): [0.0] * len(ratios) for w in WALLS_STUDIED for k in kernels}
    for j, wall in enumerate(WALLS_STUDIED):
        gap_ax = grid[-1][j]
        shown = []
        for row, kernel in enumerate(kernels):
            ax = grid[row][j]
            off = 0.0
            for i, ratio in enumerate(ratios):
                r = get(gap_case(field, wall, kernel, ratio))
                q, d, c = np.asarray(r["q"]), np.asarray(r["discrete"]), np.asarray(r["continuous"])
                ax.plot(q, d, ls="none", marker=_MARKERS[i], ms=6 - 1.5 * i, mfc="none",
                        color=f"C{i}", label=f"discrete, dx/h = {ratio:g}")
                gap = np.abs(d - c)
                worst[wall, kernel][i] = float(np.max(gap))
                off = max(off, float(np.max(np.abs(d - np.asarray(r["exact"])))))
                gap_ax.semilogy(q, np.where(gap > 0, gap, np.nan), color=f"C{i}", marker=_MARKERS[i],
                                ms=3, ls="-" if row == 0 else "--", lw=1.0,
                                label=f"{kernel}, dx/h = {ratio:g}")
                shown.append(gap)
            ax.plot(r["line_q"], r["line_continuous"], "k-", lw=1.2, label="continuous")
            ax.plot(q, np.asarray(r["exact"]), color="0.5", ls="--", lw=1.0, label="exact f″")
            _note(ax, f"max |discrete − f″| = {off:.2g}" + (" (rounding)" if off < 1e-9 else ""))
            _label(ax, "y / h", r"$\langle u_{yy}\rangle$",
                   f"{_wall_name(wall)}, {kernel}, {_field_name(field)}", legend=False)
        _log_limits(gap_ax, shown)
        _label(gap_ax, "y / h", "|discrete − continuous|", f"{_wall_name(wall)}: gap (both kernels)",
               log=True, legend=False)
    for ax in grid.flat:  # short titles: the 1e-15 multiplier of the rounding panels sits there
        ax.title.set_fontsize(9)
        ax.title.set_position((0.6, 1.0))
    # one legend per kind of panel, outside the grid
    fig.legend(*grid[0][0].get_legend_handles_labels(), loc="outside right upper", fontsize=7,
               title="values", title_fontsize=7)
    fig.legend(*grid[-1][0].get_legend_handles_labels(), loc="outside right lower", fontsize=7,
               title="gap", title_fontsize=7)
    _save(fig, path)
    text = "; ".join(f"{_wall_name(w)}: " + ", ".join(
        f"{k} " + " → ".join(f"{e:.1e}" for e in worst[w, k]) for k in kernels)
        for w in WALLS_STUDIED)
    return (f"Discrete SPH Laplacian (MVT) of {_field_name(field)} on the unsheared channel "
            f"lattice (row means, wall at y = 0) against the continuous integral, h = {GAP_H:g}, "
            f"dx/h = {', '.join(f'{r:g}' for r in ratios)}. Largest gap over y ≤ 4h, coarsest to "
            f"finest dx/h: {text}. A kink of the continued field at the wall keeps the gap "
            "algebraic in dx/h for both kernels; gaussian3's derivative jump at q = 3 adds a "
            "bias even in the bulk.")
