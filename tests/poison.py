"""A channel that kills the process evaluating it at some times: a plug-in that crashes its worker,
the poison chunk of the distributed-rendering tests.  Importable by the workers (they get the
tests' sys.path), so a compiled scene holding it pickles by reference."""

from __future__ import annotations

import multiprocessing
import os

import numpy as np


class PoisonChannel:
    """``inner``'s values, except that evaluating it at a time in [t0, t1) in a child process ends
    that process at once (as a segfault in a native library would)."""

    def __init__(self, inner, t0: float, t1: float):
        self.inner, self.t0, self.t1 = inner, t0, t1

    def __getattr__(self, name):  # times, value_shape, kind...: the inner channel's
        if name == "inner":
            raise AttributeError(name)
        return getattr(self.inner, name)

    def __call__(self, t, order: int = 0):
        t = np.asarray(t, dtype=float)
        if multiprocessing.parent_process() is not None and ((t >= self.t0) & (t < self.t1)).any():
            os._exit(70)
        return self.inner(t, order)
