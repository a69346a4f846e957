"""The Hernquist (1990) sphere of reference.hernquist, checked against its own defining integrals
before it builds the set-4 halo, and the shrinking-sphere centre of spf.centres."""

import numpy as np
import pytest
from scipy.integrate import quad

from reference import hernquist
from spf.centres import shrinking_sphere

MASS, A, G = 2.5, 0.7, 1.3  # arbitrary units: nothing may depend on M = a = G = 1
# quad over smooth integrands at epsrel 1e-12; where quad states a larger error of its own (the
# DF's moments, whose integrand ends as (v_esc - v)^(5/2)), that error is the allowance
INTEGRAL_RELATIVE = 1e-9
# the closed form of eq. 10 just below the switch to its series loses ~1e-11 to cancellation
DISPERSION_RELATIVE = 1e-10
# 200,000 samples: a fraction of them in any range scatters by ~1/sqrt(2e5 p) < 0.5 %; 5 sigma
SAMPLE_FRACTION_TOLERANCE = 0.012
# the sampled speeds' mean square against 3 sigma^2 at one radius, 40,000 draws: v^2 scatters
# by ~0.7 of its mean, so 0.7/sqrt(4e4) = 0.35 % per draw set; 5 sigma
SPEED_MOMENT_TOLERANCE = 0.02


def test_density_integrates_to_the_enclosed_mass():
    for r in (0.01, 0.5, 3.0, 40.0):
        mass = quad(lambda x: 4 * np.pi * x * x * hernquist.density(x, MASS, A), 0.0, r,
                    epsrel=1e-12, limit=200)[0]
        assert mass / hernquist.enclosed_mass(r, MASS, A) - 1 == pytest.approx(
            0.0, abs=INTEGRAL_RELATIVE)


def test_potential_gives_the_enclosed_mass_force():
    """-dPhi/dr = G M(<r)/r^2 (eq. 5 from eq. 3), by central differences."""
    for r in (0.05, 1.0, 20.0):
        step = 1e-5 * r
        slope = (hernquist.potential(r + step, MASS, A, G)
                 - hernquist.potential(r - step, MASS, A, G)) / (2 * step)
        assert slope / (G * hernquist.enclosed_mass(r, MASS, A) / r ** 2) == pytest.approx(
            1.0, rel=1e-8)


@pytest.mark.parametrize("r", [0.003, 0.2, 1.0, 6.9, 7.1, 30.0, 1e3])
def test_dispersion_solves_the_isotropic_jeans_equation(r):
    """sigma_r^2 (eq. 10, or its series beyond 10 a) = (1/rho) int_r^inf rho G M/r'^2 dr'."""
    jeans = quad(lambda x: hernquist.density(x, MASS, A) * G * hernquist.enclosed_mass(
        x, MASS, A) / x ** 2, r, np.inf, epsrel=1e-13, epsabs=0.0, limit=500)[0]
    jeans /= hernquist.density(r, MASS, A)
    assert hernquist.radial_dispersion_squared(r, MASS, A, G) / jeans - 1 == pytest.approx(
        0.0, abs=DISPERSION_RELATIVE)


@pytest.mark.parametrize("r", [0.02, 0.7, 5.0])
def test_distribution_function_gives_density_and_dispersion(r):
    """rho = 4 pi int v^2 f dv and rho sigma^2 = (4 pi / 3) int v^4 f dv (eq. 17 against eqs. 2,
    10): a wrong coefficient in f breaks both."""
    phi = hernquist.potential(r, MASS, A, G)
    escape = np.sqrt(-2.0 * phi)

    def moment(k):
        """(value, relative error quad states) of 4 pi int v^k f dv."""
        value, error = quad(lambda v: v ** k * hernquist.distribution_function(
            phi + 0.5 * v * v, MASS, A, G), 0.0, escape, epsrel=1e-13, limit=400)
        return 4 * np.pi * value, error / value

    density, density_error = moment(2)
    assert density / hernquist.density(r, MASS, A) - 1 == pytest.approx(
        0.0, abs=max(INTEGRAL_RELATIVE, density_error))
    fourth, fourth_error = moment(4)
    dispersion = fourth / (3.0 * density)
    assert dispersion / hernquist.radial_dispersion_squared(r, MASS, A, G) - 1 == pytest.approx(
        0.0, abs=max(INTEGRAL_RELATIVE, density_error + fourth_error))


def test_sampled_radii_follow_the_truncated_mass_profile():
    rng = np.random.default_rng(1)
    r_max = 20.0
    r = hernquist.sample_radii(200_000, A, r_max, rng)
    assert r.max() < r_max
    for edge in (0.1, 0.7, 3.0):
        expected = hernquist.enclosed_mass(edge, MASS, A) / hernquist.enclosed_mass(r_max, MASS, A)
        assert np.mean(r < edge) == pytest.approx(expected, abs=SAMPLE_FRACTION_TOLERANCE)


def test_sampled_speeds_have_the_dispersion():
    """<v^2> of speeds drawn at one radius from f(E) equals 3 sigma_r^2 (isotropy), and no
    speed reaches the escape speed."""
    rng = np.random.default_rng(2)
    r = np.full(40_000, 0.9)
    v = hernquist.sample_speeds(r, MASS, A, G, rng)
    assert np.all(v < np.sqrt(-2 * hernquist.potential(0.9, MASS, A, G)))
    assert np.mean(v * v) / (3 * hernquist.radial_dispersion_squared(0.9, MASS, A, G)) \
        == pytest.approx(1.0, abs=SPEED_MOMENT_TOLERANCE)


def test_shrinking_sphere_finds_the_core_not_the_centre_of_mass():
    """A compact core of 60 particles at c and a tail of 40 far to one side: the centre of
    mass lies ~0.8 away, the shrinking sphere within the core's own scatter of c."""
    rng = np.random.default_rng(3)
    c = np.array([1.0, -2.0, 0.5])
    core = c + 0.01 * rng.standard_normal((60, 3))
    tail = c + np.array([2.0, 0.0, 0.0]) + 0.3 * rng.standard_normal((40, 3))
    position = np.vstack([core, tail])
    mass = np.ones(100)
    centre, radius, inside = shrinking_sphere(position, mass, minimum=30)
    assert np.linalg.norm(np.average(position, axis=0) - c) > 0.5
    assert np.linalg.norm(centre - c) < 0.01  # the core's rms radius: 0.017
    assert len(inside) >= 30 and np.all(inside < 60)
