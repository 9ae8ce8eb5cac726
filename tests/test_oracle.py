"""The oracles' rule: a missing peer skips its tests on a developer's machine and fails them under CI."""

import os
import subprocess
import sys
from pathlib import Path

import pytest


@pytest.mark.slow
@pytest.mark.parametrize("ci, outcome", [("", "1 skipped"), ("true", "1 failed")])
def test_a_missing_oracle_skips_here_and_fails_under_ci(tmp_path, ci, outcome):
    (tmp_path / "test_peer.py").write_text(
        "from oracle import missing\n\ndef test_peer():\n    missing('the peer is not installed')\n"
    )
    env = {**os.environ, "CI": ci, "PYTHONPATH": str(Path(__file__).parent)}
    done = subprocess.run(
        [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", str(tmp_path)],
        capture_output=True,
        text=True,
        env=env,
        cwd=tmp_path,
        timeout=120,
    )
    assert outcome in done.stdout, done.stdout
