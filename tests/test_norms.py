"""helpers.norms against closed forms, dense sampling and a trapezoid sum."""

import math

import numpy as np
import pytest
from numpy.polynomial import Chebyshev
from builders import dense_l2
from rejections import each_rejection, rejects

from helpers.norms import l2_norm, local_extrema, sup_norm


# -------------------------------------------------------------------------------------------------- norms
def test_sup_norm_values():
    assert sup_norm(np.sin, 0, 10) == pytest.approx(1, abs=1e-13)
    assert sup_norm(lambda x: x * (1 - x), 0, 1) == pytest.approx(0.25, abs=1e-14)
    assert sup_norm(lambda x: x - 1 / 3, 0, 1) == pytest.approx(2 / 3, abs=1e-15)  # at an endpoint
    assert sup_norm(lambda x: 1 - np.abs(x - 0.3141592), 0, 1) == pytest.approx(1, abs=1e-13)  # a kink
    peak = lambda x: np.exp(-((x - 0.123456) / 1e-3) ** 2)
    assert sup_norm(peak, -5, 5) == pytest.approx(1, abs=1e-12)


def test_sup_norm_beats_sampling():
    g = lambda x: np.abs(x - 0.1234567)
    h = lambda x: 1 - g(x)
    sampled = np.max(np.abs(h(np.linspace(0, 1, 1001))))
    assert sampled < 1 - 1e-5
    assert sup_norm(h, 0, 1) == pytest.approx(1, abs=1e-13)


def test_l2_norm_values():
    assert l2_norm(np.sin, 0, np.pi) == pytest.approx(math.sqrt(math.pi / 2), rel=1e-13)
    assert l2_norm(np.abs, -1, 1) == pytest.approx(math.sqrt(2 / 3), rel=1e-13)
    assert l2_norm(lambda x: 2.0, 0, 4) == pytest.approx(4, rel=1e-14)  # scalar results are broadcast
    assert l2_norm(lambda x: 0 * x, 0, 1) == 0


# ----------------------------------------------------------------------------------------------- bad input
#: The refusals of evaluate, which every entry point of norms, approx and equioscillation calls (the checks
#: themselves are tested in test_checks).
REJECTED = {
    "g not vectorised": (lambda: l2_norm(lambda x: math.sin(x), 0, 1), ValueError, "g: must accept a numpy array"),
    "g NaN": (lambda: sup_norm(lambda x: np.where(x > 0.5, np.nan, x), 0, 1), ValueError, "g: returned a non-finite"),
}


@each_rejection(REJECTED)
def test_rejects_bad_input(call, error, start):
    rejects(call, error, start)


def test_l2_norm_sees_a_narrow_peak():
    # issue 21: returned 0.0; the closed form of integral exp(-2 w (x - c)^2) over the line is sqrt(pi / (2 w))
    for w in (1e5, 1e6):
        value = l2_norm(lambda x, w=w: np.exp(-w * (x - 0.123) ** 2), -1, 1)
        assert value == pytest.approx((np.pi / (2 * w)) ** 0.25, rel=1e-9)


def test_local_extrema_of_sine_are_the_crests_and_the_ends():
    x, y = local_extrema(np.sin, np.linspace(0, 10, 101))
    crests = np.pi / 2 + np.pi * np.arange(3)  # pi/2, 3 pi/2, 5 pi/2 in [0, 10]; the end 10 is one too (the end 0,
    assert np.allclose(x, np.r_[crests, 10], atol=1e-7)  # a zero of sin, is not)
    assert np.allclose(y, np.sin(x)) and np.allclose(np.abs(y[1:-1]), 1, atol=1e-14)


def test_l2_norm_accepts_a_tiny_round_off_limited_integrand():
    # e = exp - (its degree-14 interpolant) is ~1e-15, at the round-off of exp: quad's relative error estimate is
    # large, but the absolute one is at the floor the noise allows
    p = Chebyshev.interpolate(np.exp, 14, domain=[0, 1])
    e = lambda x: np.exp(x) - p(x)
    value = l2_norm(e, 0, 1, noise=4 * 16 * np.finfo(float).eps * np.e)
    assert value == pytest.approx(dense_l2(np.exp, p, 0, 1), rel=0.2)
