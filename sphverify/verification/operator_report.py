"""Tables of an :class:`~sphverify.verification.operator_check.OperatorReport`: text, Markdown, HTML, JSON data."""
from __future__ import annotations

import html as _html
import math

__all__ = ["text", "markdown", "html", "as_dict", "deviation_table", "headline"]


def _g(x, fmt=".3g") -> str:
    if x is None:
        return "-"
    if isinstance(x, float) and math.isinf(x):
        return "inf" if x > 0 else "-inf"
    return format(x, fmt)


def headline(rep) -> str:
    """One line a reader can tell a correct operator from a broken one by."""
    b, f = rep.behaves_like, rep.fluid
    fluid_ok = f.operator is None or (f.matched and not f.has_factor)      # None: no field to identify it by
    ok = b.matched and fluid_ok and b.wall != "truncated"
    mark = "OK" if ok else "!!"
    return f"[{mark}] {rep.name}: {b.describe()}; fluid operator {f.describe()}"


def _setup(rep) -> str:
    strip = "periodic" if rep.periodic else "open"
    if rep.perturbation > 0.0:
        strip += f" perturbed (ε = {rep.perturbation:g}, seed {rep.seed})"
    dx = ", ".join(f"{r:g}" for r in rep.dx_ladder)
    return (f"kernel {rep.kernel}, dx/h = {dx}, h = {', '.join(f'{h:g}' for h in rep.h)}, "
            f"{strip} strip, margin {rep.margin:g}, Uw = {rep.Uw:g}, eta2 = {rep.eta2:g} h², rho0 = {rep.rho0:g}")


def _deviation_rows(rep):
    b = rep.behaves_like
    rows = []
    for lab, dev in sorted(b.deviations.items(), key=lambda kv: kv[1]):
        tag = "nearest" if lab == b.label else ("≡ nearest" if lab in b.equivalent else "")
        rows.append((lab, _g(dev, ".2e"), tag))
    return rows


def deviation_table(rep) -> str:
    """The deviation of the operator from every built-in model, nearest first."""
    lines = [f"  {'model':<22}{'deviation':>12}  note"]
    lines += [f"  {lab:<22}{dev:>12}  {tag}" for lab, dev, tag in _deviation_rows(rep)]
    return "\n".join(lines)


def _field_rows(rep, dx_over_h=None):
    rows = []
    norms_at = rep.layer_norms(dx_over_h)
    for name in rep.fields:
        v = rep.verdict(name, dx_over_h)
        norms = norms_at[name]
        errs = rep.first_row_errors(name, dx_over_h)
        for i, h in enumerate(rep.h):
            y, L, ex = rep.profile(name, h, dx_over_h)
            n = norms["norms"][i]
            rows.append((name, f"{h:g}", _g(float(L[0]), ".6g"), _g(float(ex[0]), ".6g"), _g(errs[i], ".2e"),
                         f"{_g(n.linf, '.2e')} / {_g(n.l2, '.2e')} / {_g(n.l1, '.2e')}",
                         _g(rep.shear_defect(name, h, dx_over_h), ".6f"),
                         _g(rep.continuous_gap(name, h, dx_over_h), ".2e"), v.describe() if i == 0 else ""))
    return rows


_FIELD_COLS = ("field", "h", "L(dx/2)", "f''(dx/2)", "first-row err", "L∞ / L2 / L1", "shear defect",
               "vs continuous (nearest)", "verdict (first row)")


def _rates(rep, dx_over_h=None):
    out = []
    norms_at = rep.layer_norms(dx_over_h)
    for name in rep.fields:
        r = norms_at[name]["rates"]
        out.append((name, *(("exact" if r[k] is None else _g(r[k].order, ".3f")) for k in ("linf", "l2", "l1"))))
    return out


def _convergence_rows(rep):
    """Per field: the gaps to the continuous Laplacian at the smallest h, per dx/h, and their order (a ladder)."""
    rows = []
    for name in rep.fields:
        cc = rep.continuous_convergence(name)
        if cc is None:
            continue
        v = cc.verdict
        rows.append((name, f"{cc.h:g}", *(_g(g, ".2e") for g in cc.gaps), "-" if v is None else v.describe()))
    return rows


def _convergence_cols(rep):
    return ("field", "h", *(f"dx/h = {r:g}" for r in rep.dx_ladder), "as dx/h -> 0")


def _blocks(rep):
    """(title, dx_over_h) of every per-field table: one per dx/h run."""
    if len(rep.dx_ladder) == 1:
        return [("", None)]
    return [(f"dx/h = {r:g}{' (primary)' if k == 0 else ''}", r) for k, r in enumerate(rep.dx_ladder)]


def _aligned(cols, rows, left=(0,)):
    rows = [tuple(cols)] + [tuple(r) for r in rows]
    widths = [max(len(r[j]) for r in rows) for j in range(len(cols))]
    return ["  " + "  ".join(c.ljust(w) if j in left else c.rjust(w) for j, (c, w) in enumerate(zip(r, widths))
                             ).rstrip() for r in rows]


def text(rep) -> str:
    """The report as a plain-text table (``print(report)``)."""
    lines = [headline(rep), f"  {_setup(rep)}", "", "deviation from sphverify's discrete operators "
             "(max |L/c - L_model| / (|f'(0)|/h + max|f''|) over fields, h, probe rows):", deviation_table(rep)]
    b = rep.behaves_like
    if b.edge_pairs is not None:
        lines.append(f"  edge pairs (r = radius): {b.edge_pairs}")
    for title, r in _blocks(rep):
        lines.append("")
        if title:
            lines.append(f"  {title}:")
        lines += _aligned(_FIELD_COLS, _field_rows(rep, r), left=(0, 8))
        lines.append("")
        lines.append("  norm rates in h (L∞ / L2 / L1): " +
                     "; ".join(f"{n}: {a} / {b_} / {c}" for n, a, b_, c in _rates(rep, r)))
    conv = _convergence_rows(rep) if len(rep.dx_ladder) > 1 else []
    if conv:
        lines.append("")
        lines.append(f"  convergence to the continuous Laplacian of {rep.behaves_like.label} at fixed h "
                     f"(max |L/c - L_cont| / scale over the probes):")
        lines += _aligned(_convergence_cols(rep), conv, left=(0, len(rep.dx_ladder) + 2))
    lines.append(f"  for a flow, {rep.flow_meaning()}")
    for n in rep.notes:
        lines.append(f"  note: {n}")
    return "\n".join(lines)


def _md_table(cols, rows) -> str:
    out = ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    out += ["| " + " | ".join(str(c).replace("|", "\\|") for c in r) + " |" for r in rows]
    return "\n".join(out)


def markdown(rep) -> str:
    """The report as Markdown."""
    parts = [f"**{headline(rep)}**", "", _setup(rep), "",
             _md_table(("model", "deviation", "note"), _deviation_rows(rep)), ""]
    for title, r in _blocks(rep):
        if title:
            parts += [f"*{title}*", ""]
        parts += [_md_table(_FIELD_COLS, _field_rows(rep, r)), "",
                  _md_table(("field", "L∞ rate", "L2 rate", "L1 rate"), _rates(rep, r)), ""]
    conv = _convergence_rows(rep) if len(rep.dx_ladder) > 1 else []
    if conv:
        parts += [f"Convergence to the continuous Laplacian of {rep.behaves_like.label} at fixed h:", "",
                  _md_table(_convergence_cols(rep), conv), ""]
    parts.append(f"For a flow, {rep.flow_meaning()}.")
    parts += [f"- {n}" for n in rep.notes]
    return "\n".join(parts)


def _html_table(cols, rows) -> str:
    e = _html.escape
    head = "".join(f"<th>{e(c)}</th>" for c in cols)
    body = "".join("<tr>" + "".join(f"<td>{e(str(c))}</td>" for c in r) + "</tr>" for r in rows)
    return f"<table><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"


def html(rep) -> str:
    """The report as an HTML fragment (Jupyter)."""
    e = _html.escape
    notes = "".join(f"<li>{e(n)}</li>" for n in rep.notes)
    blocks = "".join((f"<p>{e(title)}</p>" if title else "") + _html_table(_FIELD_COLS, _field_rows(rep, r))
                     for title, r in _blocks(rep))
    conv = _convergence_rows(rep) if len(rep.dx_ladder) > 1 else []
    conv_html = _html_table(_convergence_cols(rep), conv) if conv else ""
    return (f"<div><p><b>{e(headline(rep))}</b></p><p>{e(_setup(rep))}</p>"
            f"{_html_table(('model', 'deviation', 'note'), _deviation_rows(rep))}"
            f"{blocks}{conv_html}"
            f"<p>For a flow, {e(rep.flow_meaning())}.</p><ul>{notes}</ul></div>")


def _verdict_dict(v) -> dict:
    return {"behaviour": v.behaviour, "order": _num(v.order), "limit": _num(v.limit), "describe": v.describe()}


def _num(x):
    if x is None:
        return None
    x = float(x)
    return x if math.isfinite(x) else ("inf" if x > 0 else ("-inf" if x < 0 else "nan"))


def as_dict(rep) -> dict:
    """Plain data (numbers, strings, lists) of the report; infinities as the strings "inf"/"-inf"."""
    b, f = rep.behaves_like, rep.fluid
    fields = {}
    for name in rep.fields:
        rows, by_dx = [], []
        for r in rep.dx_ladder:
            norms = rep.layer_norms(r)[name]
            runs = []
            for i, h in enumerate(rep.h):
                y, L, ex = rep.profile(name, h, r)
                n = norms["norms"][i]
                runs.append({"h": h, "dx_over_h": r, "y": y.tolist(), "L": L.tolist(), "exact": ex.tolist(),
                             "x": rep.probe_positions(name, h, r)[0].tolist(),
                             "norms": {"linf": n.linf, "l2": n.l2, "l1": n.l1},
                             "shear_defect": rep.shear_defect(name, h, r),
                             "continuous_gap": rep.continuous_gap(name, h, r)})
            by_dx.append({"dx_over_h": r, "verdict": _verdict_dict(rep.verdict(name, r)), "runs": runs,
                          "rates": {k: (None if f is None else _num(f.order)) for k, f in norms["rates"].items()}})
            if not rows:
                rows = runs
        cc = rep.continuous_convergence(name) if len(rep.dx_ladder) > 1 else None
        fields[name] = {"verdict": by_dx[0]["verdict"], "runs": rows, "rates": by_dx[0]["rates"],
                        "by_dx_over_h": by_dx,
                        "continuous_convergence": None if cc is None else {
                            "h": cc.h, "model": cc.model, "dx_over_h": list(cc.dx_over_h), "gaps": list(cc.gaps),
                            "verdict": None if cc.verdict is None else _verdict_dict(cc.verdict)}}
    return {
        "name": rep.name, "headline": headline(rep), "kernel": rep.kernel, "dx_over_h": rep.dx_over_h,
        "dx_over_h_ladder": list(rep.dx_ladder), "h": list(rep.h), "Uw": rep.Uw, "eta2": rep.eta2, "rho0": rep.rho0,
        "periodic": rep.periodic, "margin": rep.margin, "perturbation": rep.perturbation, "seed": rep.seed,
        "fluid_operator": {"operator": f.operator, "eta2": f.eta2, "eta2_declared": f.eta2_declared,
                           "factor": f.factor, "residual": f.residual, "residuals": f.residuals,
                           "matched": f.matched, "describe": f.describe()},
        "behaves_like": {"wall": b.wall, "operator": b.operator, "deviation": b.deviation, "matched": b.matched,
                         "deviations": b.deviations, "equivalent": list(b.equivalent),
                         "classes": [list(c) for c in b.classes],
                         "equivalent_on": {k: list(v) for k, v in b.equivalent_on.items()},
                         "edge_pairs": b.edge_pairs, "edge_deviation": b.edge_deviation},
        "effective_wall": None if rep.effective_wall is None else {
            "wall": rep.effective_wall.wall, "operator": rep.effective_wall.operator,
            "position_over_h": rep.effective_wall.position, "deviation": rep.effective_wall.deviation},
        "wall_term": None if rep.wall_term is None else {
            "wall": rep.wall_term.wall, "operator": rep.wall_term.operator, "factor": rep.wall_term.factor,
            "deviation": rep.wall_term.deviation},
        "fields": fields, "flow_meaning": rep.flow_meaning(), "notes": list(rep.notes),
    }
