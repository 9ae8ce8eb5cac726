"""Start-up: `inbetweener bake` of a small scene against `python -c "import numpy"` on the same machine.

Both run as fresh processes with bytecode caching on (as users run them), taken in turn, best of
several rounds; prints each one's best wall time and the ratio (the target is at most 3).
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SCENE = ROOT / "examples" / "ball.json"


def _best(cmd: list[str], env: dict, rounds: int) -> float:
    best = float("inf")
    for _ in range(rounds):
        t = time.perf_counter()
        subprocess.run(cmd, env=env, check=True, stdout=subprocess.DEVNULL)
        best = min(best, time.perf_counter() - t)
    return best


def main(rounds: int = 15) -> None:
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    exe = Path(sys.executable).parent / "inbetweener"
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "b.json")
        bake = [str(exe), "bake", str(SCENE), "-o", out]
        peer = [sys.executable, "-c", "import numpy"]
        for cmd in (bake, peer):  # warm the disk cache and write the bytecode
            subprocess.run(cmd, env=env, check=True, stdout=subprocess.DEVNULL)
        ours = theirs = float("inf")
        for _ in range(rounds):  # the two cases in turn, so that load on the machine hits both alike
            ours = min(ours, _best(bake, env, 1))
            theirs = min(theirs, _best(peer, env, 1))
    print(f"inbetweener bake {SCENE.name}: {ours * 1000:.0f} ms (best of {rounds})")
    print(f"python -c 'import numpy': {theirs * 1000:.0f} ms (best of {rounds})")
    print(f"ratio {ours / theirs:.2f} (target <= 3)")


if __name__ == "__main__":
    main()
