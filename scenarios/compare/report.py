"""The report of a ``robotarena compare`` output directory (``compare.json`` + PNG plots).

``compare.json`` holds ``scenario``, ``dts``, ``results`` (one entry per dt and
robot: ``dt``, ``robot`` and per comparison a mapping of metrics such as
``max_position_error`` in m or ``max_heading_error`` in rad) and
``convergence_order`` ({model: fitted order or null}). Unknown keys are shown
rather than rejected, so the compare tool can grow without breaking reports;
every PNG in the directory is embedded.
"""

from __future__ import annotations

import json
from html import escape
from pathlib import Path
from typing import Any

from robotarena.scenarios.compare.table import COMPARISON_MEANINGS, ORDER_MEANING
from robotarena.scenarios.errors import UserError
from robotarena.scenarios.report.html import image, page, table, write_page
from robotarena.scenarios.run.outdir import data_names

PLOT_CAPTIONS = {
    "paths.png": "x-y paths of both models (and the continuous-time reference)",
    "error_vs_time.png": "position error against time",
    "convergence.png": "log-log max position error against dt, with the fitted order and a "
                       "first-order reference slope",
}


def load_compare(directory: Path) -> dict[str, Any]:
    """``compare.json`` as a dict (UserError if missing or not a JSON object)."""
    path = directory / "compare.json"
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except OSError as exc:
        raise UserError(f"not a compare directory: cannot read {path}: {exc.strerror}") from None
    except ValueError as exc:
        raise UserError(f"cannot parse {path}: {exc}") from None
    if not isinstance(data, dict):
        raise UserError(f"{path}: expected a JSON object at the top")
    return data


def result_table(results: list[Any]) -> tuple[list[str], list[list[object]]]:
    """Headers and rows: scalar fields first (dt, robot, ...), then each comparison's metrics."""
    scalars: list[str] = []
    nested: list[tuple[str, str]] = []
    for entry in results:
        if not isinstance(entry, dict):
            continue
        for key, value in entry.items():
            if isinstance(value, dict):
                for metric in value:
                    if (key, metric) not in nested:
                        nested.append((key, metric))
            elif key not in scalars:
                scalars.append(key)
    headers = scalars + [f"{group}: {metric.replace('_', ' ')}" for group, metric in nested]
    rows = []
    for entry in results:
        if isinstance(entry, dict):
            row: list[object] = [entry.get(k) for k in scalars]
            row += [(entry.get(g) or {}).get(m) for g, m in nested]
            rows.append(row)
    return headers, rows


def compare_report_html(directory: Path) -> str:
    """The compare report page for ``directory``."""
    data = load_compare(directory)
    scenario = data.get("scenario")
    name = scenario.get("name") if isinstance(scenario, dict) else scenario
    title = f"Analytic vs engine cross-check: {name or directory.name}"
    parts = [f"<h1>{escape(title)}</h1>"]
    facts = [(k, v) for k, v in data.items()
             if k not in ("results", "convergence_order", "scenario") and not isinstance(v, dict)]
    facts = [(k, ", ".join(f"{x:g}" if isinstance(x, float) else str(x) for x in v)
              if isinstance(v, list) else v) for k, v in facts]  # fmt: skip
    versions = data.get("versions")
    if isinstance(versions, dict):
        facts.append(("versions", ", ".join(f"{k} {v}" for k, v in versions.items())))
    if facts:
        parts.append("<h2>Parameters</h2>" + table(["parameter", "value"], facts))
    order = data.get("convergence_order")
    if isinstance(order, dict) and order:
        parts.append("<h2>Convergence order against the continuous-time model</h2>")
        parts.append(f'<p class="note">{escape(ORDER_MEANING[0].upper() + ORDER_MEANING[1:])}.</p>')
        parts.append(table(["model", "fitted order"],
                           [(str(k), v if v is not None else "n/a") for k, v in order.items()]))
    results = data.get("results")
    if isinstance(results, list) and results:
        headers, rows = result_table(results)
        parts.append("<h2>Errors per dt and robot</h2>")
        parts.append('<p class="note">Worst over the run: position errors in m, heading '
                     "errors in rad. The comparisons:</p>")
        parts.append("<dl>" + "".join(f"<dt>{escape(k)}</dt><dd>{escape(v)}</dd>"
                                      for k, v in COMPARISON_MEANINGS.items()) + "</dl>")
        parts.append(table(headers, rows))
    known = list(PLOT_CAPTIONS)
    pngs = sorted(directory.glob("*.png"),
                  key=lambda p: (known.index(p.name) if p.name in known else len(known), p.name))
    if pngs:
        parts.append("<h2>Plots</h2>")
        for path in pngs:
            parts.append(image(path.read_bytes(), PLOT_CAPTIONS.get(path.name, path.stem)))
    return page(title, "\n".join(parts))


def write_compare_report(directory: Path, out: Path | None = None) -> Path:
    """Write the report of the compare output in ``directory`` (default ``report.html`` there)."""
    directory = Path(directory)
    html = compare_report_html(directory)
    target = Path(out) if out is not None else directory / "report.html"
    return write_page(target, html, directory, data_names("compare"))
