"""The paper's printed numbers and the reproduction of its Table 2 slip."""
import math

import pytest

from rollover import critical_sliding_velocity
from rollover.paper import TABLE1, TABLE2_KMH, table2_slip_value

T, HG, G = TABLE1["track"], TABLE1["cg_height"], TABLE1["g"]


def test_slip_reproduces_every_printed_digit():
    assert round(float(table2_slip_value(8.0, T, HG, G)), 4) == TABLE2_KMH["CVS1"]
    assert round(float(table2_slip_value(8.43, T, HG, G)), 4) == TABLE2_KMH["CVS2"]


def test_slip_by_hand():
    x2 = (T / (2 * HG)) ** 2
    assert float(table2_slip_value(8.0, T, HG, G)) == pytest.approx(8 / 3 * G * HG * (x2 + 1) ** 1.5 - 1, rel=1e-14)


def test_printed_values_are_not_what_the_equations_give():
    cvs1 = critical_sliding_velocity(T, HG, k1=1 / 3, g=G) * 3.6
    cvs2 = critical_sliding_velocity(T, HG, k1=0.404, g=G) * 3.6
    assert TABLE2_KMH["CVS1"] / cvs1 == pytest.approx(4.49, abs=0.01)
    assert TABLE2_KMH["CVS2"] / cvs2 == pytest.approx(4.61, abs=0.01)


def test_constant_843_is_not_2_times_1404():
    """Eq (31): 2 g (1 + 0.404) = 8.424 g / 3, not 8.43 g / 3; the printed 73.8491 needs 8.43."""
    assert 2 * 1.404 * 3 == pytest.approx(8.424)
    assert round(float(table2_slip_value(8.424, T, HG, G)), 4) != TABLE2_KMH["CVS2"]
    cvs2_843 = math.sqrt(8.43 / 3 * G * HG * ((T / (2 * HG)) ** 2 + 1) * (math.sqrt((T / (2 * HG)) ** 2 + 1) - 1))
    assert cvs2_843 / critical_sliding_velocity(T, HG, k1=0.404, g=G) - 1 == pytest.approx(3.56e-4, rel=0.01)
