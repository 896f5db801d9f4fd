"""``sphverify stress``: measured time-step limits and disorder studies, as JSON, Markdown and figures.

Writes into ``--out``:

- ``stability/<solver>.json``: the incremental maps of
  :func:`sphverify.experiments.stability_map.stability_map` (updated atomically after
  every case: an interrupted run loses nothing finished; a rerun continues);
- ``stress.json``: everything (level, settings, both maps, the disorder studies);
- ``stress.md``: a summary with the table of measured limits against 0.125 and
  the von Neumann estimates;
- ``figures/stability_<solver>.png`` and, when :mod:`sphverify.experiments.disorder`
  is importable, ``figures/disorder.png`` and ``figures/few_neighbours.png``.

Figures are drawn on ``matplotlib.figure.Figure`` with the Agg canvas, never pyplot.
"""
from __future__ import annotations

import argparse
import json
import math
import time
from pathlib import Path

import numpy as np

from ..errors import InputError
from ..kernels import KERNELS
from .._io import atomic_write_text, check_writable

__all__ = ["add_stress_parser", "run_stress", "stress_report", "STRESS_LEVELS", "stability_figure",
           "disorder_figure", "few_neighbours_figure", "stability_markdown"]

_WALLS = ("gp-asm", "gp-u0m", "ffp", "takeda")
_OPERATORS = ("mvt", "mcgvt")
_SCENES = ("couette", "poiseuille")

#: Per level: the grids of the two stability maps and the settings of the disorder studies.
#: ``tiny`` (not listed in --help) exists for the command's own tests.
STRESS_LEVELS = {
    "tiny": {
        "maps": {"rows": dict(scenes=("couette",), walls=("gp-asm", "takeda"), operators=_OPERATORS,
                              kernels=("gaussian3",), hs=(0.1,), dx_over_hs=(1.0,)),
                 "particles": dict(scenes=("couette",), walls=("gp-asm",), operators=("mvt",),
                                   kernels=("gaussian3",), hs=(0.1,), dx_over_hs=(1.0,))},
        "steps": 300, "shear_samples": 2, "rel_width": 0.03,
        "disorder": dict(fields=("linear", "quadratic"), walls=("gp-asm", "gp-u0m"), operators=("mvt",),
                         h=0.1, eps=(0.0, 0.3), seeds=range(2), level="quick", poiseuille=False,
                         relaxed=False),
        "few_neighbours": dict(fields=("linear",), walls=("gp-asm", "gp-u0m"), operators=("mvt",),
                               kernels=("gaussian3",), h=0.1, dx_over_h=(0.5, 1.0), eps=(0.0,),
                               seeds=range(1), level="quick", poiseuille=False),
    },
    "quick": {
        "maps": {"rows": dict(scenes=_SCENES, walls=_WALLS, operators=_OPERATORS, kernels=None, hs=(0.1,),
                              dx_over_hs=(0.5, 1.0)),
                 "particles": dict(scenes=_SCENES, walls=_WALLS, operators=_OPERATORS, kernels=("gaussian3",),
                                   hs=(0.1,), dx_over_hs=(1.0,))},
        "steps": 1000, "shear_samples": 8, "rel_width": 0.01,
        "disorder": dict(level="quick"), "few_neighbours": dict(level="quick"),
    },
    "full": {
        "maps": {"rows": dict(scenes=_SCENES, walls=_WALLS, operators=_OPERATORS, kernels=None, hs=(0.1, 0.05),
                              dx_over_hs=(0.5, 1.0)),
                 "particles": dict(scenes=_SCENES, walls=_WALLS, operators=_OPERATORS, kernels=None,
                                   hs=(0.1,), dx_over_hs=(0.5, 1.0))},
        "steps": 1000, "shear_samples": 16, "rel_width": 0.01,
        "disorder": dict(level="full"), "few_neighbours": dict(level="full"),
    },
}

_OP_NAMES = {"mvt": "MVT", "mcgvt": "MCGVT"}
_WALL_COLORS = {"gp-asm": "C0", "gp-u0m": "C3", "ffp": "C1", "takeda": "C2"}
_DPI = 110


def add_stress_parser(sub):
    """Add ``stress`` to an argparse sub-parser set; ``args.run(args)`` then runs it."""
    p = sub.add_parser(
        "stress",
        help="stress tests of numerical stability: measured time-step limits, disordered particles",
        description="Measure the largest stable C in dt = C h^2/nu by bisection on actual channel runs "
                    "(particle and row-reduced solvers) for every wall model, operator and kernel, "
                    "next to the von Neumann estimates and the 0.125 criterion; run the disorder and "
                    "few-neighbour studies when available. Writes stress.json, stress.md and figures "
                    "into DIR; finished stability cases are kept (stability/<solver>.json), so a rerun "
                    "continues an interrupted one.")
    p.add_argument("--level", default="quick", choices=list(STRESS_LEVELS), metavar="{quick,full}",
                   help="quick: h = 0.1, all kernels on the row solver, gaussian3 on the particle "
                        "solver (a few minutes); full: h in {0.1, 0.05}, every kernel on both "
                        "(an hour or more) (default: %(default)s)")
    p.add_argument("--out", default="sphverify-stress", metavar="DIR",
                   help="output directory (default: %(default)s)")
    p.add_argument("--skip-disorder", action="store_true", help="leave out the disorder studies")
    p.add_argument("--solver", choices=("particles", "rows"), action="append", help=argparse.SUPPRESS)
    p.set_defaults(run=run_stress)
    return p


def run_stress(args) -> int:
    def progress(key, rec):
        print(f"{key}: C_max = {rec['c_max']:.4f} (estimate {rec['estimate']:.4f}, "
              f"x{rec['c_max'] / 0.125:.2f} of 0.125)", flush=True)

    try:
        result = stress_report(args.out, level=args.level, disorder=not args.skip_disorder,
                               solvers=tuple(args.solver) if args.solver else ("rows", "particles"),
                               progress=progress)
    except KeyboardInterrupt:
        import sys

        print(f"sphverify: interrupted; finished stability cases are kept in {args.out}/stability, "
              f"rerun the same command to continue", file=sys.stderr)
        return 130
    print(f"wrote {result['files']['json']}, {result['files']['markdown']} and "
          f"{len(result['files']['figures'])} figure(s)")
    return 0


# ------------------------------------------------------------------------------------------ run
def _call_tolerant(fn, kwargs):
    """Call a study with the level's keywords; fall back to ``level`` alone if its signature differs."""
    try:
        return fn(**kwargs)
    except TypeError:
        return fn(level=kwargs.get("level", "quick"))


def stress_report(out, *, level="quick", disorder=True, solvers=("rows", "particles"), progress=None) -> dict:
    """Run the stress studies of `level` and write ``stress.json``, ``stress.md`` and the figures into `out`.

    Parameters
    ----------
    out : path-like
        Output directory (created; checked writable before any computation).
    level : {"quick", "full"}
    disorder : bool
        Run ``sphverify.experiments.disorder`` studies if the module is importable.
    solvers : sequence of {"rows", "particles"}
    progress : callable, optional
        Passed to :func:`~sphverify.experiments.stability_map.stability_map`.

    Returns
    -------
    dict
        The content of ``stress.json`` plus ``files`` (the paths written).

    Raises
    ------
    InputError
        Unknown level or solver, an output directory that cannot be written.
    """
    from ..experiments.stability_map import stability_map

    if level not in STRESS_LEVELS:
        raise InputError(f"unknown level {level!r} for `--level`; valid: quick, full")
    for s in solvers:
        if s not in ("rows", "particles"):
            raise InputError(f"unknown solver {s!r}; valid: rows, particles")
    out = check_writable(out, sub="")
    (out / "stability").mkdir(exist_ok=True)
    fig_dir = out / "figures"
    fig_dir.mkdir(exist_ok=True)
    spec = STRESS_LEVELS[level]
    clock = time.perf_counter()
    maps = {}
    for solver in solvers:
        grid = dict(spec["maps"][solver])
        if grid["kernels"] is None:
            grid["kernels"] = tuple(KERNELS.ids())
        maps[solver] = stability_map(grid["scenes"], grid["walls"], grid["operators"], grid["kernels"],
                                     grid["hs"], grid["dx_over_hs"], solver=solver, steps=spec["steps"],
                                     rel_width=spec["rel_width"], shear_samples=spec["shear_samples"],
                                     out=out / "stability" / f"{solver}.json", progress=progress)
    studies = {}
    if disorder:
        try:
            from ..experiments import disorder as _dis
        except ImportError as exc:          # the module is optional: say so in the report
            studies["unavailable"] = f"sphverify.experiments.disorder not importable: {exc}"
        else:
            for name, fn in (("disorder", getattr(_dis, "disorder_study", None)),
                             ("few_neighbours", getattr(_dis, "few_neighbours_study", None))):
                if fn is None:
                    studies[name] = {"error": f"{name} study missing"}
                    continue
                try:
                    studies[name] = _call_tolerant(fn, dict(spec[name]))
                except Exception as exc:    # a failing study must not cost the finished maps
                    studies[name] = {"error": f"{type(exc).__name__}: {exc}"}
    data = {"level": level, "seconds": time.perf_counter() - clock, "stability": maps, **studies}
    json_path = out / "stress.json"
    atomic_write_text(json_path, json.dumps(data, indent=1, default=_json_default))
    figures = []
    for solver, m in maps.items():
        path = fig_dir / f"stability_{solver}.png"
        stability_figure(m, path)
        figures.append(path)
    for name, draw in (("disorder", disorder_figure), ("few_neighbours", few_neighbours_figure)):
        if isinstance(studies.get(name), dict) and "error" not in studies[name]:
            path = fig_dir / f"{name}.png"
            if draw(studies[name], path):
                figures.append(path)
    md_path = out / "stress.md"
    atomic_write_text(md_path, _markdown(data, [p.relative_to(out) for p in figures]))
    data["files"] = {"json": json_path, "markdown": md_path, "figures": figures}
    return data


def _json_default(v):
    if isinstance(v, (np.floating, np.integer)):
        return v.item()
    if isinstance(v, range):
        return list(v)
    if isinstance(v, np.ndarray):
        return v.tolist()
    raise TypeError(f"not JSON-serialisable: {type(v).__name__}")


# ------------------------------------------------------------------------------------------ figures
def _figure(**kw):
    # imported here: `sphverify --help` and the other sub-commands need no matplotlib
    from matplotlib.figure import Figure

    return Figure(layout="constrained", **kw)


def _save(fig, path):
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    FigureCanvasAgg(fig)
    fig.savefig(path, dpi=_DPI)


def _panels(cases):
    """Records grouped by (scene, h, dx/h), each sorted by (operator, wall, kernel)."""
    groups = {}
    for rec in cases.values():
        groups.setdefault((rec["scene"], rec["h"], rec["dx_over_h"]), []).append(rec)
    for recs in groups.values():
        recs.sort(key=lambda r: (r["operator"], _WALLS.index(r["wall"]) if r["wall"] in _WALLS else 9, r["kernel"]))
    return dict(sorted(groups.items()))


def stability_figure(stability_map_result: dict, path) -> Path:
    """Measured C_max (with its bracket) against the von Neumann estimates and 0.125, one panel per scene/h/dx.

    Markers: filled circle = measured C_max, error bar up to the smallest unstable C;
    ``x`` = bound over all k_x (unsheared), ``+`` = k_x = 0 (row-mode) bound, grey bar =
    range of the all-k_x bound over the sheared configurations, dashed line = 0.125.
    """
    path = Path(path)
    panels = _panels(stability_map_result.get("cases", {}))
    n = max(len(panels), 1)
    width = max(6.0, 0.28 * max((len(v) for v in panels.values()), default=8) + 2.0)
    fig = _figure(figsize=(width, 3.2 * n))
    solver = stability_map_result.get("settings", {}).get("solver", "?")
    for i, ((scene, h, r), recs) in enumerate(panels.items()):
        ax = fig.add_subplot(n, 1, i + 1)
        xs = np.arange(len(recs))
        vn = [rec.get("von_neumann", {}) for rec in recs]
        sh = [v.get("sheared") or {} for v in vn]
        lo = np.array([s.get("all_kx_min", np.nan) for s in sh], dtype=float)
        hi = np.array([s.get("all_kx_max", np.nan) for s in sh], dtype=float)
        if np.isfinite(lo).any():
            ax.vlines(xs, lo, hi, color="0.7", lw=5, label="all $k_x$, sheared range", zorder=1)
        ax.plot(xs, [v.get("all_kx", np.nan) for v in vn], "x", color="k", label="von Neumann, all $k_x$",
                zorder=3)
        ax.plot(xs, [v.get("rows", np.nan) for v in vn], "+", color="C4", ms=9, label="von Neumann, $k_x = 0$",
                zorder=3)
        c = np.array([rec.get("c_max", np.nan) for rec in recs], dtype=float)
        top = np.array([(rec.get("bracket") or [None, None])[1] or np.nan for rec in recs], dtype=float)
        colors = [_WALL_COLORS.get(rec["wall"], "C7") for rec in recs]
        ax.errorbar(xs, c, yerr=[np.zeros_like(c), np.nan_to_num(top - c)], fmt="none", ecolor="k", lw=0.8,
                    zorder=2)
        ax.scatter(xs, c, c=colors, s=28, zorder=4, label="measured $C_{max}$ (colour: wall)")
        ax.axhline(0.125, color="C3", ls="--", lw=1, label="0.125 (Morris et al.)")
        ax.set_xticks(xs)
        ax.set_xticklabels([f"{_OP_NAMES.get(rec['operator'], rec['operator'])} {rec['wall']} {rec['kernel']}"
                            for rec in recs], rotation=90, fontsize=7)
        ax.set_ylabel("C in dt = C h²/ν")
        vals = [v for v in [*c, *(x.get("all_kx", np.nan) for x in vn), *(x.get("rows", np.nan) for x in vn)]
                if np.isfinite(v)]
        ax.set_ylim(0, 1.7 * max(vals + [0.125]))       # room for the legend above the markers
        ax.set_xlim(-0.7, len(recs) - 0.3)
        ax.set_title(f"{solver} solver, {scene}, h = {h:g}, dx/h = {r:g}", fontsize=9)
        if i == 0:
            ax.legend(fontsize=7, loc="upper right", ncols=2)
    if not panels:
        fig.add_subplot(1, 1, 1).set_title("no stability cases")
    _save(fig, path)
    return path


def _rows_of(study):
    rows = study.get("rows") if isinstance(study, dict) else None
    return [r for r in rows if isinstance(r, dict)] if isinstance(rows, list) else []


def _curve(ax, pts, label, color, ls):
    pts = sorted((p for p in pts if p[0] is not None and p[1] is not None and math.isfinite(p[1])),
                 key=lambda p: p[0])
    if not pts:
        return False
    x = np.array([p[0] for p in pts], dtype=float)
    m = np.array([p[1] for p in pts], dtype=float)
    s = np.array([p[2] if p[2] is not None else 0.0 for p in pts], dtype=float)
    ax.plot(x, m, ls=ls, marker="o", ms=3, color=color, label=label)
    ax.fill_between(x, np.maximum(m - s, m * 1e-3), m + s, color=color, alpha=0.15, lw=0)
    return True


def _study_figure(study, path, xkey, title, select, xlabel) -> bool:
    """Wall-layer rms error (mean ± std over seeds) against `xkey`, one panel per (field, operator)."""
    rows = [r for r in _rows_of(study) if select(r)]
    if not rows:
        return False
    panels = sorted({(r.get("field", "?"), r.get("operator", "?")) for r in rows})
    fig = _figure(figsize=(4.2 * len(panels), 3.4))
    drawn = False
    for i, (field, op) in enumerate(panels):
        ax = fig.add_subplot(1, len(panels), i + 1)
        sub = [r for r in rows if r.get("field", "?") == field and r.get("operator", "?") == op]
        for wall in sorted({r.get("wall", "?") for r in sub}):
            for kernel in sorted({str(r.get("kernel", "")) for r in sub}):
                pick = [r for r in sub if r.get("wall", "?") == wall and str(r.get("kernel", "")) == kernel]
                tag = wall if len({str(r.get('kernel', '')) for r in sub}) == 1 else f"{wall} {kernel}"
                col = _WALL_COLORS.get(wall, "C7")
                drawn |= _curve(ax, [(r.get(xkey), r.get("error_wall_l2_mean"), r.get("error_wall_l2_std"))
                                     for r in pick], f"{tag}, wall", col, "-")
                _curve(ax, [(r.get(xkey), r.get("error_bulk_l2_mean"), r.get("error_bulk_l2_std"))
                            for r in pick], f"{tag}, bulk", col, ":")
        ax.set_yscale("log")
        ax.set_xlabel(xlabel)
        ax.set_ylabel("rms error of L f")
        ax.set_title(f"{title}: {field}, {_OP_NAMES.get(op, op)}", fontsize=9)
        ax.legend(fontsize=6)
    if drawn:
        _save(fig, path)
    return drawn


def disorder_figure(study: dict, path) -> bool:
    """Error mean ± spread vs eps (perturbed lattices), per wall and operator; False if nothing to draw."""
    return _study_figure(study, Path(path), "eps", "disorder",
                         lambda r: r.get("arrangement", "lattice") == "lattice" and r.get("eps") is not None,
                         "ε (displacement / (dx/2))")


def few_neighbours_figure(study: dict, path) -> bool:
    """Error mean ± spread vs dx/h (unperturbed lattice when present), per wall and operator."""
    rows = _rows_of(study)
    eps0 = min((r["eps"] for r in rows if isinstance(r.get("eps"), (int, float))), default=None)
    return _study_figure(study, Path(path), "dx_over_h", f"few neighbours (ε = {eps0})",
                         lambda r: r.get("arrangement", "lattice") == "lattice" and r.get("eps") == eps0,
                         "dx/h")


# ------------------------------------------------------------------------------------------ markdown
def _f(v, fmt=".4f"):
    return "–" if v is None or (isinstance(v, float) and not math.isfinite(v)) else format(v, fmt)


def stability_markdown(maps: dict) -> list:
    """Lines of the stability section: a findings summary and one table row per case."""
    lines = []
    for solver, m in maps.items():
        cases = list(m.get("cases", {}).values())
        if not cases:
            continue
        st = m.get("settings", {})
        ratios = [c["measured_over_estimate"] for c in cases]
        lines += [f"### {solver} solver", "",
                  f"{len(cases)} cases; a run is stable when after {st.get('steps')} steps it stays within "
                  f"{st.get('tol')}·U of the same run at C/4 (checkerboard seed {st.get('perturbation')}·U), "
                  f"bisection to {st.get('rel_width')}. Measured / von Neumann estimate "
                  f"({'all k_x' if solver == 'particles' else 'k_x = 0'}): "
                  f"{min(ratios):.3f} – {max(ratios):.3f}; C_max / 0.125: "
                  f"{min(c['over_0125'] for c in cases):.2f} – {max(c['over_0125'] for c in cases):.2f}.", ""]
        lines += ["| scene | wall | operator | kernel | h | dx/h | C_max | bracket | vN all k_x | vN k_x=0 "
                  "| sheared all k_x | critical k_x dx/π | measured/estimate | C_max/0.125 |",
                  "|" + "---|" * 14]
        for c in sorted(cases, key=lambda c: (c["scene"], c["h"], c["dx_over_h"], c["operator"], c["wall"],
                                              c["kernel"])):
            vn = c["von_neumann"]
            sh = vn.get("sheared") or {}
            br = c.get("bracket") or [None, None]
            dx = c["h"] * c["dx_over_h"]
            lines.append(
                f"| {c['scene']} | {c['wall']} | {c['operator']} | {c['kernel']} | {c['h']:g} | "
                f"{c['dx_over_h']:g} | {_f(c['c_max'])} | [{_f(br[0])}, {_f(br[1])}] | {_f(vn['all_kx'])} | "
                f"{_f(vn['rows'])} | {_f(sh.get('all_kx_min'))}–{_f(sh.get('all_kx_max'))} | "
                f"{_f(vn['kx_critical'] * dx / math.pi, '.3f')} | {_f(c['measured_over_estimate'], '.3f')} | "
                f"{_f(c['over_0125'], '.2f')} |")
        lines.append("")
    return lines


def _markdown(data, figures) -> str:
    out = [f"# sphverify stress ({data['level']})", "",
           f"{data['seconds']:.1f} s.", "", "## Time-step stability", "",
           "C_max: the largest C in dt = C h²/ν found stable (``sphverify.experiments.stability_map``); "
           "vN: 2/(h² max|λ|) of the discrete operator on the unsheared lattice, over all x-wavenumbers "
           "(the particle solver's estimate) and for k_x = 0 alone (row modes, the row solver's); "
           "sheared: the all-k_x bound over configurations of the lattice displaced by the flow.", ""]
    out += stability_markdown(data.get("stability", {}))
    if "unavailable" in data:
        out += ["## Disorder", "", data["unavailable"], ""]
    for name in ("disorder", "few_neighbours"):
        s = data.get(name)
        if isinstance(s, dict) and "error" in s:
            out += [f"## {name}", "", f"failed: {s['error']}", ""]
        elif isinstance(s, dict):
            out += [f"## {name.replace('_', ' ')}", "", f"{len(_rows_of(s))} rows (see stress.json).", ""]
    out += ["## Figures", ""]
    out += [f"![{p.stem}]({p.as_posix()})" for p in figures] + [""]
    return "\n".join(out)


# ------------------------------------------------------------------------------------------ reproduce
def reproduce_stability_entry(out, fig_dir, *, h=0.1, dx_over_h=0.5, kernel="gaussian3"):
    """The "Stability" figure of ``sphverify reproduce``: von Neumann bounds per wall and operator.

    Cheap (eigenvalues only, no runs): the bound over all k_x and the k_x = 0 (row-mode)
    bound of the discrete operator at `h`, `dx_over_h`, `kernel`, against 0.125; measured
    limits are added from ``out/stress.json`` when a ``sphverify stress`` run wrote one
    there. Returns ``(file relative to out, title, caption)``.
    """
    from ..solver.discrete import Channel
    from ..solver.stability import stability_bound

    out, fig_dir = Path(out), Path(fig_dir)
    measured = {}
    try:
        data = json.loads((out / "stress.json").read_text())
        for rec in data["stability"]["particles"]["cases"].values():
            if rec["kernel"] == kernel and rec["h"] == h and rec["dx_over_h"] == dx_over_h:
                measured.setdefault((rec["wall"], rec["operator"]), []).append(rec["c_max"])
    except (OSError, ValueError, KeyError, TypeError):
        pass                                  # no stress run here: estimates only
    labels, allk, rows, meas = [], [], [], []
    for op in _OPERATORS:
        for wall in _WALLS:
            b = stability_bound(Channel(wall, op, kernel, h, dx_over_h))
            labels.append(f"{_OP_NAMES[op]}\n{wall}")
            allk.append(b.dt_factor_max)
            rows.append(b.dt_factor_rows)
            m = measured.get((wall, op))
            meas.append(min(m) if m else np.nan)
    fig = _figure(figsize=(7.5, 3.2))
    ax = fig.add_subplot(1, 1, 1)
    xs = np.arange(len(labels))
    ax.bar(xs - 0.2, allk, 0.4, color="0.4", label="von Neumann, all $k_x$ (particle solver)")
    ax.bar(xs + 0.2, rows, 0.4, color="C4", alpha=0.6, label="von Neumann, $k_x = 0$ (row solver)")
    if np.isfinite(meas).any():
        ax.plot(xs - 0.2, meas, "o", color="C1", label="measured $C_{max}$ (sphverify stress)")
    ax.axhline(0.125, color="C3", ls="--", lw=1, label="0.125")
    ax.set_xticks(xs)
    ax.set_xticklabels(labels, fontsize=7)
    ax.set_ylabel("largest stable C, dt = C h²/ν")
    ax.legend(fontsize=7)
    path = fig_dir / "stability.png"
    _save(fig, path)
    worst = int(np.argmin(allk))
    gain = min(r / a for r, a, lab in zip(rows, allk, labels) if lab.startswith("MCGVT"))
    safe = "safe for every wall and operator" if allk[worst] > 0.125 else "NOT safe for every wall model"
    caption = (f"Time-step stability of the explicit viscous step ({kernel}, h = {h:g}, dx/h = {dx_over_h:g}): "
               f"the largest stable C is 2/(h² max|λ|) of the discrete operator. Over all x-wavenumbers "
               f"it ranges {allk[worst]:.3f} ({labels[worst].replace(chr(10), ' ')}) to {max(allk):.3f}, "
               f"{allk[worst] / 0.125:.2f}–{max(allk) / 0.125:.2f} × the 0.125 criterion, which is {safe}. "
               f"For MCGVT the row modes (k_x = 0) allow at least {gain:.2f}× the bound of its x-varying "
               f"critical mode. "
               + ("Measured limits (orange) from stress.json. " if np.isfinite(meas).any() else
                  "Measured limits: `sphverify stress --out` (same directory) adds them."))
    return path.relative_to(out).as_posix(), "Stability: the time-step limit of each wall model", caption
