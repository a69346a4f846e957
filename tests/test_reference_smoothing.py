"""reference.smoothing: exact solutions smoothed by the M4 kernel, tested on closed forms before
they judge anything (the Sod fronts and the Sedov floor rest on them)."""

import numpy as np
import pytest

from reference import smoothing

# The M4 kernel's second moment: int r^2 W d^3r = 4 h^2 int_0^2 q^4 f(q) dq = 0.9 h^2 (by hand:
# 0.0794643 + 0.1455357 = 0.225), so a slab's <x^2> = 0.3 h^2 and a sphere's <r^2> = 0.9 h^2.
SECOND_MOMENT = 0.9
QUADRATURE = 1e-5  # trapezoid over 4001 points of a piecewise cubic: ~(1/2000)^2 of the scale
HALF_PANEL = 4e-4  # a jump on a quadrature point: half a panel, 3.5e-4 of the jump


def test_the_projected_kernel_integrates_to_one():
    x = np.linspace(-2.0, 2.0, 400001)
    assert np.trapezoid(smoothing.projected_kernel(x, 1.0), x) == pytest.approx(1.0, abs=1e-9)


@pytest.mark.parametrize("h", [0.05, 0.1])
def test_a_smoothed_parabola_gains_the_kernels_second_moment(h):
    slab = smoothing.smoothed_slab(lambda x: x ** 2, [0.5, 2.0], h)
    assert slab == pytest.approx(np.array([0.25, 4.0]) + SECOND_MOMENT / 3 * h ** 2,
                                 abs=QUADRATURE * h ** 2 + 1e-12)
    sphere = smoothing.smoothed_sphere(lambda r: r ** 2, [0.0, 1.0], h)
    assert sphere == pytest.approx(np.array([0.0, 1.0]) + SECOND_MOMENT * h ** 2,
                                   abs=QUADRATURE * h ** 2 + 1e-9)


def test_constants_are_kept_and_a_step_is_halved_at_its_edge():
    assert smoothing.smoothed_slab(lambda x: np.ones_like(x), [0.0, 3.0], 0.1) \
        == pytest.approx(1.0, abs=1e-12)
    assert smoothing.smoothed_sphere(lambda r: np.ones_like(r), [0.0, 0.05, 1.0], 0.1) \
        == pytest.approx(1.0, abs=1e-6)
    step = smoothing.smoothed_slab(lambda x: (x < 0.0).astype(float), [-0.3, 0.0, 0.3], 0.1)
    assert step == pytest.approx([1.0, 0.5, 0.0], abs=HALF_PANEL)
