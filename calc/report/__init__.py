"""The engineering note of bridge-check: HTML and PDF rendering of a ``CheckResult``.

Entry points: :func:`write_note` (PDF and/or HTML, written atomically), :func:`render_note` (both
in memory) and :func:`render_html`.

This subpackage is the only place that imports jinja2, matplotlib, ziamath and weasyprint; it is
imported lazily by the CLI and never by ``calc/__init__.py``, so ``import calc`` stays light.
"""

from __future__ import annotations

from calc.report.errors import FormulaError, NoteError
from calc.report.render import render_html, render_note, render_pdf, write_note

__all__ = ["FormulaError", "NoteError", "render_html", "render_note", "render_pdf", "write_note"]
