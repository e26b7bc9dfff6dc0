import numpy as np
import pytest
from rejections import rejects

from helpers.equioscillation import vallee_poussin


def test_bounds_meet_for_the_known_best_approximations():
    # sqrt on [0, 1] by degree 1: p = x + 1/8, error 1/8 at 0, 1/4, 1 (closed form)
    b = vallee_poussin(lambda t: np.sqrt(t) - t - 0.125, [0, 0.25, 1], 0, 1, 1)
    assert b.lower == pytest.approx(0.125, abs=1e-15) and b.upper == pytest.approx(0.125, abs=1e-12)
    assert b.gap < 1e-10
    # x^3 on [-1, 1] by degree 2: error 2^-2 T_3 = x^3 - 3x/4, alternating at cos(k pi / 3)
    pts = np.cos(np.arange(4) * np.pi / 3)[::-1]
    b = vallee_poussin(lambda t: t**3 - 0.75 * t, pts, -1, 1, 2)
    assert b.lower == pytest.approx(0.25) and b.upper == pytest.approx(0.25)


def test_a_worse_candidate_gets_a_true_but_loose_bracket():
    # p = x on [0, 1] for sqrt: the error sqrt(x) - x is 0 at both ends, so shift by -0.05: e alternates -,+,-
    e = lambda t: np.sqrt(t) - t - 0.05
    b = vallee_poussin(e, [0, 0.25, 1], 0, 1, 1)
    assert b.lower == pytest.approx(0.05) and b.upper == pytest.approx(0.2)   # max at x = 1/4: 1/2 - 1/4 - 0.05
    assert b.lower <= 0.125 <= b.upper and b.gap == pytest.approx(0.75)       # the best error 1/8 is inside


@pytest.mark.parametrize("points, start", [
    ([0, 0.5, 2.0], "points: need increasing points of [0.0, 1.0]"),  # outside [a, b]: no bound on [a, b]
    ([0.04, 0.25, 1], "points: the error does not alternate"),         # no lower bound without alternation
])
def test_refuses_points_that_prove_nothing(points, start):
    rejects(lambda: vallee_poussin(lambda t: np.sqrt(t) - t - 0.125, points, 0, 1, 1), ValueError, start)


def test_route_conditions_for_the_assignment_and_its_variants():
    import sympy as sp

    from helpers.equioscillation import route_conditions

    x = sp.Symbol("x", real=True)
    sinh = route_conditions(sp.sinh(x), x, -2, 2, 2)
    assert sinh.odd and sinh.third_keeps_sign and sinh.applies and "applies: True" in str(sinh)
    assert not route_conditions(sp.sinh(x), x, -2, 2, 3).applies                 # degree 3: no collapse to beta x
    assert not route_conditions(sp.exp(x), x, -2, 2, 2).odd                       # exp - 1 is not odd
    assert not route_conditions(sp.sin(x), x, -2, 2, 2).third_keeps_sign          # -cos changes sign on [-2, 2]
    kink = route_conditions(sp.Abs(x), x, -1, 1, 2)                               # f''' = 2 delta'(x)
    assert not kink.third_keeps_sign and not kink.odd
    assert route_conditions(sp.sinh(x - 1) + 3, x, 0, 2, 1).applies               # odd about c = 1, not 0
