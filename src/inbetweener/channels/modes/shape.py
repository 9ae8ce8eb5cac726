"""The built-in shape blending modes: ``build(a, b)`` of two corresponding outlines (N, 2) returns
``blend(u) -> (M, N, 2)``, the in-betweens at local parameters u (see :mod:`inbetweener.morph.shape`).

* ``linear``: B_i = (1 - u) A_i + u E_i, the chapter's per-vertex formula (star -> sword);
* ``intrinsic``: edge lengths and directions interpolated (Sederberg, Gao, Wang and Mu 1993);
* ``arap``: as-rigid-as-possible (Alexa, Cohen-Or and Levin 2000), prefactored once per pair.
"""

from __future__ import annotations

from functools import partial

from ..registry import Interpolator, register


def _blend(method: str, a, b):
    from ...morph.shape import blend

    return partial(blend, a, b, method=method)


def _arap(a, b):
    from ...morph.shape import ARAP

    return ARAP(a, b)


for _mode in (
    Interpolator("linear", kind="shape", build=partial(_blend, "linear"), doc="per-vertex linear (the chapter's)"),
    Interpolator(
        "intrinsic", kind="shape", build=partial(_blend, "intrinsic"), doc="edge lengths and directions interpolated"
    ),
    Interpolator("arap", kind="shape", build=_arap, doc="as-rigid-as-possible (Alexa, Cohen-Or and Levin 2000)"),
):
    register(_mode)
