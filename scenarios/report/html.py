"""Small HTML builders for self-contained reports: escaped text, tables, embedded PNG images.

Everything is inline (CSS in a ``<style>`` element, images as
``data:image/png;base64`` URIs), so a report opens offline and its figures survive being
mailed as one file; only a run's video is linked (it lives beside the report).
"""

from __future__ import annotations

import base64
import math
import stat
from collections.abc import Collection, Sequence
from html import escape
from pathlib import Path

from robotarena.scenarios.errors import UserError
from robotarena.scenarios.guard.safeio import check_file_target, output_dir, write_file
from robotarena.scenarios.run.outdir import lstat_or_none

GENERATOR_META = '<meta name="generator" content="robotarena">'
"""What :func:`page` puts in every page's head: how a later write knows the page is its own."""

_HEAD = '<!DOCTYPE html>\n<html lang="en">\n<head>\n<meta charset="utf-8">\n'
_HEAD_BYTES = 16384  # how much of an existing file is read to recognise a page

CSS = """
body { font-family: -apple-system, "Segoe UI", Helvetica, Arial, sans-serif; margin: 2em auto;
       max-width: 1100px; padding: 0 1em; color: #1b1b1b; }
h1 { margin-bottom: 0.2em; } h2 { margin-top: 1.6em; border-bottom: 1px solid #ddd; }
table { border-collapse: collapse; margin: 0.6em 0; font-size: 0.9em; display: block;
        overflow-x: auto; max-width: 100%; }
th, td { border: 1px solid #d0d0d0; padding: 0.25em 0.6em; text-align: left; }
th { background: #f3f3f3; } td.num { text-align: right; font-variant-numeric: tabular-nums; }
figure { display: inline-block; margin: 0.5em 1em 0.5em 0; vertical-align: top; }
figure img { max-width: 100%; border: 1px solid #eee; }
figcaption { font-size: 0.85em; color: #555; }
.swatch { display: inline-block; width: 0.9em; height: 0.9em; margin-right: 0.4em;
          border-radius: 50%; vertical-align: middle; }
.note { color: #555; font-size: 0.9em; }
.legend { list-style: none; padding: 0; display: flex; flex-wrap: wrap; gap: 0.3em 1.2em;
          font-size: 0.9em; }
.frames { display: grid; grid-template-columns: repeat(auto-fill, minmax(420px, 1fr));
          gap: 0.8em; }
.frames figure { margin: 0; }
.video { max-width: 100%; max-height: 80vh; border: 1px solid #eee; }
"""


def cell(value: object, digits: int = 4) -> str:
    """A table cell: numbers right-aligned with ``digits`` significant digits, None as a dash."""
    if value is None:
        return "<td>&ndash;</td>"
    if isinstance(value, bool):
        return f"<td>{escape(str(value).lower())}</td>"
    if isinstance(value, int):
        return f'<td class="num">{value}</td>'
    if isinstance(value, float):
        text = "&ndash;" if math.isnan(value) else escape(f"{value:.{digits}g}")
        return f'<td class="num">{text}</td>'
    return f"<td>{escape(str(value))}</td>"


def table(headers: Sequence[str], rows: Sequence[Sequence[object]], *,
          raw_first: bool = False) -> str:  # fmt: skip
    """An HTML table; with ``raw_first`` the first column is trusted HTML (already escaped)."""
    head = "".join(f"<th>{escape(h)}</th>" for h in headers)
    body = []
    for row in rows:
        cells = [f"<td>{row[0]}</td>" if raw_first else cell(row[0])]
        cells += [cell(v) for v in row[1:]]
        body.append("<tr>" + "".join(cells) + "</tr>")
    return f"<table><thead><tr>{head}</tr></thead><tbody>{''.join(body)}</tbody></table>"


def image(png: bytes, caption: str, width: int | None = None) -> str:
    """A figure with the PNG embedded as a base64 data URI."""
    data = base64.b64encode(png).decode("ascii")
    size = f' width="{width}"' if width else ""
    return (f'<figure><img alt="{escape(caption)}"{size} src="data:image/png;base64,{data}">'
            f"<figcaption>{escape(caption)}</figcaption></figure>")


def swatch(color: str, name: str) -> str:
    """A coloured dot followed by ``name`` (escaped)."""
    return f'<span class="swatch" style="background:{escape(color)}"></span>{escape(name)}'


def page(title: str, body: str, css: str = "") -> str:
    """A complete HTML5 document; ``css`` adds a style sheet after the shared :data:`CSS`."""
    extra = f"<style>{css}</style>\n" if css else ""
    return (f"{_HEAD}{GENERATOR_META}\n<title>{escape(title)}</title>\n<style>{CSS}</style>\n"
            f"{extra}</head>\n<body>\n{body}\n</body>\n</html>\n")


def is_own_page(path: Path) -> bool:
    """Whether the regular file ``path`` is a page robotarena wrote: the generator meta tag
    of :func:`page`, or (pages written before it) the same head and style sheet."""
    try:
        with open(path, "rb") as handle:
            head = handle.read(_HEAD_BYTES).decode("utf-8", errors="replace")
    except OSError:
        return False
    if not head.startswith(_HEAD):
        return False
    return GENERATOR_META in head or f"<style>{CSS}</style>" in head


def write_page(target: Path, html: str, run_dir: Path | None = None,
               reserved: Collection[str] = ()) -> Path:
    """Write ``html`` to ``target`` (creating its folder) through a temporary file renamed
    onto it, so it is never half-written; a UserError naming it on failure.

    An existing ``target`` is replaced only if it is a page robotarena wrote
    (:func:`is_own_page`); a name in ``reserved`` inside ``run_dir`` (the directory's own
    data files) is refused whether or not it exists.
    """
    target = Path(target)
    if (run_dir is not None and target.name in reserved
            and target.resolve().parent == Path(run_dir).resolve()):
        raise UserError(f"--out {target} is one of the files of {run_dir}; a report never "
                        "replaces them: choose another --out (e.g. report.html)")
    info = lstat_or_none(target, f"cannot write the report to {target}")
    if info is not None and stat.S_ISLNK(info.st_mode):
        check_file_target(target, "report")  # the refusal that names the link
    if info is not None and not (stat.S_ISREG(info.st_mode) and is_own_page(target)):
        raise UserError(f"--out {target} exists and is not a report robotarena wrote; it "
                        "replaces only its own pages: choose a new file or remove it first")
    output_dir(target.parent)
    return write_file(target, html, "report")
