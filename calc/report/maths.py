"""LaTeX formulas typeset to SVG with ziamath (pure Python; WeasyPrint renders no MathML).

A formula that ziamath cannot typeset raises :class:`FormulaError`: the note never falls back to
printing raw LaTeX in place of a formula. latex2mathml passes unknown commands through as text
(``\\foo`` becomes the identifier "\\foo"), so the MathML is inspected for a leftover backslash
and for ``merror`` before the SVG is drawn.
"""

from __future__ import annotations

import base64
import re
import xml.etree.ElementTree as ET
from dataclasses import dataclass

from calc.report.errors import FormulaError

__all__ = ["FormulaError", "Typeset", "svg_data_uri", "typeset"]

FORMULA_SIZE_PX = 14.0
"""Base font size of typeset formulas, CSS px (1 px = 0.75 pt): matches 10.5 pt body text."""

_MATHML_NS = "{http://www.w3.org/1998/Math/MathML}"


@dataclass(frozen=True)
class Typeset:
    """One typeset formula: its LaTeX source, the SVG and its size in CSS px."""

    latex: str
    svg: str
    width_px: float
    height_px: float

    @property
    def data_uri(self) -> str:
        """The SVG as a ``data:image/svg+xml;base64,...`` URI."""
        return svg_data_uri(self.svg)

    @property
    def width_pt(self) -> float:
        """Width in pt (for layout decisions)."""
        return self.width_px * 0.75


def svg_data_uri(svg: str) -> str:
    """Encode an SVG document as a base64 data URI."""
    return "data:image/svg+xml;base64," + base64.b64encode(svg.encode("utf-8")).decode("ascii")


def _check_mathml(latex: str, mathml: str) -> None:
    try:
        root = ET.fromstring(mathml)
    except ET.ParseError as exc:  # pragma: no cover - latex2mathml emits well-formed XML
        raise FormulaError(f"LaTeX {latex!r} gave invalid MathML: {exc}") from exc
    for el in root.iter():
        if el.tag == _MATHML_NS + "merror" or el.tag == "merror":
            raise FormulaError(f"LaTeX {latex!r} cannot be typeset (MathML error node)")
        text = (el.text or "") + (el.tail or "")
        if "\\" in text:
            raise FormulaError(
                f"LaTeX {latex!r} contains a command ziamath does not know: {text.strip()!r}"
            )


_SIZE_RE = re.compile(r'^<svg[^>]*\bwidth="([0-9.]+)"[^>]*\bheight="([0-9.]+)"')


def typeset(latex: str, *, size: float = FORMULA_SIZE_PX, inline: bool = False) -> Typeset:
    """Typeset ``latex`` to SVG; raise :class:`FormulaError` if it cannot be rendered."""
    import ziamath
    from ziamath.tex import tex2mml

    if not isinstance(latex, str) or not latex.strip():
        raise FormulaError(f"empty formula {latex!r}")
    try:
        mathml = tex2mml(latex, inline=inline)
    except Exception as exc:  # latex2mathml raises several unrelated exception types
        raise FormulaError(f"LaTeX {latex!r} cannot be parsed: {exc!r}") from exc
    _check_mathml(latex, mathml)
    saved = ziamath.config.svg2
    ziamath.config.svg2 = False  # plain paths, no <symbol>/<use>: faster in WeasyPrint
    try:
        svg = ziamath.Math(mathml, size=size).svg()
    except Exception as exc:
        raise FormulaError(f"LaTeX {latex!r} cannot be typeset: {exc!r}") from exc
    finally:
        ziamath.config.svg2 = saved
    m = _SIZE_RE.match(svg)
    if m is None:
        raise FormulaError(f"LaTeX {latex!r} gave an SVG without a size")
    width, height = float(m.group(1)), float(m.group(2))
    if not (width > 0 and height > 0):
        raise FormulaError(f"LaTeX {latex!r} gave an empty SVG")
    return Typeset(latex=latex, svg=svg, width_px=width, height_px=height)
