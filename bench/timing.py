"""Timing shared by the benchmarks: ours and the peer, alternately, best of several runs."""

from __future__ import annotations

import time


def best_times(ours, peer, repeat: int = 5) -> list[float]:
    """Best-of-``repeat`` seconds of both, timed alternately so that drift in the machine's
    speed (frequency scaling, a busy neighbour) hits both alike."""
    ours(), peer()  # warm up
    best = [float("inf"), float("inf")]
    for _ in range(repeat):
        for j, fn in enumerate((ours, peer)):
            t0 = time.perf_counter()
            fn()
            best[j] = min(best[j], time.perf_counter() - t0)
    return best
