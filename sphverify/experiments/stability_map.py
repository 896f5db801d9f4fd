r"""Measured time-step limits of the channel solvers against the von Neumann estimates.

For each scene, wall model, operator, kernel, h and dx/h, the largest stable C in
:math:`dt = C h^2/\nu` is found by bisection on actual runs of
:func:`sphverify.simulate` started from the exact steady state with a seeded
checkerboard. A run at C is **stable** when, after a fixed number N of steps
(default :data:`STEPS` = 1000), no value is non-finite and

.. math:: d(C) = \max\bigl(\lVert\bar u_C - \bar u_{C/4}\rVert_\infty,\;
          |\sigma_C - \sigma_{C/4}|\bigr) \le \mathrm{tol}\cdot U,

where :math:`\bar u` is the row-mean profile, :math:`\sigma` the largest spread of
the velocity within a lattice row (it carries the modes that vary along x, which
the row means cancel), the C/4 run is the same run (same end time, same seed) with
four times more steps, U the largest steady velocity and tol = :data:`TOL` = 0.1.
It is a stability test, not an accuracy test: tol lies above the O(dt) difference
of two stable runs (measured up to 6e-2 U on the row solver with 2h-support kernels
at dx/h = 1, whose row sums swing as the lattice shears; ~1e-3 U with ``gaussian3``)
and far below an unstable mode grown from its seed.

Detection: a mode amplified by :math:`|g| = 1 + 2\delta` per step grows by
:math:`|g|^N`. The seed :math:`\varepsilon U` (:data:`PERTURBATION` = 1e-4) of the
checkerboard's own wavenumber passes tol once :math:`|g|^N > 10^3`, i.e. for
:math:`\delta > \ln 10^3/(2N) = 0.35\,\%`; a mode the checkerboard does not
project on (MCGVT's critical mode has :math:`k_x < \pi/dx`) starts from rounding
(~1e-16 U) and passes tol for :math:`\delta > \ln 10^{15}/(2N) = 1.7\,\%`. A run
above the limit by more than that is always detected; the measured limit can
exceed the true one by at most that margin plus the bisection bracket
(:data:`REL_WIDTH` = 1 %).

Estimates: :func:`sphverify.solver.stability.stability_bound` on the unsheared
lattice (all :math:`k_x`, and :math:`k_x = 0` alone, the row-reduced solver's),
and the same on the sheared lattices the run visits (rows displaced by
:math:`u_j t` at sample times; the step matrix is symmetric, so C below the
minimum over the visited configurations is stable).

What the maps show (h = 0.1, ``gaussian3``; tests/experiments/test_stability_map.py): row
solver and MVT: measured = estimate within 0.2 %. MCGVT's critical mode varies along x
(k_x dx/pi ~ 0.6, not the checkerboard), so the row solver runs stably at 1.5-3x the
particle bound. The particle lattice shears, which turns an x-varying mode's phase from
row to row: the frozen bound is only sufficient, and the measured particle limit
exceeds it by up to 14 % for MCGVT on Couette (du/dy = 1 everywhere), 2-4 % on
Poiseuille, 0.1 % for MVT at dx/h = 0.5 (3-7 % at dx/h = 1). Running 3000 instead of
1000 steps leaves these limits unchanged: a real effect, not slow detection.
"""
from __future__ import annotations

import json
import math
import time
from pathlib import Path

import numpy as np

from ..errors import InputError
from .._io import atomic_write_text
from ..scenes import SCENES
from ..scenes.simulate import simulate
from ..solver.discrete import Channel
from ..solver.stability import row_stability_bound, shear_shifts, stability_bound

__all__ = ["stability_map", "stable_run", "von_neumann", "bisect_limit", "case_key",
           "STEPS", "TOL", "PERTURBATION", "REL_WIDTH", "MORRIS_C", "SOLVERS"]

#: Steps of every trial run (the C/4 reference takes 4 STEPS).
STEPS = 1000
#: Largest allowed distance d(C) / U from the C/4 run.
TOL = 0.1
#: Amplitude, in units of U, of the seeded checkerboard.
PERTURBATION = 1e-4
#: Bisection stops when hi / lo <= 1 + REL_WIDTH.
REL_WIDTH = 0.01
#: The viscous time-step criterion of Morris, Fox & Zhu (1997): dt <= 0.125 h^2 / nu.
MORRIS_C = 0.125
#: Solvers a map can be measured with.
SOLVERS = ("particles", "rows")
#: A run whose velocity or row spread exceeds this (in U) is unstable without a reference run: a
#: stable run stays near the discrete steady state, which can differ from the exact one by O(U)
#: (a large bulk bias with few neighbours), never by 1000 U.
_GROSS = 1e3


def _velocity_scale(sc, channel) -> float:
    return float(np.max(np.abs(sc.steady(channel.lattice.y_rows))))


def stable_run(scene, wall, operator, kernel, h, dx_over_h, dt_factor, *, solver="particles", steps=STEPS,
               tol=TOL, perturbation=PERTURBATION, eta2=0.0) -> dict:
    """One trial of the bisection: is the run at `dt_factor` stable?

    Parameters
    ----------
    scene, wall, operator, kernel, h, dx_over_h, eta2
        As :func:`sphverify.simulate`.
    dt_factor : float
        C, > 0.
    solver : {"particles", "rows"}
    steps : int
        N, the number of steps of the run at C (its C/4 reference takes 4N).
    tol : float
        Largest stable d(C) / U (module docstring).
    perturbation : float
        Checkerboard amplitude in units of U.

    Returns
    -------
    dict
        ``{"C", "stable", "diverged", "distance", "spread", "spread_ref", "steps", "stopped_at"}``;
        ``distance`` is d(C)/U (None when the run diverged or its velocity exceeded
        1000 U, which is unstable without a reference run). The run is first made
        N/10, N/4 and N/2 steps long, and stopped (``stopped_at``) at the first
        of these that diverged or exceeded 1000 U.
    """
    sc = SCENES.resolve(scene, "scene")
    ch = Channel(wall, operator, kernel, h, dx_over_h, L=sc.L, B=sc.B, eta2=eta2)
    U = _velocity_scale(sc, ch)
    def run(c, n):
        t_end = n * c * h * h / sc.nu        # the C/4 reference: 4N steps to the same end time
        with np.errstate(all="ignore"):     # an unstable run may overflow before it turns non-finite
            try:
                r = simulate(sc, wall, operator, kernel, h, dx_over_h, "steady", t_end, c, eta2=eta2,
                             allow_unstable=True, solver=solver, perturbation=perturbation * U)
            except FloatingPointError:       # DivergedError: a non-finite velocity
                return None
        if not (np.all(np.isfinite(r.u)) and math.isfinite(r.u_row_spread)):
            return None
        return r

    def gross(r):
        with np.errstate(all="ignore"):
            return not max(float(np.max(np.abs(r.u))), r.u_row_spread) / U <= _GROSS

    rec = {"C": float(dt_factor), "steps": int(steps), "stable": False, "diverged": False,
           "distance": None, "spread": None, "spread_ref": None, "stopped_at": None}
    # shorter runs first: a fast-growing mode is caught at 1000 U long before it reaches ~1e14 U,
    # where the x-offsets u t of the rows lose every digit (mod dx of a huge number is garbage)
    for n in [k for k in (steps // 10, steps // 4, steps // 2) if k > 0] + [steps]:
        r = run(dt_factor, n)
        if r is None or gross(r):
            rec["diverged"] = r is None
            rec["stopped_at"] = n
            if r is not None:
                rec["spread"] = r.u_row_spread / U
            return rec
    rec["spread"] = r.u_row_spread / U
    ref = run(dt_factor / 4.0, 4 * steps)
    if ref is None:
        raise InputError(f"the C/4 reference run at {dt_factor / 4:.4g} diverged: `dt_factor` "
                         f"{dt_factor!r} is far above any stable value")
    rec["spread_ref"] = ref.u_row_spread / U
    d = max(float(np.max(np.abs(r.u - ref.u))), abs(r.u_row_spread - ref.u_row_spread)) / U
    rec["distance"] = d
    rec["stable"] = bool(d <= tol)
    return rec


def bisect_limit(is_stable, guess, *, rel_width=REL_WIDTH, start_width=0.05, max_trials=40):
    """Bracket the largest stable C around `guess` and bisect (geometrically) to hi/lo <= 1 + rel_width.

    `is_stable(C)` returns a trial record with a boolean ``"stable"``. Returns
    ``(lo, hi, trials)``: lo the largest stable C tried, hi the smallest unstable
    one above it (``math.inf`` if none was found within `max_trials`).
    """
    trials = []

    def test(c):
        rec = is_stable(c)
        trials.append(rec)
        return rec["stable"]

    lo, hi = guess * (1.0 - start_width), guess * (1.0 + start_width)
    while not test(lo):                    # expand down until a stable C is found
        hi, lo = lo, lo * (1.0 - 4 * start_width)
        if len(trials) >= max_trials or lo < 1e-6 * guess:
            return 0.0, hi, trials
    if hi > lo * (1.0 + 1e-12) and not any(t["C"] == hi for t in trials):
        while test(hi):                    # expand up until an unstable C is found
            lo, hi = hi, hi * (1.0 + 4 * start_width)
            if len(trials) >= max_trials:
                return lo, math.inf, trials
    while hi / lo > 1.0 + rel_width and len(trials) < max_trials:
        mid = math.sqrt(lo * hi)
        if test(mid):
            lo = mid
        else:
            hi = mid
    return lo, hi, trials


def _sample_times(t_end, n):
    # golden-ratio points of [0, t_end]: no resonance with the shear period of Couette (t = 1, 2)
    phi = (math.sqrt(5.0) - 1.0) / 2.0
    return [t_end * ((i * phi) % 1.0) for i in range(n)]


def von_neumann(scene, wall, operator, kernel, h, dx_over_h, *, shear_samples=8, steps=STEPS,
                eta2=0.0) -> dict:
    """The von Neumann estimates of one case, unsheared and along the shearing of its run.

    Returns
    -------
    dict
        ``all_kx``: the bound over every x-wavenumber (the particle solver's),
        ``rows``: the k_x = 0 bound (the row-reduced solver's), ``kx_critical``,
        ``kx`` and ``per_kx`` (the bound of each k_x), and ``sheared`` with the
        min / max of both bounds over `shear_samples` configurations of the
        lattice displaced by the steady profile at times in [0, t_end], t_end the
        run length at the unsheared all-k_x bound (empty without samples).
    """
    sc = SCENES.resolve(scene, "scene")
    ch = Channel(wall, operator, kernel, h, dx_over_h, L=sc.L, B=sc.B, eta2=eta2)
    b = stability_bound(ch)
    out = {"all_kx": b.dt_factor_max, "rows": b.dt_factor_rows, "kx_critical": b.kx, "row_critical": b.row,
           "kx": list(b.kx_all), "per_kx": list(b.dt_factor_kx), "sheared": {}}
    if shear_samples:
        u_rows = sc.steady(ch.lattice.y_rows)
        t_end = steps * b.dt_factor_max * h * h / sc.nu
        alls, rows = [], []
        for t in _sample_times(t_end, shear_samples):
            rs, ws = shear_shifts(ch, u_rows, t, (sc.U_bottom, sc.U_top))
            alls.append(stability_bound(ch, row_shift=rs, wall_shift=ws).dt_factor_max)
            rows.append(row_stability_bound(ch, row_shift=rs, wall_shift=ws))
        out["sheared"] = {"samples": shear_samples, "t_end": t_end, "all_kx_min": min(alls),
                          "all_kx_max": max(alls), "rows_min": min(rows), "rows_max": max(rows)}
    return out


def case_key(scene, wall, operator, kernel, h, dx_over_h, solver) -> str:
    """The case's key in the map: ``scene/wall/operator/kernel/h/dx_over_h/solver``."""
    return f"{scene}/{wall}/{operator}/{kernel}/h={h:g}/dxh={dx_over_h:g}/{solver}"


def _load(path, settings):
    try:
        data = json.loads(Path(path).read_text())
    except (OSError, ValueError):
        return {}
    if not isinstance(data, dict) or data.get("settings") != settings:
        return {}                           # other settings: nothing finished is reusable
    cases = data.get("cases")
    return cases if isinstance(cases, dict) else {}


def stability_map(scenes, walls, operators, kernels, hs, dx_over_hs, *, solver="particles", steps=STEPS,
                  tol=TOL, perturbation=PERTURBATION, rel_width=REL_WIDTH, shear_samples=8, out=None,
                  progress=None) -> dict:
    r"""Measured largest stable C per case, next to the von Neumann estimates and 0.125.

    Parameters
    ----------
    scenes, walls, operators, kernels : sequence of str
        Ids (``couette``/``poiseuille``; ``gp-asm``, ``gp-u0m``, ``ffp``, ``takeda``;
        ``mvt``, ``mcgvt``; any of ``KERNELS``). Every combination is one case.
    hs, dx_over_hs : sequence of float
        Smoothing lengths and dx/h (B/dx and L/dx must be integers).
    solver : {"particles", "rows"}
        The solver measured; its estimate is ``all_kx`` (particles) or ``rows``.
    steps, tol, perturbation, rel_width
        The stability criterion and the bisection resolution (module docstring).
    shear_samples : int
        Sheared configurations per case for the sheared estimates (0: none).
    out : path-like, optional
        JSON file updated atomically after every case; cases already in it (same
        settings) are not recomputed, so an interrupted map loses nothing finished.
    progress : callable, optional
        Called with (key, record) after each case.

    Returns
    -------
    dict
        ``{"settings": {...}, "cases": {key: record}}``, JSON-serialisable. A record
        holds the case's parameters, ``c_max`` (largest stable C measured),
        ``bracket`` [lo, hi], ``trials``, ``von_neumann`` (:func:`von_neumann`),
        ``estimate`` (the solver's bound), ``measured_over_estimate``,
        ``over_0125`` (c_max / 0.125) and ``seconds``.

    Raises
    ------
    InputError
        Unknown solver, empty or invalid sequences, steps < 1, tol or perturbation <= 0.
    """
    if solver not in SOLVERS:
        raise InputError(f"unknown `solver` {solver!r}; valid: {', '.join(SOLVERS)}")
    if int(steps) != steps or steps < 1:
        raise InputError(f"`steps` must be an integer >= 1, got {steps!r}")
    for name, v in (("tol", tol), ("perturbation", perturbation), ("rel_width", rel_width)):
        if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
            raise InputError(f"`{name}` must be finite and > 0, got {v!r}")
    axes = {"scenes": scenes, "walls": walls, "operators": operators, "kernels": kernels, "hs": hs,
            "dx_over_hs": dx_over_hs}
    for name, seq in axes.items():
        if isinstance(seq, str) or len(seq) == 0:
            raise InputError(f"`{name}` must be a non-empty sequence, got {seq!r}")
    settings = {"solver": solver, "steps": int(steps), "tol": float(tol), "perturbation": float(perturbation),
                "rel_width": float(rel_width), "shear_samples": int(shear_samples), "gross": _GROSS,
                "stages": [0.1, 0.25, 0.5, 1.0], "reference": "C/4, same end time"}
    cases = _load(out, settings) if out is not None else {}
    result = {"settings": settings, "cases": cases}
    for sc_id in scenes:
        for wall in walls:
            for op in operators:
                for kernel in kernels:
                    for h in hs:
                        for r in dx_over_hs:
                            key = case_key(sc_id, wall, op, kernel, h, r, solver)
                            if key in cases:
                                continue
                            rec = _measure(sc_id, wall, op, kernel, float(h), float(r), solver, int(steps),
                                           float(tol), float(perturbation), float(rel_width),
                                           int(shear_samples))
                            cases[key] = rec
                            if out is not None:
                                atomic_write_text(Path(out), json.dumps(result, indent=1))
                            if progress is not None:
                                progress(key, rec)
    if out is not None:
        atomic_write_text(Path(out), json.dumps(result, indent=1))
    return result


def _measure(sc_id, wall, op, kernel, h, r, solver, steps, tol, perturbation, rel_width, shear_samples):
    clock = time.perf_counter()
    vn = von_neumann(sc_id, wall, op, kernel, h, r, shear_samples=shear_samples, steps=steps)
    estimate = vn["all_kx"] if solver == "particles" else vn["rows"]

    def trial(c):
        return stable_run(sc_id, wall, op, kernel, h, r, c, solver=solver, steps=steps, tol=tol,
                          perturbation=perturbation)

    lo, hi, trials = bisect_limit(trial, estimate, rel_width=rel_width)
    return {"scene": sc_id, "wall": wall, "operator": op, "kernel": kernel, "h": h, "dx_over_h": r,
            "solver": solver, "c_max": lo, "bracket": [lo, hi if math.isfinite(hi) else None],
            "trials": trials, "von_neumann": vn, "estimate": estimate,
            "measured_over_estimate": lo / estimate, "over_0125": lo / MORRIS_C,
            "seconds": time.perf_counter() - clock}
