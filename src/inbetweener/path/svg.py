"""SVG path data (the ``d`` attribute) to path segments, per SVG 1.1 §8.3 and its arc notes (F.6)."""

from __future__ import annotations

import math
import re

import numpy as np

from ..curves.piecewise import bernstein_to_power
from ..errors import InputError
from .chain import Arc

_TOKEN = re.compile(r"\s*,?\s*(?:([MmLlHhVvCcSsQqTtAaZz])|([+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?))")
_ARGS = {"m": 2, "l": 2, "h": 1, "v": 1, "c": 6, "s": 4, "q": 4, "t": 2, "a": 7, "z": 0}


def _tokens(d: str):
    pos = 0
    n = len(d)
    while pos < n:
        if d[pos:].strip() == "":
            return
        m = _TOKEN.match(d, pos)
        if not m or m.end() == pos:
            bad = pos + len(d[pos:]) - len(d[pos:].lstrip(" \t\r\n,"))  # the offending character itself
            raise InputError(f"malformed SVG path data at character {bad}: unexpected {d[bad : bad + 12]!r}")
        start = m.start(1) if m.group(1) else m.start(2)
        yield (m.group(1), None, start) if m.group(1) else (None, m.group(2), start)
        pos = m.end()


def parse_svg(d: str) -> tuple[list, list[int]]:
    """SegmentChain (cubic power coefficients or :class:`Arc`) and the indices where subpaths start."""
    if not isinstance(d, str) or not d.strip():
        raise InputError("empty SVG path data")
    toks = list(_tokens(d))
    segments: list = []
    breaks: list[int] = []
    cur = np.zeros(2)
    start = np.zeros(2)
    last_cubic = last_quad = None
    cmd = None
    k = 0

    def add(seg_ctrl):
        ctrl = np.asarray(seg_ctrl, dtype=float)
        if np.allclose(ctrl, ctrl[0], atol=0, rtol=0):
            return  # zero-length: skipped, never divided by
        segments.append(bernstein_to_power(ctrl))

    while k < len(toks):
        letter, _, at = toks[k]
        if letter is not None:
            if cmd is None and letter not in "Mm":
                raise InputError(f"malformed SVG path data at character {at}: a path must start with a moveto (M or m)")
            cmd = letter
            k += 1
        elif cmd is None:
            raise InputError(f"malformed SVG path data at character {at}: a path must start with a command (M or m)")
        elif cmd in "Zz":
            raise InputError(f"malformed SVG path data at character {at}: a number after Z")
        low = cmd.lower()
        rel = cmd.islower()
        count = _ARGS[low]
        if low == "z":
            if not np.allclose(cur, start):
                add([cur, start])
            cur = start.copy()
            last_cubic = last_quad = None
            continue
        if low == "a":
            # flags may run into the next number: "a25,25 -30 0,1 50,-25" and also "011 50"
            nums = []
            while len(nums) < 7:
                if k >= len(toks) or toks[k][0] is not None:
                    where = toks[k][2] if k < len(toks) else len(d)
                    raise InputError(f"malformed SVG path data at character {where}: command {cmd!r} needs 7 numbers")
                text, tat = toks[k][1], toks[k][2]
                if len(nums) in (3, 4) and len(text) > 1 and text[0] in "01" and text[1] in "01.":
                    nums.append(float(text[0]))
                    toks[k] = (None, text[1:], tat + 1)
                    continue
                nums.append(float(text))
                k += 1
            args = nums
        else:
            args = []
            for j in range(count):
                if k >= len(toks) or toks[k][0] is not None:
                    where = toks[k][2] if k < len(toks) else len(d)
                    raise InputError(
                        f"malformed SVG path data at character {where}: command {cmd!r} needs {count} numbers"
                    )
                args.append(float(toks[k][1]))
                k += 1
        base = cur if rel else np.zeros(2)
        if low == "m":
            cur = base + args
            start = cur.copy()
            if segments or breaks:
                breaks.append(len(segments))
            cmd = "l" if rel else "L"  # further pairs are line-tos
            last_cubic = last_quad = None
            continue
        if low in "lhv":
            if low == "l":
                p = base + args
            elif low == "h":
                p = np.array([args[0] + (cur[0] if rel else 0.0), cur[1]])
            else:
                p = np.array([cur[0], args[0] + (cur[1] if rel else 0.0)])
            add([cur, p])
            cur = p
            last_cubic = last_quad = None
        elif low in "cs":
            if low == "c":
                c1, c2, p = base + args[0:2], base + args[2:4], base + args[4:6]
            else:
                c1 = 2 * cur - last_cubic if last_cubic is not None else cur.copy()
                c2, p = base + args[0:2], base + args[2:4]
            add([cur, c1, c2, p])
            last_cubic, last_quad = c2, None
            cur = p
        elif low in "qt":
            if low == "q":
                c1, p = base + args[0:2], base + args[2:4]
            else:
                c1 = 2 * cur - last_quad if last_quad is not None else cur.copy()
                p = base + args[0:2]
            add([cur, c1, p])
            last_quad, last_cubic = c1, None
            cur = p
        else:
            rx, ry, phi, large, sweep = args[0], args[1], args[2], args[3], args[4]
            p = base + args[5:7]
            arc = _arc(cur, p, rx, ry, phi, large != 0, sweep != 0)
            if arc is None:
                add([cur, p])
            elif not isinstance(arc, str):
                segments.append(arc)
            cur = p
            last_cubic = last_quad = None
    if not segments:
        raise InputError("SVG path data with no segment of positive length")
    return segments, [0] + breaks


def _arc(p0, p1, rx, ry, phi_deg, large: bool, sweep: bool):
    """Endpoint to center parameterization (SVG 1.1 F.6.5), radii scaled up if too small."""
    if np.allclose(p0, p1):
        return "skip"
    rx, ry = abs(rx), abs(ry)
    if rx == 0 or ry == 0:
        return None  # a straight line, as the spec says
    phi = math.radians(phi_deg % 360)
    cp, sp = math.cos(phi), math.sin(phi)
    dx, dy = (p0 - p1) / 2
    x1 = cp * dx + sp * dy
    y1 = -sp * dx + cp * dy
    lam = (x1 / rx) ** 2 + (y1 / ry) ** 2
    if lam >= 1:  # radii too small: scaled up until the chord is a diameter, centre at its middle
        rx, ry = rx * math.sqrt(lam), ry * math.sqrt(lam)
        co = 0.0
    else:
        num = rx * rx * ry * ry - rx * rx * y1 * y1 - ry * ry * x1 * x1
        den = rx * rx * y1 * y1 + ry * ry * x1 * x1
        co = math.sqrt(max(0.0, num / den))
    if large == sweep:
        co = -co
    cx1, cy1 = co * rx * y1 / ry, -co * ry * x1 / rx
    cx = cp * cx1 - sp * cy1 + (p0[0] + p1[0]) / 2
    cy = sp * cx1 + cp * cy1 + (p0[1] + p1[1]) / 2

    def ang(ux, uy, vx, vy):
        return math.atan2(ux * vy - uy * vx, ux * vx + uy * vy)

    t0 = ang(1, 0, (x1 - cx1) / rx, (y1 - cy1) / ry)
    dt = ang((x1 - cx1) / rx, (y1 - cy1) / ry, (-x1 - cx1) / rx, (-y1 - cy1) / ry)
    if not sweep and dt > 0:
        dt -= 2 * math.pi
    elif sweep and dt < 0:
        dt += 2 * math.pi
    a = rx * np.array([cp, sp])
    b = ry * np.array([-sp, cp])
    return Arc(np.array([cx, cy]), a, b, t0, dt)
