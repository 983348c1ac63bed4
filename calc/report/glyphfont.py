"""A minimal TrueType font whose glyphs are whole typeset formulas, written without fontTools.

Why: WeasyPrint parses every number of an SVG path in Python, so the ~15 formulas of a note
(~600 glyph outlines, ~35,000 numbers) cost it more than all the rest of the note's drawing.
A glyph of a font costs it one text run, and the outline is copied into the PDF by HarfBuzz's
subsetter (C). :func:`formula_font` turns the filled outlines of the formula SVGs (the same
outlines, from the same math font) into one glyph each and writes the font.

Format: TrueType ``glyf`` outlines (quadratic, as ziamath writes them), one simple glyph per
formula, mapped to the Private Use Area from :data:`FIRST_CODEPOINT` on. Coordinates are font
units of 1/:data:`UNITS_PER_PX` CSS px (0.03 px, below anything a printer resolves); a formula
that does not fit the 16-bit coordinate range, or whose SVG holds anything but black filled
``path``/``rect`` elements in absolute coordinates, gets no glyph (the caller keeps its SVG).
The font is deterministic (no dates) and holds the tables FreeType, fontconfig, Pango and
HarfBuzz read: cmap, glyf, head, hhea, hmtx, loca, maxp, name, OS/2, post.
"""

from __future__ import annotations

import re
import struct
import xml.etree.ElementTree as ET
from collections.abc import Sequence

__all__ = ["FIRST_CODEPOINT", "UNITS_PER_EM", "UNITS_PER_PX", "build_font", "glyph_outline"]

UNITS_PER_PX = 32
"""Font units per CSS px of the formula SVGs."""
UNITS_PER_EM = 16384
"""The em of the font: a glyph drawn at font-size UNITS_PER_EM / UNITS_PER_PX px is at scale 1."""
FIRST_CODEPOINT = 0xE000
"""Codepoint of the first glyph (Private Use Area)."""

_SVG_NS = "{http://www.w3.org/2000/svg}"
_TOKEN = re.compile(r"[A-Za-z]|[-+]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][-+]?[0-9]+)?")
_LIMIT = 32767

Contour = list[tuple[int, int, bool]]
"""(x, y, on-curve) points of one closed contour, font units, y up."""


def _path_contours(d: str) -> list[list[tuple[float, float, bool]]] | None:
    """The contours of an SVG path of absolute M/L/Q/T/Z commands (SVG units, y down)."""
    toks = _TOKEN.findall(d)
    out: list[list[tuple[float, float, bool]]] = []
    cur: list[tuple[float, float, bool]] | None = None
    x = y = 0.0
    ctrl: tuple[float, float] | None = None
    i, n = 0, len(toks)
    try:
        while i < n:
            cmd = toks[i]
            i += 1
            if cmd == "M":
                x, y = float(toks[i]), float(toks[i + 1])
                i += 2
                cur = [(x, y, True)]
                out.append(cur)
                ctrl = None
            elif cmd == "L" and cur is not None:
                x, y = float(toks[i]), float(toks[i + 1])
                i += 2
                cur.append((x, y, True))
                ctrl = None
            elif cmd == "Q" and cur is not None:
                cx, cy = float(toks[i]), float(toks[i + 1])
                x, y = float(toks[i + 2]), float(toks[i + 3])
                i += 4
                cur += [(cx, cy, False), (x, y, True)]
                ctrl = (cx, cy)
            elif cmd == "T" and cur is not None:
                cx, cy = (2.0 * x - ctrl[0], 2.0 * y - ctrl[1]) if ctrl else (x, y)
                x, y = float(toks[i]), float(toks[i + 1])
                i += 2
                cur += [(cx, cy, False), (x, y, True)]
                ctrl = (cx, cy)
            elif cmd == "Z" and cur is not None:
                x, y = cur[0][0], cur[0][1]
                cur = None
                ctrl = None
            else:
                return None
    except (IndexError, ValueError):
        return None
    return out


def _area(c: Sequence[tuple[float, float, bool]]) -> float:
    """Twice the signed area of the polygon through the contour's points."""
    a = 0.0
    for (x0, y0, _), (x1, y1, _) in zip(c, [*c[1:], c[0]], strict=True):
        a += x0 * y1 - x1 * y0
    return a


def glyph_outline(svg: str) -> list[Contour] | None:
    """The filled outline of a formula SVG as glyph contours (font units, y up), or None when
    the SVG holds anything else than black filled paths and rectangles without transforms."""
    try:
        root = ET.fromstring(svg)
    except ET.ParseError:
        return None
    glyphs: list[list[tuple[float, float, bool]]] = []
    rects: list[list[tuple[float, float, bool]]] = []
    for el in root.iter():
        tag = el.tag[len(_SVG_NS) :] if el.tag.startswith(_SVG_NS) else el.tag
        allowed = {"fill", "d"} if tag == "path" else {"fill", "x", "y", "width", "height"}
        if tag in ("svg", "g"):
            if tag == "g" and set(el.attrib) - {"fill"}:
                return None
            if el.get("fill", "black") != "black":
                return None
            continue
        if tag not in ("path", "rect") or set(el.attrib) - allowed:
            return None
        if el.get("fill", "black") != "black":
            return None
        if tag == "path":
            cs = _path_contours(el.get("d", ""))
            if cs is None:
                return None
            glyphs += cs
        else:
            try:
                x, y, w, h = (float(el.get(k, "")) for k in ("x", "y", "width", "height"))
            except ValueError:
                return None
            rects.append([(x, y, True), (x + w, y, True), (x + w, y + h, True), (x, y + h, True)])
    # Outer contours of the font's glyphs share one orientation (the largest contour is an outer
    # one); rectangles get the same, so that where they overlap a glyph the non-zero rule fills.
    sign = 1.0
    if glyphs:
        sign = 1.0 if _area(max(glyphs, key=lambda c: abs(_area(c)))) > 0 else -1.0
    for r in rects:
        glyphs.append(r if _area(r) * sign > 0 else [r[0], *reversed(r[1:])])
    out: list[Contour] = []
    for c in glyphs:
        pts = [(round(px * UNITS_PER_PX), round(-py * UNITS_PER_PX), on) for px, py, on in c]
        if len(pts) > 1 and pts[-1][2] and pts[-1][:2] == pts[0][:2]:
            pts.pop()  # TrueType contours close themselves
        if len(pts) < 2:
            continue
        if any(abs(px) > _LIMIT or abs(py) > _LIMIT for px, py, _ in pts):
            return None
        out.append(pts)
    return out


def _simple_glyph(contours: Sequence[Contour]) -> tuple[bytes, tuple[int, int, int, int], int]:
    """The glyf record of a simple glyph, its bounding box and number of points."""
    if not contours:
        return b"", (0, 0, 0, 0), 0
    xs = [p[0] for c in contours for p in c]
    ys = [p[1] for c in contours for p in c]
    bbox = (min(xs), min(ys), max(xs), max(ys))
    ends, flags = [], bytearray()
    xb, yb = bytearray(), bytearray()
    px = py = 0
    count = 0
    for c in contours:
        for x, y, on in c:
            f = 0x01 if on else 0x00
            dx, dy = x - px, y - py
            px, py = x, y
            if dx == 0:
                f |= 0x10
            elif -255 <= dx <= 255:
                f |= 0x02 | (0x10 if dx > 0 else 0)
                xb.append(abs(dx))
            else:
                xb += struct.pack(">h", dx)
            if dy == 0:
                f |= 0x20
            elif -255 <= dy <= 255:
                f |= 0x04 | (0x20 if dy > 0 else 0)
                yb.append(abs(dy))
            else:
                yb += struct.pack(">h", dy)
            flags.append(f)
        count += len(c)
        ends.append(count - 1)
    head = struct.pack(">h4h", len(contours), *bbox)
    body = struct.pack(f">{len(ends)}HH", *ends, 0) + bytes(flags) + bytes(xb) + bytes(yb)
    data = head + body
    return data + b"\0" * (-len(data) % 4), bbox, count


def _checksum(data: bytes) -> int:
    data += b"\0" * (-len(data) % 4)
    return sum(struct.unpack(f">{len(data) // 4}I", data)) & 0xFFFFFFFF


def _name_table(family: str) -> bytes:
    names = [(1, family), (2, "Regular"), (3, family), (4, family), (6, family)]
    records, strings = [], b""
    for name_id, text in names:
        raw = text.encode("utf-16-be")
        records.append(struct.pack(">6H", 3, 1, 0x0409, name_id, len(raw), len(strings)))
        strings += raw
    return struct.pack(">3H", 0, len(names), 6 + 12 * len(names)) + b"".join(records) + strings


def _cmap_table(n: int) -> bytes:
    """cmap with one format-4 subtable (Windows, Unicode BMP): FIRST_CODEPOINT + i -> glyph i + 1."""
    last = FIRST_CODEPOINT + n - 1
    seg = struct.pack(
        ">9H",
        last, 0xFFFF,  # endCode
        0,  # reservedPad
        FIRST_CODEPOINT, 0xFFFF,  # startCode
        (1 - FIRST_CODEPOINT) % 0x10000, 1,  # idDelta (modulo 65536)
        0, 0,  # idRangeOffset
    )
    sub = struct.pack(">7H", 4, 14 + len(seg), 0, 4, 4, 1, 0) + seg
    return struct.pack(">2H", 0, 1) + struct.pack(">2HI", 3, 1, 12) + sub


def build_font(
    family: str, glyphs: Sequence[tuple[Sequence[Contour], int]], ascent: int, descent: int
) -> bytes:
    """The TrueType font ``family`` with one glyph per (contours, advance width) of ``glyphs``
    (font units), glyph i + 1 at codepoint FIRST_CODEPOINT + i; ascent/descent [font units]
    (descent negative) give the line metrics."""
    n = len(glyphs) + 1  # glyph 0: .notdef, empty
    glyf, loca = b"", [0]
    hmtx = struct.pack(">Hh", 0, 0)
    bboxes, max_points, max_contours, max_adv = [], 0, 0, 0
    for contours, advance in glyphs:
        data, bbox, points = _simple_glyph(contours)
        glyf += data
        loca.append(len(glyf))
        hmtx += struct.pack(">Hh", advance, bbox[0])
        if data:
            bboxes.append(bbox)
        max_points, max_contours = max(max_points, points), max(max_contours, len(contours))
        max_adv = max(max_adv, advance)
    loca = [0, *loca]  # glyph 0 (.notdef) is empty
    box = (
        min((b[0] for b in bboxes), default=0),
        min((b[1] for b in bboxes), default=0),
        max((b[2] for b in bboxes), default=0),
        max((b[3] for b in bboxes), default=0),
    )
    head = struct.pack(
        ">IIIIHHqq4hHHhhh",
        0x00010000, 0x00010000, 0, 0x5F0F3CF5, 0x0001, UNITS_PER_EM, 0, 0,
        *box, 0, 8, 2, 1, 0,
    )
    hhea = struct.pack(
        ">I3hH3h3h4hhH",
        0x00010000, ascent, descent, 0, max_adv, min(0, box[0]), 0, box[2],
        1, 0, 0, 0, 0, 0, 0, 0, n,
    )
    maxp = struct.pack(">I14H", 0x00010000, n, max_points, max_contours, 0, 0, 2, *[0] * 8)
    last = FIRST_CODEPOINT + len(glyphs) - 1
    os2 = struct.pack(
        ">HhHHH10hh10s4I4sHHHhhhHHIIhhHHH",
        4, min(_LIMIT, max_adv // max(1, len(glyphs))), 400, 5, 0,
        *[0] * 10, 0, b"\0" * 10, 0, 1 << 28, 0, 0, b"NONE", 0x0040,
        FIRST_CODEPOINT, last, ascent, descent, 0, max(0, ascent), max(0, -descent),
        1, 0, 0, 0, 0, 32, 0,
    )
    post = struct.pack(">IIhhIIIII", 0x00030000, 0, 0, 0, 0, 0, 0, 0, 0)
    tables = {
        b"OS/2": os2,
        b"cmap": _cmap_table(len(glyphs)),
        b"glyf": glyf,
        b"head": head,
        b"hhea": hhea,
        b"hmtx": hmtx,
        b"loca": struct.pack(f">{len(loca)}I", *loca),
        b"maxp": maxp,
        b"name": _name_table(family),
        b"post": post,
    }
    return _sfnt(tables)


def _sfnt(tables: dict[bytes, bytes]) -> bytes:
    tags = sorted(tables)
    num = len(tags)
    power = 1 << (num.bit_length() - 1)
    header = struct.pack(">IHHHH", 0x00010000, num, power * 16, power.bit_length() - 1,
                         num * 16 - power * 16)
    offset = 12 + 16 * num
    records, body = b"", b""
    head_at = 0
    for tag in tags:
        data = tables[tag]
        if tag == b"head":
            head_at = offset + len(body)
        records += struct.pack(">4sIII", tag, _checksum(data), offset + len(body), len(data))
        body += data + b"\0" * (-len(data) % 4)
    font = bytearray(header + records + body)
    adjust = (0xB1B0AFBA - _checksum(bytes(font))) & 0xFFFFFFFF
    font[head_at + 8 : head_at + 12] = struct.pack(">I", adjust)
    return bytes(font)
