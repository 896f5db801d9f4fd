"""Solver-level cases and claims (the paper's Figures 8-11).

The channel runs of ``sphverify.simulate``; a run that raises is reported as a
failed case and its claims as ``failed`` (``reproduce --skip-solver`` leaves the
whole study out: ``not run (solver skipped)``). The thresholds below are fixed in
code, before any run, as for the continuous claims.

Conventions: x-periodic channel 0 <= y <= B = 1, L = 2, MVT, kernel ``gaussian3``
(the companion Couette runs: the untruncated ``gaussian``), dx/h = 0.5, started
from the exact steady profile; ``dev(t) = E_k(t)/E_k(0) - 1``
with E_k(0) the lattice energy of the exact profile, so a model that accepts the
exact solution gives dev = 0 to rounding.
"""
from __future__ import annotations

import numpy as np

from .._validate import choice
from ..solver.simulate import simulate
from ..verification.convergence import observed_order
from .cases import Case, CaseKind, register_kind
from .claims import AGREES, DISAGREES, Claim, Outcome

__all__ = ["solver_settings", "run_case", "solver_cases", "channel_case",
           "couette_cases", "couette_companion_cases", "poiseuille_cases", "profile_cases",
           "initial_slope", "SOLVER_CLAIMS"]

# ----------------------------------------------------------------------------- thresholds
#: Couette, ASM and Takeda: max_t |dev(t)| at or below this (the exact solution is accepted).
COUETTE_EXACT_TOL = 1e-9
#: Couette, U0M: initial slope d dev/dt from the first SLOPE_STEPS steps, negative at every h,
#: and the fitted p in |slope| ~ C h^p at most SLOPE_EXPONENT_MAX (it does not vanish with h).
SLOPE_STEPS = 10
SLOPE_EXPONENT_MAX = 0.5
#: Poiseuille: |dev(t_end)| of U0M at least ASM_RATIO_MIN times that of ASM at every h (the
#: paper: "around 10 times"), and both smaller at the finest h than at the coarsest.
ASM_RATIO_MIN = 5.0
#: Poiseuille, ASM at h = PROFILE_H, dx/h = 0.5: max|u - u_exact| / max|u_exact| at most this.
PROFILE_H = 0.02
PROFILE_TOL = 1e-2

KERNEL = "gaussian3"
#: Kernel of the companion Couette runs: the untruncated Gaussian (no derivative jump anywhere),
#: with which GP-ASM and Takeda keep Couette exact on the sheared lattice.
COMPANION_KERNEL = "gaussian"
DX_OVER_H = 0.5
#: Per level: the h ladder and the end times (None: the paper's stopping criterion, eq. 16).
#: Quick keeps the h = 0.02 Poiseuille runs short (about 25 ms a step here: 0.5 time units is
#: ~1100 steps, under half a minute each); full runs them to the paper's criterion.
_SETTINGS = {
    "quick": {"ladder": (0.1, 0.05), "couette_t_end": 1.0, "poiseuille_t_end": 2.0,
              "profile_t_end": 0.5},
    "full": {"ladder": (0.1, 0.05, 0.025, 0.02), "couette_t_end": 4.0, "poiseuille_t_end": None,
             "profile_t_end": None},
}
#: Stored time series are thinned to about this many samples (the first steps are all kept).
_MAX_SAMPLES = 2000


def solver_settings(level: str) -> dict:
    """The solver study of `level`.

    Parameters
    ----------
    level : {"quick", "full"}
        The report's level.

    Returns
    -------
    dict
        ``"ladder"`` (h values) and the end times ``"couette_t_end"``, ``"poiseuille_t_end"``,
        ``"profile_t_end"`` (None: the paper's stopping criterion).
    """
    return _SETTINGS[choice("level", level, _SETTINGS)]


def _thin(n: int) -> np.ndarray:
    keep = np.unique(np.concatenate([np.arange(min(n, 4 * SLOPE_STEPS)),
                                     np.linspace(0, n - 1, min(n, _MAX_SAMPLES)).astype(int)]))
    return keep


def run_case(p: dict) -> dict:
    """One channel run; the JSON result keeps dev(t), the final profile and the run's cost.

    Parameters
    ----------
    p : dict
        The parameters of a ``channel-run`` case (:func:`channel_case`).

    Returns
    -------
    dict
        ``t``, ``dev`` (thinned to about 2000 samples, the first steps all kept), the final
        ``y``, ``u``, ``u_exact``, and ``steps``, ``wall_time``.
    """
    r = simulate(p["scene"], p["wall"], p["operator"], kernel=p["kernel"], h=p["h"],
                 dx_over_h=p["dx_over_h"], start="steady", t_end=p["t_end"])
    e = np.asarray(r.kinetic_energy, dtype=float)
    keep = _thin(e.size)
    return {"t": np.asarray(r.times)[keep].tolist(), "dev": (e[keep] / e[0] - 1.0).tolist(),
            "y": np.asarray(r.y).tolist(), "u": np.asarray(r.u).tolist(),
            "u_exact": np.asarray(r.u_exact).tolist(), "steps": int(r.steps),
            "wall_time": float(r.wall_time)}


register_kind(CaseKind("channel-run", run_case))


def channel_case(scene, wall, h, t_end, *, operator="mvt", kernel=KERNEL) -> Case:
    """A ``channel-run`` case (kernel: the paper's ``gaussian3`` unless told), at dx/h = DX_OVER_H.

    Parameters
    ----------
    scene, wall : str
        Ids of the scene and the wall model.
    h : float
        Smoothing length (B = 1).
    t_end : float or None
        End time; None: the paper's stopping criterion.
    operator : str, optional
        Id of the viscous operator.
    kernel : str, optional
        Kernel id.

    Returns
    -------
    Case
    """
    return Case.make("channel-run", scene=scene, wall=wall, operator=operator, kernel=kernel,
                     h=float(f"{h:.15g}"), dx_over_h=DX_OVER_H,
                     t_end=None if t_end is None else float(t_end))


def couette_cases(plan, walls=("gp-asm", "takeda", "gp-u0m"), *, kernel=KERNEL):
    """Couette runs of `plan` for `walls`, every h of the solver ladder.

    Parameters
    ----------
    plan : Plan
        The resolution of the report.
    walls : sequence of str, optional
        Wall model ids.
    kernel : str, optional
        Kernel id.

    Returns
    -------
    list of Case
    """
    s = solver_settings(plan.level)
    return [channel_case("couette", w, h, s["couette_t_end"], kernel=kernel)
            for w in walls for h in s["ladder"]]


def couette_companion_cases(plan):
    """The GP-ASM and Takeda Couette runs again with :data:`COMPANION_KERNEL` (not in the paper).

    Parameters
    ----------
    plan : Plan
        The resolution of the report (its ``level`` selects :func:`solver_settings`).

    Returns
    -------
    list of Case
    """
    return couette_cases(plan, ("gp-asm", "takeda"), kernel=COMPANION_KERNEL)


def poiseuille_cases(plan, walls=("gp-asm", "gp-u0m", "takeda")):
    """Poiseuille runs of `plan` for `walls` (Takeda: not in the paper, drawn for comparison).

    Parameters
    ----------
    plan : Plan
        The resolution of the report.
    walls : sequence of str, optional
        Wall model ids.

    Returns
    -------
    list of Case
    """
    s = solver_settings(plan.level)
    return [channel_case("poiseuille", w, h, s["poiseuille_t_end"])
            for w in walls for h in s["ladder"]]


def profile_cases(plan):
    """The Poiseuille runs at h = PROFILE_H of Figure 11, ASM first.

    Parameters
    ----------
    plan : Plan
        The resolution of the report (its ``level`` selects :func:`solver_settings`).

    Returns
    -------
    list of Case
    """
    return [channel_case("poiseuille", w, PROFILE_H, solver_settings(plan.level)["profile_t_end"])
            for w in ("gp-asm", "gp-u0m")]


def solver_cases(plan) -> list[Case]:
    """Every solver case of `plan`, each once.

    Parameters
    ----------
    plan : Plan
        The resolution of the report (its ``level`` selects :func:`solver_settings`).

    Returns
    -------
    list of Case
    """
    return list(dict.fromkeys(couette_cases(plan) + couette_companion_cases(plan)
                              + poiseuille_cases(plan) + profile_cases(plan)))


def initial_slope(t, dev) -> float:
    """Least-squares slope of dev(t) over the first SLOPE_STEPS steps.

    Parameters
    ----------
    t : array_like
        Times, from 0.
    dev : array_like
        E_k/E_k(0) - 1 at `t`.

    Returns
    -------
    float
    """
    t, dev = np.asarray(t[:SLOPE_STEPS + 1]), np.asarray(dev[:SLOPE_STEPS + 1])
    return float(np.polyfit(t, dev, 1)[0])


def _asm_takeda_couette(plan):
    """The paper's Couette runs of the two models it calls exact (gaussian3)."""
    return couette_cases(plan, ("gp-asm", "takeda"))


def _couette_exact_with(cases_of):
    """Decide "max_t |dev| <= COUETTE_EXACT_TOL" over the runs ``cases_of(plan)``."""
    def decide(get, plan):
        worst, where = 0.0, ""
        for c in cases_of(plan):
            d = float(np.max(np.abs(get(c)["dev"])))
            if d >= worst:
                worst, where = d, f"{c.p['wall']}, h = {c.p['h']:g}"
        kernel = cases_of(plan)[0].p["kernel"]
        return Outcome(AGREES if worst <= COUETTE_EXACT_TOL else DISAGREES,
                       f"{kernel}: largest max_t |E_k/E_k(0) − 1| = {worst:.1e} ({where})",
                       {"max_dev": worst, "kernel": kernel})
    return decide


def _couette_slope(get, plan):
    cases = couette_cases(plan, ("gp-u0m",))
    h = np.array([c.p["h"] for c in cases])
    slopes = np.array([initial_slope(get(c)["t"], get(c)["dev"]) for c in cases])
    p = observed_order(h, np.abs(slopes)).order if np.all(slopes != 0) else float("inf")
    ok = bool(np.all(slopes < 0)) and p <= SLOPE_EXPONENT_MAX
    text = ", ".join(f"h = {hi:g}: {si:.4g}" for hi, si in zip(h, slopes))
    return Outcome(AGREES if ok else DISAGREES, f"initial slopes {text}; |slope| ~ h^{p:.3f}",
                   {"slopes": slopes.tolist(), "exponent": p})


def _poiseuille_ratio(get, plan):
    s = solver_settings(plan.level)
    dev = {w: np.array([abs(get(channel_case("poiseuille", w, h, s["poiseuille_t_end"]))["dev"][-1])
                        for h in s["ladder"]]) for w in ("gp-asm", "gp-u0m")}
    ratio = dev["gp-u0m"] / dev["gp-asm"]
    shrink = all(d[-1] < d[0] for d in dev.values())
    ok = bool(np.all(ratio >= ASM_RATIO_MIN)) and shrink
    text = ", ".join(f"h = {h:g}: {r:.3g}" for h, r in zip(s["ladder"], ratio))
    return Outcome(AGREES if ok else DISAGREES,
                   f"U0M/ASM final |dev| ratio {text}; both shrink with h: {shrink}",
                   {"ratio": ratio.tolist(), "asm": dev["gp-asm"].tolist(),
                    "u0m": dev["gp-u0m"].tolist()})


def _poiseuille_profile(get, plan):
    r = get(profile_cases(plan)[0])
    u, ue = np.asarray(r["u"]), np.asarray(r["u_exact"])
    err = float(np.max(np.abs(u - ue)) / np.max(np.abs(ue)))
    return Outcome(AGREES if err <= PROFILE_TOL else DISAGREES,
                   f"ASM max|u − u_exact|/max u_exact = {err:.2e}", {"relative_error": err})


SOLVER_CLAIMS = (
    Claim("couette-asm-takeda-exact",
          "Couette flow: GP-ASM and Takeda accept the exact (linear) solution exactly.",
          lambda: f"max_t |E_k/E_k(0) − 1| ≤ {COUETTE_EXACT_TOL:g}, every h (MVT)",
          "solver", "couette_energy.png", _asm_takeda_couette,
          _couette_exact_with(_asm_takeda_couette), "V.D2, V.D3"),
    Claim("couette-asm-takeda-exact-gaussian",
          "Companion (not in the paper): with the untruncated Gaussian, GP-ASM and Takeda accept "
          "Couette exactly; the gaussian3 loss is its dW/dq jump at q = 3, crossed once the "
          "lattice shears (ghosts keep their fluid particle's x, with mirrored u).",
          lambda: (f"max_t |E_k/E_k(0) − 1| ≤ {COUETTE_EXACT_TOL:g}, every h (MVT, kernel "
                   f"{COMPANION_KERNEL})"),
          "solver", "couette_energy.png", couette_companion_cases,
          _couette_exact_with(couette_companion_cases), "V.D2 (companion)"),
    Claim("couette-u0m-finite-slope",
          "Couette flow: GP-U0M loses energy with a finite initial slope that does not vanish "
          "with h.",
          lambda: (f"slope of E_k/E_k(0) over the first {SLOPE_STEPS} steps < 0 at every h and "
                   f"p in |slope| ~ h^p ≤ {SLOPE_EXPONENT_MAX:g}"),
          "solver", "couette_energy.png", lambda plan: couette_cases(plan, ("gp-u0m",)),
          _couette_slope, "V.D2, Fig. 8"),
    Claim("poiseuille-asm-smaller",
          "Poiseuille flow: the ASM energy deviation is about ten times smaller than U0M's, "
          "and both shrink with h.",
          lambda: (f"|dev(t_end)| U0M/ASM ≥ {ASM_RATIO_MIN:g} at every h, and finest < coarsest "
                   "for both"),
          "solver", "poiseuille_energy.png", lambda plan: poiseuille_cases(plan, ("gp-asm", "gp-u0m")),
          _poiseuille_ratio,
          "V.E2, Figs. 9-10"),
    Claim("poiseuille-asm-profile",
          f"Poiseuille flow: the ASM velocity error is negligible at h = {PROFILE_H:g}, dx/h = 0.5.",
          lambda: f"max|u − u_exact| / max u_exact ≤ {PROFILE_TOL:g}",
          "solver", "poiseuille_profile.png", profile_cases, _poiseuille_profile,
          "V.E2, Fig. 11"),
)
