"""The real peers the tests check against (Blender's bpy, Chromium, three.js, lottie-web, the glTF
validator): what to do when one cannot run.  On a developer's machine its tests skip, saying how to
install it; under ``CI=true`` they fail, so that a green CI run means every oracle ran."""

from __future__ import annotations

import functools
import os

import pytest


def missing(reason: str):
    """Stop this test: skip it, or under CI=true fail it (an oracle that cannot run is a broken run)."""
    if os.environ.get("CI") == "true":
        pytest.fail(f"{reason} (under CI=true an oracle that cannot run fails rather than skips)", pytrace=False)
    pytest.skip(reason)


def needs(available, reason: str):
    """A decorator: the test runs only where ``available()`` is true, else :func:`missing`."""

    def wrap(test):
        @functools.wraps(test)
        def run(*args, **kwargs):
            if not available():
                missing(reason)
            return test(*args, **kwargs)

        return run

    return wrap


def module(name: str):
    """``pytest.importorskip`` that fails under CI=true."""
    try:
        return __import__(name, fromlist=["_"])
    except ImportError:
        missing(f"the Python package {name!r} is not installed; `make test` installs it")
