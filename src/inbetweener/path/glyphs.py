"""Text as outlines: a line of text in the bundled font (DejaVu Sans), laid out glyph by glyph.

The glyphs' own contours (TrueType quadratics) are read with fontTools, scaled to the text's size
(font units per em -> pixels) and flipped to y down; each glyph advances by its advance width, unhinted
and unkerned, so the layout is the font's own at any size (browsers given ``font-kerning: none`` set it
the same).  The line's baseline is placed so that the font's ascent-to-descent band is centred on the
origin, and its start so that its left, middle or right is there (``align``).
"""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path

import numpy as np

from .outline import Contour, Outline

FONT = Path(__file__).resolve().parents[1] / "fonts" / "DejaVuSans.ttf"


@lru_cache(maxsize=1)
def _font():
    from fontTools.ttLib import TTFont

    font = TTFont(str(FONT), lazy=True)
    return font, font.getGlyphSet(), font.getBestCmap(), font["head"].unitsPerEm


@lru_cache(maxsize=4096)
def _glyph(name: str) -> tuple[float, tuple]:
    """(advance, contours) of one glyph in font units, y up: contours as (verbs, points)."""
    from fontTools.pens.basePen import BasePen

    font, glyphs, _, _ = _font()

    class Recorder(BasePen):
        def __init__(self):
            super().__init__(glyphs)
            self.contours, self.verbs, self.points = [], [], []

        def _moveTo(self, p):
            self.verbs, self.points = [], [p]

        def _lineTo(self, p):
            self.verbs.append("L")
            self.points.append(p)

        def _qCurveToOne(self, c, p):
            self.verbs.append("Q")
            self.points += [c, p]

        def _curveToOne(self, c1, c2, p):
            self.verbs.append("C")
            self.points += [c1, c2, p]

        def _closePath(self):
            if self.verbs:
                self.contours.append((tuple(self.verbs), np.array(self.points, dtype=float)))

        _endPath = _closePath

    pen = Recorder()
    glyphs[name].draw(pen)
    return float(font["hmtx"][name][0]), tuple(pen.contours)


def metrics(size: float) -> tuple[float, float]:
    """(ascent, descent) of the font at ``size`` px, both positive (hhea's)."""
    font, _, _, upem = _font()
    return font["hhea"].ascent * size / upem, -font["hhea"].descent * size / upem


def text_width(text: str, size: float) -> float:
    _, _, cmap, upem = _font()
    return sum(_glyph(cmap.get(ord(ch), ".notdef"))[0] for ch in text) * size / upem


def text_outline(text: str, size: float, align: str = "center") -> Outline:
    """The glyphs of one line of ``text`` at ``size`` px, placed as the module's docstring says."""
    _, _, cmap, upem = _font()
    scale = size / upem
    ascent, descent = metrics(size)
    x = {"left": 0.0, "center": -text_width(text, size) / 2, "right": -text_width(text, size)}[align]
    baseline = (ascent - descent) / 2
    contours = []
    for ch in text:
        advance, glyph = _glyph(cmap.get(ord(ch), ".notdef"))
        for verbs, pts in glyph:
            placed = np.c_[x + pts[:, 0] * scale, baseline - pts[:, 1] * scale]
            contours.append(Contour(verbs, placed, (), True))
        x += advance * scale
    return Outline(tuple(contours))
