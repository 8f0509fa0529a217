"""The paper reproduction as files: tables (JSON, Markdown), figures (PNG) and one HTML page."""

from __future__ import annotations

import base64
import html
import io
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from panelflutter.paper import (
    ALUMINIUM_DENSITY,
    CALIBRATION_ROWS,
    FIGURES,
    MODE_SHAPE_TABLES,
    PAPER_MATERIAL,
    PAPER_ROWS,
    Calibration,
    FigureCase,
    Finding,
    FitQuality,
    ModeShapeCase,
    RowResult,
    compute_row,
    fit_quality,
    mode_shapes,
    qualitative_findings,
    row_pencil,
    row_sweep,
)
from panelflutter.report.figures import angle_figure, eigenvalue_figure, plt, save


@dataclass(frozen=True)
class PaperReproduction:
    """Everything ``panelflutter paper`` writes, computed (no files yet)."""

    calibration: Calibration
    results: tuple[RowResult, ...]
    quality: FitQuality
    figures: dict[str, Any]
    findings: tuple[Finding, ...] = ()


def _label(r: RowResult) -> str:
    row = r.row
    if row.layout == "uncontrolled":
        return "uncontrolled"
    return f"A_c = {row.design_pressure:g}, q = {row.q:g}"


def _figure(case: FigureCase, calibration: Calibration, results: Sequence[RowResult]):  # noqa: ANN202
    by_row = {r.row: r for r in results}
    finite = [by_row[r].lambda_cr for r in case.rows if r in by_row]
    top = max([x for x in finite if x is not None and math.isfinite(x)] + [343.0])
    lam = np.linspace(0.0, min(1.15 * top, 3000.0), 301)
    if case.kind == "eigenvalues":
        sw = row_sweep(case.rows[0], lam, calibration)
        fig = eigenvalue_figure(sw, title=case.title)
        if case.rows[0].layout != "uncontrolled":
            base = row_sweep(case.rows[0].__class__(0, "uncontrolled", case.rows[0].elements,
                                                    None, None, None), lam, calibration)
            ax = fig.axes[0]
            for j in range(2):
                ax.plot(base.lambdas, base.omega2[:, j].real, ":", color="grey",
                        label="uncontrolled" if j == 0 else None)
            ax.legend(fontsize=7)
        return fig
    curves = []
    rows = list(case.rows)
    if not any(r.layout == "uncontrolled" for r in rows):
        rows.insert(0, case.rows[0].__class__(0, "uncontrolled", case.rows[0].elements,
                                              None, None, None))
    for row in rows:
        try:
            curves.append((_label(RowResult(row, None, "")), row_sweep(row, lam, calibration)))
        except ValueError:
            continue
    return angle_figure(curves, title=case.title)


def _mode_shape_figure(case: ModeShapeCase, calibration: Calibration):  # noqa: ANN202
    n = case.row.elements
    p_c = row_pencil(case.row, calibration)
    p_u = row_pencil(case.row.__class__(0, "uncontrolled", n, None, None, None), calibration)
    cols = len(case.lambdas)
    fig, axes = plt.subplots(3, cols, figsize=(2.1 * cols, 5.0), sharex=True, sharey=True,
                             layout="constrained")
    for c, lam in enumerate(case.lambdas):
        xu, wu = mode_shapes(p_u, lam, n)
        xc, wc = mode_shapes(p_c, lam, n)
        for m in range(3):
            if np.dot(wc[m], wu[m]) < 0:  # an eigenvector's sign is arbitrary: align for display
                wc[m] = -wc[m]
            ax = axes[m, c]
            ax.plot(xu, wu[m], "--", color="grey", label="uncontrolled")
            ax.plot(xc, wc[m], color="C0", label="controlled")
            ax.axhline(0.0, color="black", lw=0.4)
            ax.set_yticks([])
            if m == 0:
                ax.set_title(f"A = {lam:g}", fontsize=9)
            if c == 0:
                ax.set_ylabel(f"mode {m + 1}")
    axes[0, 0].legend(fontsize=6, loc="lower center")
    fig.suptitle(case.title, fontsize=10)
    return fig


def reproduce(
    calibration: Calibration, progress: Callable[[str], None] | None = None
) -> PaperReproduction:
    """Compute every row, figure and mode-shape panel of the paper."""
    results = []
    for row in PAPER_ROWS:
        results.append(compute_row(row, calibration))
        if progress:
            progress(f"table {row.table}")
    figures: dict[str, Any] = {}
    for case in FIGURES:
        figures[case.name] = _figure(case, calibration, results)
        if progress:
            progress(case.name)
    for ms in MODE_SHAPE_TABLES:
        figures[f"{ms.name}-mode-shapes"] = _mode_shape_figure(ms, calibration)
        if progress:
            progress(ms.name)
    fit_rows = [r for r in results if r.row in CALIBRATION_ROWS]
    findings = qualitative_findings(results, calibration)
    if progress:
        progress("findings")
    return PaperReproduction(calibration, tuple(results), fit_quality(fit_rows), figures,
                             findings)


def progress_steps() -> int:
    """How many times :func:`reproduce` calls ``progress``."""
    return len(PAPER_ROWS) + len(FIGURES) + len(MODE_SHAPE_TABLES) + 1


def _num(x: float | None) -> float | None:
    return None if x is None or not math.isfinite(x) else float(x)


def tables_json(rep: PaperReproduction) -> dict[str, Any]:
    """The content of ``tables.json``."""
    q = rep.quality
    rows = []
    for r in rep.results:
        row = r.row
        rows.append({
            "table": row.table, "layout": row.layout, "elements": row.elements,
            "A_c": row.design_pressure, "q": row.q, "lambda_paper": row.lambda_paper,
            "lambda": _num(r.lambda_cr), "kind": r.kind,
            "lambda_orientation": _num(r.lambda_orientation),
            "lambda_full": _num(r.lambda_cr_full),
            "deviation": _num(r.deviation),
        })
    cal = dict(rep.calibration.as_dict())
    cal |= {
        "fitted_to": "controlled 4-element rows of Tables 1, 3 and 5 (18 rows)",
        "objective": "sum of log^2(lambda / lambda_paper)",
        "objective_value": q.objective, "median_abs_deviation": q.median_abs_deviation,
        "max_abs_deviation": q.max_abs_deviation, "rows": q.rows, "failed_rows": q.failed,
        "weight_units": "in-lbf (state in inches and radians, moments in lbf in / in)",
        "density_kg_m3": PAPER_MATERIAL.density,
        "density_over_aluminium": PAPER_MATERIAL.density / ALUMINIUM_DENSITY,
    }
    findings = [{"statement": f.statement, "holds": f.holds, "detail": f.detail}
                for f in rep.findings]
    return {"calibration": cal, "findings": findings, "rows": rows}


def _fmt(x: float | None, spec: str = ".1f") -> str:
    if x is None:
        return "-"
    if not math.isfinite(x):
        return "stable"
    return format(x, spec)


def tables_markdown(rep: PaperReproduction) -> str:
    """``tables.md``: every row, paper vs ours, with the deviation."""
    c = rep.calibration
    q = rep.quality
    out = ["# Sebastijanovic, Ma & Yang: flutter speeds, paper vs panelflutter", "",
           f"Calibration ({c.actuator_model} actuators): l = {c.length / 0.0254:.3g} in "
           f"({c.length:.4g} m), t = {c.thickness / 0.0254:.3g} in ({c.thickness:.4g} m), "
           f"r = {c.r:.3g}; fitted to the 18 controlled 4-element rows of Tables 1, 3, 5: "
           f"median |deviation| {100 * q.median_abs_deviation:.1f}%, max "
           f"{100 * q.max_abs_deviation:.1f}%.", "",
           "lambda: Delta K only (as the paper); full: closed loop with the velocity gain G2.",
           "", "## The paper's qualitative findings", ""]
    for f in rep.findings:
        out.append(f"- {'yes' if f.holds else 'NO'}: {f.statement} ({f.detail})")
    table = None
    for r in rep.results:
        row = r.row
        if row.table != table:
            table = row.table
            out += ["", f"## Table {table}" + (" (caption misprinted: the 4-element column is "
                                                "Table 1, all elements controlled)"
                                                if table == 7 else ""), "",
                    "| layout | N | A_c | q | paper | lambda | deviation | full (G2) | kind |",
                    "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
        dev = "-" if r.deviation is None else f"{100 * r.deviation:+.1f}%"
        paper = "withheld" if row.lambda_paper is None else f"{row.lambda_paper:g}"
        out.append(
            f"| {row.layout} | {row.elements} | {_fmt(row.design_pressure, 'g')} | "
            f"{_fmt(row.q, 'g')} | {paper} | {_fmt(r.lambda_cr)} | {dev} | "
            f"{_fmt(r.lambda_cr_full)} | {r.kind.split(':')[0]} |")
    return "\n".join(out) + "\n"


def _png(fig: Any) -> bytes:
    buf = io.BytesIO()
    fig.savefig(buf, dpi=110, format="png")
    return buf.getvalue()


def discussion(rep: PaperReproduction) -> str:
    """The report's discussion: where we agree with the paper, where we differ and why."""
    c = rep.calibration
    q = rep.quality
    held = sum(f.holds for f in rep.findings)
    model = ("<b>joint</b> (an independent moment at every joint touched by an actuated element, "
             "the paper's Eq. (15) and Fig. 2b)" if c.actuator_model == "joint" else
             "<b>patch</b> (one input per piezo patch: equal and opposite moments at its two "
             "joints, what a uniform layer pair does; it cannot reach the highest FE mode at "
             "A_c = 0 - equal rotations at every joint - which the design leaves out)")
    return f"""
<h2>Where we agree with the paper, and where we differ</h2>
<ul>
<li><b>Calibration.</b> The paper gives no panel length, thickness or weight r. They were fitted
(least squares on log(lambda / lambda_paper) plus a penalty for every pair of rows ordered unlike
the paper) to the 18 controlled 4-element rows of Tables 1, 3 and 5 only: median |deviation|
{100 * q.median_abs_deviation:.1f}%, max {100 * q.max_abs_deviation:.0f}%. Only l and r t^4 are
well determined. The paper's values are read off plots on a 25-50 grid, so a few per cent is
within reading error. The 6- and 8-element rows of Table 7 are predictions from the same
calibration (the paper's values are withheld in our copy).</li>
<li><b>Actuators.</b> {model}.</li>
<li><b>Qualitative findings.</b> {held} of {len(rep.findings)} checks hold (listed above).</li>
<li><b>Uncontrolled boundary.</b> 342.35 (4 elements), 343.13 (6), 343.28 (8); the paper quotes
343 for all three.</li>
<li><b>Eq. (14).</b> Delta K = M G1 is a sign slip (with moment inputs it is not even
dimensionally possible): we use Delta K = -Bu G1, which stiffens the panel as a position feedback
must. "Eq. (4)" for lambda in section IV means Eq. (6), with L the panel length.</li>
<li><b>Table 7.</b> Its caption ("two end elements") is misprinted: its 4-element column is
Table 1, all elements controlled, and so are its 6- and 8-element columns.</li>
<li><b>Velocity feedback.</b> The paper keeps only Delta K; the full LQR loop with G2 (column
"full") is usually a little higher for A_c &gt; 0, and much higher for A_c = 0.</li>
<li><b>Density.</b> rho = 0.025 lbf s^2/in^4 as printed is ~99x aluminium; it does not change
lambda, Omega^2 or the mode shapes, only the dimensional frequencies (10x lower) and so the scale
of the velocity states in the LQR cost, which the calibration of r absorbs.</li>
<li><b>Units of q and r.</b> The weights are applied to the state in inches and radians and to
the moments in lbf in / in (the paper's unit system); everything else is SI.</li>
</ul>
"""


def report_html(rep: PaperReproduction, images: dict[str, bytes]) -> str:
    """One self-contained HTML page: the tables, the figures (embedded PNG), the calibration."""
    md = tables_markdown(rep)
    body = [f"<h1>{html.escape(md.splitlines()[0].lstrip('# '))}</h1>"]
    table_open = False
    for line in md.splitlines()[1:]:
        if line.startswith("## "):
            if table_open:
                body.append("</table>")
                table_open = False
            body.append(f"<h2>{html.escape(line[3:])}</h2>")
        elif line.startswith("| ---"):
            continue
        elif line.startswith("|"):
            cells = [html.escape(x.strip()) for x in line.strip("|").split("|")]
            if not table_open:
                body.append("<table>")
                table_open = True
                body.append("<tr>" + "".join(f"<th>{x}</th>" for x in cells) + "</tr>")
            else:
                body.append("<tr>" + "".join(f"<td>{x}</td>" for x in cells) + "</tr>")
        elif line.startswith("- "):
            body.append(f"<p>&bull; {html.escape(line[2:])}</p>")
        elif line.strip():
            if table_open:
                body.append("</table>")
                table_open = False
            body.append(f"<p>{html.escape(line)}</p>")
    if table_open:
        body.append("</table>")
    body.append(discussion(rep))
    body.append("<h2>Figures</h2>")
    for name, data in images.items():
        b64 = base64.b64encode(data).decode("ascii")
        body.append(f'<figure><img alt="{name}" src="data:image/png;base64,{b64}">'
                    f"<figcaption>{html.escape(name)}</figcaption></figure>")
    style = ("body{font-family:sans-serif;max-width:1100px;margin:2em auto;padding:0 1em}"
             "table{border-collapse:collapse;margin:0.5em 0}td,th{border:1px solid #ccc;"
             "padding:2px 8px;text-align:right}figure{display:inline-block;margin:0.5em}"
             "img{max-width:100%}")
    return ("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
            "<title>panelflutter: paper reproduction</title>"
            f"<style>{style}</style></head><body>\n" + "\n".join(body) + "\n</body></html>\n")


def write_reproduction(rep: PaperReproduction, out: str | Path) -> list[Path]:
    """Write tables.json, tables.md, the PNG figures and report.html into ``out``."""
    from panelflutter.io import write_atomic, write_json

    d = Path(out)
    d.mkdir(parents=True, exist_ok=True)
    written = []
    write_json(d / "tables.json", tables_json(rep))
    write_atomic(d / "tables.md", lambda fh: fh.write(tables_markdown(rep)))
    written += [d / "tables.json", d / "tables.md"]
    images = {}
    for name, fig in rep.figures.items():
        images[name] = _png(fig)
        save(fig, str(d / f"{name}.png"))
        written.append(d / f"{name}.png")
    write_atomic(d / "report.html", lambda fh: fh.write(report_html(rep, images)))
    written.append(d / "report.html")
    return written
