"""Work-precision diagrams from pytest-benchmark JSON (``sphverify bench``).

Benchmarks record the error of what they timed in ``extra_info["error"]``;
``extra_info["method"]`` names the curve and ``extra_info["kernel"]`` (or
``"case"``) the panel. Points without an error are listed in the table only.
"""
from __future__ import annotations

import json
from collections import defaultdict
from pathlib import Path

from ..errors import InputError

__all__ = ["load_benchmarks", "work_precision"]


def load_benchmarks(path) -> list[dict]:
    """Rows (name, panel, curve, mean seconds, error, extra_info) from a pytest-benchmark JSON file.

    Parameters
    ----------
    path : path-like
        The file written by ``pytest --benchmark-json=PATH``.

    Returns
    -------
    list of dict
        One per benchmark: ``name, panel, curve, seconds, error, info``.

    Raises
    ------
    InputError
        If the file does not exist, is not JSON or is not pytest-benchmark output.
    """
    p = Path(path)
    try:
        data = json.loads(p.read_text())
    except FileNotFoundError:
        raise InputError(f"`json` file {str(p)!r} does not exist") from None
    except json.JSONDecodeError as exc:
        raise InputError(f"`json` file {str(p)!r} is not JSON: {exc}") from None
    if not isinstance(data, dict) or "benchmarks" not in data:
        raise InputError(f"`json` file {str(p)!r} is not pytest-benchmark output "
                         "(no 'benchmarks' list); write it with --benchmark-json=PATH")
    rows = []
    for b in data["benchmarks"]:
        info = b.get("extra_info", {}) or {}
        rows.append(dict(name=b["name"], panel=str(info.get("kernel", info.get("case", "all"))),
                         curve=str(info.get("method", info.get("solver", b.get("group") or "run"))),
                         seconds=float(b["stats"]["mean"]), error=info.get("error"), info=info))
    return rows


def work_precision(path, out_dir, *, title="work-precision") -> tuple[Path, Path]:
    """Write ``work_precision.png`` (log-log wall time against error) and ``work_precision.md``.

    Parameters
    ----------
    path : path-like
        pytest-benchmark JSON file (see :func:`load_benchmarks`).
    out_dir : path-like
        Output directory (created).
    title : str, optional
        Title of the figure and the table.

    Returns
    -------
    tuple of Path
        The figure and the table.
    """
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = load_benchmarks(path)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    panels = defaultdict(lambda: defaultdict(list))
    for r in rows:
        if r["error"] is not None and r["error"] > 0:
            panels[r["panel"]][r["curve"]].append((r["error"], r["seconds"]))
    names = sorted(panels) or ["(no errors recorded)"]
    fig, axes = plt.subplots(1, len(names), figsize=(4.5 * len(names), 3.8), squeeze=False)
    try:
        for ax, panel in zip(axes[0], names):
            for curve, pts in sorted(panels.get(panel, {}).items()):
                pts.sort()
                ax.loglog([e for e, _ in pts], [t * 1e3 for _, t in pts], "o-", label=curve)
            ax.set_title(panel)
            ax.set_xlabel("error (relative to the scale)")
            ax.set_ylabel("wall time per call [ms]")
            ax.grid(True, which="both", alpha=0.3)
            if panels.get(panel):
                ax.legend(fontsize=8)
        fig.suptitle(title)
        fig.tight_layout()
        png = out / "work_precision.png"
        fig.savefig(png, dpi=110)
    finally:
        plt.close(fig)
    lines = ["| benchmark | panel | curve | mean time [ms] | error |", "|---|---|---|---|---|"]
    for r in sorted(rows, key=lambda r: (r["panel"], r["curve"], r["seconds"])):
        err = "" if r["error"] is None else f"{r['error']:.2e}"
        lines.append(f"| `{r['name']}` | {r['panel']} | {r['curve']} | {r['seconds'] * 1e3:.3f} | {err} |")
    md = out / "work_precision.md"
    md.write_text(f"# {title}\n\n![work-precision](work_precision.png)\n\n" + "\n".join(lines) + "\n")
    return png, md
