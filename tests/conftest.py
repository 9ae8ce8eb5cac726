"""Shared fixtures: the real peers used as oracles (Blender's bpy, Chromium)."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
from pathlib import Path

import pytest

from oracle import missing, module

ROOT = Path(__file__).resolve().parents[1]

# Render workers start only when the drawing is what the output waits for (outputs.pool._Balance);
# tests of the workers themselves have them start after the first batch and take over at once.
WORKERS_AT_ONCE = (
    "import inbetweener.outputs.pool as p; p._Balance.drawing_is_slower = lambda self, d, w: True; "
    "p._Balance.worth_it = lambda self, left: True; p._Starting.ready = lambda self: (self._thread.join(), True)[1]; "
)


@pytest.fixture
def workers_at_once():
    """Render workers that draw every batch after the first (see WORKERS_AT_ONCE)."""
    from inbetweener.outputs import pool

    mp = pytest.MonkeyPatch()
    mp.setattr(pool._Balance, "drawing_is_slower", lambda self, drawing, waiting: True)
    mp.setattr(pool._Balance, "worth_it", lambda self, left: True)
    mp.setattr(pool._Starting, "ready", lambda self: (self._thread.join(), True)[1])
    yield
    mp.undo()


def _blender_python() -> Path:
    return Path(os.environ.get("INBETWEENER_BLENDER_PYTHON", ROOT / ".venv-blender" / "bin" / "python"))


@pytest.fixture(scope="session")
def blender():
    """``blender(specs) -> results``: evaluate F-curve specs in Blender (see oracles/blender_fcurve.py)."""
    py = _blender_python()
    if not py.exists():
        missing(f"Blender oracle not installed ({py}); `make test` installs it")

    def run(specs):
        proc = subprocess.run(
            [str(py), str(ROOT / "tests" / "oracles" / "blender_fcurve.py")],
            input=json.dumps(specs),
            capture_output=True,
            text=True,
            timeout=300,
        )
        if proc.returncode != 0:
            raise RuntimeError(f"Blender oracle failed:\n{proc.stderr[-3000:]}")
        return json.loads(proc.stdout)

    return run


@pytest.fixture(scope="session")
def chromium_page():
    """A Playwright page in Debian's headless Chromium (never a downloaded browser)."""
    exe = shutil.which("chromium") or "/usr/bin/chromium"
    if not Path(exe).exists():
        missing("Debian's chromium is not installed; `make test` installs it")
    sync_api = module("playwright.sync_api")
    with sync_api.sync_playwright() as pw:
        browser = pw.chromium.launch(
            executable_path=exe,
            args=[
                "--headless",
                "--no-sandbox",
                "--disable-gpu",
                "--disable-quic",
                "--no-first-run",
                "--disable-background-networking",
                "--disable-component-update",
                "--disable-sync",
            ],
        )
        page = browser.new_page()
        page.set_content("<!doctype html><div id='box'></div>")
        yield page
        browser.close()
