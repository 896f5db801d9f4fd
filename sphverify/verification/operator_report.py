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
    return (f"kernel {rep.kernel}, dx/h = {rep.dx_over_h:g}, h = {', '.join(f'{h:g}' for h in rep.h)}, "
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


def _field_rows(rep):
    rows = []
    for name in rep.fields:
        v = rep.verdict(name)
        norms = rep.norms[name]
        for i, h in enumerate(rep.h):
            y, L, ex = rep.profile(name, h)
            n = norms["norms"][i]
            rows.append((name, f"{h:g}", _g(float(L[0]), ".6g"), _g(float(ex[0]), ".6g"),
                         _g(rep.first_row_errors(name)[i], ".2e"),
                         f"{_g(n.linf, '.2e')} / {_g(n.l2, '.2e')} / {_g(n.l1, '.2e')}",
                         _g(rep.shear_defect(name, h), ".6f"), _g(rep.continuous_gap(name, h), ".2e"),
                         v.describe() if i == 0 else ""))
    return rows


_FIELD_COLS = ("field", "h", "L(dx/2)", "f''(dx/2)", "first-row err", "L∞ / L2 / L1", "shear defect",
               "vs continuous (nearest)", "verdict (first row)")


def _rates(rep):
    out = []
    for name in rep.fields:
        r = rep.norms[name]["rates"]
        out.append((name, *(("exact" if r[k] is None else _g(r[k].order, ".3f")) for k in ("linf", "l2", "l1"))))
    return out


def text(rep) -> str:
    """The report as a plain-text table (``print(report)``)."""
    lines = [headline(rep), f"  {_setup(rep)}", "", "deviation from sphverify's discrete operators "
             "(max |L/c - L_model| / (|f'(0)|/h + max|f''|) over fields, h, probe rows):", deviation_table(rep)]
    b = rep.behaves_like
    if b.edge_pairs is not None:
        lines.append(f"  edge pairs (r = radius): {b.edge_pairs}")
    lines.append("")
    rows = [_FIELD_COLS] + _field_rows(rep)
    widths = [max(len(r[j]) for r in rows) for j in range(len(_FIELD_COLS))]
    for r in rows:
        lines.append("  " + "  ".join(c.rjust(w) if j not in (0, 8) else c.ljust(w) for j, (c, w) in
                                      enumerate(zip(r, widths))).rstrip())
    lines.append("")
    lines.append("  norm rates in h (L∞ / L2 / L1): " +
                 "; ".join(f"{n}: {a} / {b_} / {c}" for n, a, b_, c in _rates(rep)))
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
             _md_table(("model", "deviation", "note"), _deviation_rows(rep)), "",
             _md_table(_FIELD_COLS, _field_rows(rep)), "",
             _md_table(("field", "L∞ rate", "L2 rate", "L1 rate"), _rates(rep)), "",
             f"For a flow, {rep.flow_meaning()}."]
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
    return (f"<div><p><b>{e(headline(rep))}</b></p><p>{e(_setup(rep))}</p>"
            f"{_html_table(('model', 'deviation', 'note'), _deviation_rows(rep))}"
            f"{_html_table(_FIELD_COLS, _field_rows(rep))}"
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
        rows = []
        for i, h in enumerate(rep.h):
            y, L, ex = rep.profile(name, h)
            n = rep.norms[name]["norms"][i]
            rows.append({"h": h, "y": y.tolist(), "L": L.tolist(), "exact": ex.tolist(),
                         "norms": {"linf": n.linf, "l2": n.l2, "l1": n.l1},
                         "shear_defect": rep.shear_defect(name, h), "continuous_gap": rep.continuous_gap(name, h)})
        rates = rep.norms[name]["rates"]
        fields[name] = {"verdict": _verdict_dict(rep.verdict(name)), "runs": rows,
                        "rates": {k: (None if r is None else _num(r.order)) for k, r in rates.items()}}
    return {
        "name": rep.name, "headline": headline(rep), "kernel": rep.kernel, "dx_over_h": rep.dx_over_h,
        "h": list(rep.h), "Uw": rep.Uw, "eta2": rep.eta2, "rho0": rep.rho0, "periodic": rep.periodic,
        "margin": rep.margin,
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
