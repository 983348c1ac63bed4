"""LaTeX formulas typeset to SVG with ziamath (pure Python; WeasyPrint renders no MathML).

A formula that ziamath cannot typeset raises :class:`FormulaError`: the note never falls back to
printing raw LaTeX in place of a formula. latex2mathml passes unknown commands through as text
(``\\foo`` becomes the identifier "\\foo"), so the MathML is inspected for a leftover backslash
and for ``merror`` before the SVG is drawn.

Speed: the row latex2mathml wraps around a whole formula is dropped before ziamath sees it
(:func:`unwrap_top_row`; ziamath lays every row out twice, so the redundant outer row doubled the
work for the same SVG), a formula is typeset once per process (:func:`typeset` keeps the last results; a
:class:`Typeset` is immutable, so sharing it is safe) and its glyph outlines are written with as
few numbers as WeasyPrint has to read (:func:`compact_path`: no zero-length segments, ``T``
where a quadratic's control point is the reflection of the previous one, as TrueType outlines
have it between implied on-curve points).

For the PDF, :func:`formula_font` turns the formulas of a note into the glyphs of one TrueType
font (:mod:`calc.report.glyphfont`: the same filled outlines) and each formula into an SVG of one
``<text>`` of its glyph: WeasyPrint draws a glyph as one text run, where it parses an outline's
~60 numbers per glyph in Python (the 15 formulas of the default note: 0.5-1 s less rendering).
The standalone HTML keeps the outline SVGs (an ``<img>`` SVG cannot use the page's fonts in a
browser).

Threads: ziamath keeps process-wide settings and caches (``ziamath.config``, loaded fonts), so
typesetting holds :data:`_ZIAMATH_LOCK`. It is pure Python, so the lock costs no parallelism.
"""

from __future__ import annotations

import base64
import functools
import hashlib
import re
import threading
import xml.etree.ElementTree as ET
from collections.abc import Sequence
from dataclasses import dataclass

from calc.report.errors import FormulaError

__all__ = [
    "FormulaError",
    "FormulaFont",
    "Typeset",
    "compact_path",
    "formula_font",
    "svg_data_uri",
    "typeset",
    "unwrap_top_row",
]

FORMULA_SIZE_PX = 14.0
"""Base font size of typeset formulas, CSS px (1 px = 0.75 pt): matches 10.5 pt body text."""

_MATHML_NS = "{http://www.w3.org/1998/Math/MathML}"

_ZIAMATH_LOCK = threading.Lock()
"""Serialises the use of ziamath's process-wide configuration and font caches."""

CACHE_SIZE = 512
"""Typeset formulas kept per process (a note has about 20)."""

PATH_TOLERANCE_PX = 0.002
"""Largest move of a control point [CSS px] when a ``Q`` is written as ``T`` (ziamath writes
coordinates to 0.001 px)."""


@dataclass(frozen=True)
class Typeset:
    """One typeset formula: its LaTeX source, the SVG and its size in CSS px."""

    latex: str
    svg: str
    width_px: float
    height_px: float

    @functools.cached_property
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
_PATH_TOKEN = re.compile(r"[A-Za-z]|[-+]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][-+]?[0-9]+)?")
_D_ATTR = re.compile(r' d="([^"]*)"')
_ARITY = {"M": 2, "L": 2, "Q": 4, "Z": 0}


def compact_path(d: str, tol: float = PATH_TOLERANCE_PX) -> str:
    """The SVG path ``d`` with fewer numbers and the same outline (within ``tol`` [px]).

    Understands the absolute ``M``, ``L``, ``Q`` and ``Z`` commands ziamath writes, each with its
    own letter; any other command leaves ``d`` unchanged. A line to the current point is dropped
    and ``Q c, p`` becomes ``T p`` when ``c`` is within ``tol`` of the reflection of the previous
    control point about the current point (the control point ``T`` implies, SVG 1.1 section
    8.3.7). The check uses the implied point, so the error never accumulates along a contour.
    Numbers are copied as written.
    """
    toks = _PATH_TOKEN.findall(d)
    out: list[str] = []
    i, n = 0, len(toks)
    cur = start = (0.0, 0.0)
    ctrl: tuple[float, float] | None = None  # control point of the previous Q/T, as drawn
    while i < n:
        cmd = toks[i]
        k = _ARITY.get(cmd)
        if k is None:
            return d
        args = toks[i + 1 : i + 1 + k]
        if len(args) != k or any(a.isalpha() for a in args):
            return d
        i += 1 + k
        if cmd == "M":
            cur = start = (float(args[0]), float(args[1]))
            ctrl = None
            out.append(f"M{args[0]} {args[1]}")
        elif cmd == "L":
            pt = (float(args[0]), float(args[1]))
            if pt != cur:
                out.append(f"L{args[0]} {args[1]}")
            cur, ctrl = pt, None
        elif cmd == "Q":
            c = (float(args[0]), float(args[1]))
            end = (float(args[2]), float(args[3]))
            if ctrl is not None:
                refl = (2.0 * cur[0] - ctrl[0], 2.0 * cur[1] - ctrl[1])
                if abs(refl[0] - c[0]) <= tol and abs(refl[1] - c[1]) <= tol:
                    out.append(f"T{args[2]} {args[3]}")
                    cur, ctrl = end, refl
                    continue
            out.append(f"Q{args[0]} {args[1]} {args[2]} {args[3]}")
            cur, ctrl = end, c
        else:  # Z
            out.append("Z")
            cur, ctrl = start, None
    return "".join(out)


_MATH_OPEN = re.compile(r"^\s*<math\b[^>]*>")


def unwrap_top_row(mathml: str) -> str:
    """``mathml`` without the ``<mrow>`` that holds the whole formula, when there is one.

    ``<math>`` is itself a row (MathML 3, section 3.1.3.1; ziamath turns it into an ``mrow``),
    so a single attribute-free ``mrow`` child is a second row around the same content. ziamath
    lays out the children of every row twice (first without stretchy operators, to size them),
    so that redundant level doubles the typesetting time; the SVG is the same without it.
    Formulas with line breaks (ziamath handles rows of the top level specially) are returned
    unchanged, as is anything that is not one ``<math>`` with one such ``<mrow>``.
    """
    if "linebreak" in mathml:
        return mathml
    try:
        root = ET.fromstring(mathml)
    except ET.ParseError:
        return mathml
    if len(root) != 1 or (root.text or "").strip():
        return mathml
    row = root[0]
    if row.tag not in (_MATHML_NS + "mrow", "mrow") or row.attrib or (row.tail or "").strip():
        return mathml
    head = _MATH_OPEN.match(mathml)
    body = mathml[head.end() :].strip() if head else ""
    if not (head and body.startswith("<mrow>") and body.endswith("</mrow></math>")):
        return mathml
    return head.group(0) + body[len("<mrow>") : -len("</mrow></math>")] + "</math>"


def _compact_svg(svg: str) -> str:
    return _D_ATTR.sub(lambda m: f' d="{compact_path(m.group(1))}"', svg)


def typeset(latex: str, *, size: float = FORMULA_SIZE_PX, inline: bool = False) -> Typeset:
    """Typeset ``latex`` to SVG; raise :class:`FormulaError` if it cannot be rendered.

    Results are cached per process (:data:`CACHE_SIZE`); errors are not cached.
    """
    if not isinstance(latex, str) or not latex.strip():
        raise FormulaError(f"empty formula {latex!r}")
    return _typeset(latex, float(size), bool(inline))


@functools.lru_cache(maxsize=CACHE_SIZE)
def _typeset(latex: str, size: float, inline: bool) -> Typeset:
    import ziamath
    from ziamath.tex import tex2mml

    with _ZIAMATH_LOCK:
        try:
            mathml = tex2mml(latex, inline=inline)
        except Exception as exc:  # latex2mathml raises several unrelated exception types
            raise FormulaError(f"LaTeX {latex!r} cannot be parsed: {exc!r}") from exc
        _check_mathml(latex, mathml)
        mathml = unwrap_top_row(mathml)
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
    return Typeset(latex=latex, svg=_compact_svg(svg), width_px=width, height_px=height)


FONT_CACHE = 8
"""Formula fonts kept per process (a note has one)."""


@dataclass(frozen=True, eq=False)
class FormulaFont:
    """The formulas of one note as the glyphs of a font (see :func:`formula_font`)."""

    family: str
    """Font family name, unique to the glyphs (a hash of the formulas)."""
    uri: str
    """The TrueType font as a ``data:font/ttf;base64,...`` URI (for an ``@font-face`` rule)."""
    srcs: dict[str, str]
    """SVG of a formula -> data URI of the SVG that draws its glyph."""

    def src(self, ts: Typeset) -> str:
        """The image of ``ts`` for the PDF: its glyph, or its outlines when it has none."""
        return self.srcs.get(ts.svg) or ts.data_uri


_SVG_OPEN = re.compile(r"^<svg\b[^>]*>")


def formula_font(typesets: Sequence[Typeset]) -> FormulaFont | None:
    """The formulas ``typesets`` as the glyphs of one font, or None when none can be one.

    A formula whose SVG holds anything else than black filled outlines, or that is too large
    for the font's coordinates, keeps its outline SVG (:meth:`FormulaFont.src`). The glyph SVG
    has the formula's own ``<svg>`` element (size and viewBox) and draws the glyph at the origin
    of the viewBox at scale 1, so it covers the outlines exactly. Cached per process
    (:data:`FONT_CACHE`); the result is immutable.
    """
    unique = tuple(dict.fromkeys(ts.svg for ts in typesets))
    return _formula_font(unique) if unique else None


@functools.lru_cache(maxsize=FONT_CACHE)
def _formula_font(svgs: tuple[str, ...]) -> FormulaFont | None:
    from calc.report import glyphfont as gf

    glyphs, kept = [], []
    for svg in svgs:
        head = _SVG_OPEN.match(svg)
        size = _SIZE_RE.match(svg)
        outline = gf.glyph_outline(svg) if head and size else None
        advance = round(float(size.group(1)) * gf.UNITS_PER_PX) if size else 0
        if outline is None or not 0 < advance <= 0xFFFF:
            continue
        glyphs.append((outline, advance))
        kept.append((svg, head.group(0)))
    if not glyphs:
        return None
    family = "bcfm-" + hashlib.sha256("\0".join(svgs).encode("utf-8")).hexdigest()[:16]
    ys = [p[1] for outline, _ in glyphs for c in outline for p in c]
    font = gf.build_font(family, glyphs, max(0, max(ys, default=0)), min(0, min(ys, default=0)))
    px = gf.UNITS_PER_EM / gf.UNITS_PER_PX
    srcs = {}
    for i, (svg, head) in enumerate(kept):
        text = (
            f'{head}<text x="0" y="0" font-family="{family}" font-size="{px:g}" fill="black">'
            f"&#x{gf.FIRST_CODEPOINT + i:X};</text></svg>"
        )
        srcs[svg] = svg_data_uri(text)
    uri = "data:font/ttf;base64," + base64.b64encode(font).decode("ascii")
    return FormulaFont(family=family, uri=uri, srcs=srcs)
