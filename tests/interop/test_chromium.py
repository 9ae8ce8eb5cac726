"""Chromium's Web Animations as the oracle for CSS easing: getComputedTiming().progress."""

from __future__ import annotations

import numpy as np
import pytest

from inbetweener.easing import easing

pytestmark = [pytest.mark.chromium, pytest.mark.slow]

SPECS = [
    "linear",
    "ease",
    "ease-in",
    "ease-out",
    "ease-in-out",
    "cubic-bezier(0.25, 0.1, 0.25, 1)",
    "cubic-bezier(0.68, -0.55, 0.265, 1.55)",
    "cubic-bezier(0, 1.5, 1, -0.5)",
    "cubic-bezier(1, 0, 0, 1)",
    "cubic-bezier(0.1, 0.7, 1, 0.1)",
    "cubic-bezier(0, 0, 0, 0)",
    "steps(4)",
    "steps(4, jump-start)",
    "steps(4, jump-end)",
    "steps(5, jump-none)",
    "steps(3, jump-both)",
    "steps(2, start)",
    "steps(2, end)",
    "step-start",
    "step-end",
    "linear(0, 0.25, 1)",
    "linear(0, 0.25 75%, 1)",
    "linear(0, 0.5 25% 75%, 1)",
    "linear(0, 1.2 40%, 0.9 60%, 1)",
    "linear(0 0%, 0.3 50%, 0.2 40%, 1 100%)",
    "linear(-0.5, 1.5)",
]

JS = """([spec, xs]) => {
  const el = document.getElementById('box');
  const anim = el.animate([{opacity: 0}, {opacity: 1}], {duration: 1000000, easing: spec, fill: 'both'});
  anim.pause();
  const out = xs.map(x => { anim.currentTime = x * 1000000; return anim.effect.getComputedTiming().progress; });
  anim.cancel();
  return out;
}"""


@pytest.mark.parametrize("spec", SPECS)
def test_css_easing_matches_chromium(chromium_page, spec):
    # avoid exact step boundaries, where a time rounded to the microsecond may land on either side
    x = (np.arange(1, 998) / 998.0).tolist()
    theirs = np.array(chromium_page.evaluate(JS, [spec, x]))
    ours = easing(spec)(np.array(x))
    np.testing.assert_allclose(ours, theirs, atol=1e-5, err_msg=spec)
