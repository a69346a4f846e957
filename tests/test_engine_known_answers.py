"""Known-answer tests of the engine's formulas: each breaks when its formula is altered.

- the hydra smoothing-length update (Thacker et al. 2000 eqs 10-11) against hand values;
- Monaghan's viscosity Pi_ij (Monaghan 1992 eq. 4.2) for approaching and receding pairs;
- the pair kernel and gradient of all four symmetrisations at h_i != h_j (direct formulas);
- density, accelerations, du/dt and signal speeds of a few hundred particles with a 4x spread
  of h against the O(N^2) NumPy backend of tests/reference_sph.py, every symmetrisation,
  periodic and open;
- energy conservation of a short adiabatic run under every symmetrisation.
"""

import numpy as np
import pytest

import reference_sph as ref
from spf.density import (GRAD_H_DENOMINATOR_FLOOR, density_sum, grad_h_factors, hydra_update,
                         velocity_divergence_curl)
from spf.hydro import VISCOSITY_DENSITIES, balsara_factor, hydro_forces, monaghan_viscosity
from spf.integrator import run
from spf.kernels import KERNELS, kernel_id
from spf.neighbours import kernel_lengths, neighbour_list
from spf.particles import Box, Particles
from spf.physics import Conservation, Hydro
from spf.symmetrisation import (SYMMETRISATIONS, pair_dwdr, pair_length, pair_w,
                                symmetrisation_id)

# Hand values are exact binary fractions or one or two roundings away: double round-off only.
HAND_TOLERANCE = 1e-14
# The engine and the NumPy reference sum the same terms in different orders and evaluate the
# same polynomials in different forms: a few ulp per term, ~1e-15 relative over ~100 terms;
# forces are differences of such sums, so they are judged against the sum of |terms| scale.
REFERENCE_TOLERANCE = 1e-12
# KDK with a Courant step, 200 steps of a noisy box (issue 2's bound on the energy error).
ENERGY_TOLERANCE = 1e-3


def hand(value):
    """pytest.approx at HAND_TOLERANCE, relative only (an exact 0 must come out as 0)."""
    return pytest.approx(value, rel=HAND_TOLERANCE, abs=0.0)


# ---------------------------------------------------------------- hydra h update (Thacker+2000)
N_SPH = 52


@pytest.mark.parametrize("n_neigh, factor", [
    # s = (52/52)^(1/3) = 1: a = 0.2 (1 + 1^-3) = 0.4, h_new = h (1 - 0.4 + 0.4) = h
    (52.0, 1.0),
    # s = (52/416)^(1/3) = 1/2 < 1: a = 0.2 (1 + 1/4) = 0.25, h_new = h (1 - 0.25 + 0.125)
    (416.0, 0.875),
    # s = (52/6.5)^(1/3) = 2 > 1: a = 0.2 (1 + 1/8) = 0.225, h_new = h (1 - 0.225 + 0.45)
    (6.5, 1.225),
    # s = (52/1404)^(1/3) = 1/3: a = 0.2 (1 + 1/9) = 2/9, h_new = h (1 - 2/9 + 2/27) = 23/27 h
    (1404.0, 23.0 / 27.0),
    # s = (52/1.925925...)^(1/3) = 3: a = 0.2 (1 + 1/27) = 28/135, h_new = h (1 + 2 a) = 191/135 h
    (52.0 / 27.0, 191.0 / 135.0),
])
def test_hydra_update_hand_values(n_neigh, factor):
    h = np.array([0.1, 2.5])
    new = hydra_update(h, np.full(2, n_neigh), N_SPH, 0.0)
    np.testing.assert_allclose(new, factor * h, rtol=HAND_TOLERANCE, atol=0.0)


def test_hydra_update_floor_at_h_min():
    """h >= h_min after the update: 0.1 x 0.875 = 0.0875 is raised to 0.09; 0.2 x 0.875 stays."""
    h = np.array([0.1, 0.2, 0.1])
    new = hydra_update(h, np.array([416.0, 416.0, 52.0]), N_SPH, 0.09)
    np.testing.assert_allclose(new, [0.09, 0.175, 0.1], rtol=HAND_TOLERANCE, atol=0.0)


def test_hydra_update_is_per_particle():
    h = np.array([1.0, 1.0, 1.0])
    new = hydra_update(h, np.array([6.5, 52.0, 416.0]), N_SPH, 0.0)
    np.testing.assert_allclose(new, [1.225, 1.0, 0.875], rtol=HAND_TOLERANCE, atol=0.0)


# ---------------------------------------------------------------- Monaghan 1992 eq. 4.2
# One pair: h_ij = 0.5, r_ij = (0.3, 0.4, 0) (r = 0.5, r^2 = 0.25), c_i = 1, c_j = 3 (cbar = 2),
# rho_i = 1, rho_j = 3 (rhobar = 2), alpha = 1, beta = 2, eta^2 = 0.01.
# Approaching: v_ij = (-1, -0.5, 7) => v.r = -0.3 - 0.2 = -0.5,
#   mu = 0.5 (-0.5) / (0.25 + 0.01 x 0.25) = -0.25 / 0.2525 = -100/101,
#   Pi = (-1 x 2 x mu + 2 mu^2) / 2 = -mu + mu^2 = 100/101 + 10000/10201 = 20100/10201.
PAIR = dict(r2=0.25, h_ij=0.5, c_i=1.0, c_j=3.0, rho_i=1.0, rho_j=3.0, alpha=1.0, beta=2.0,
            eta2=0.01)
PI_APPROACHING = 20100.0 / 10201.0


def engine_pi(vdotr, f_i=1.0, f_j=1.0, viscosity_density="arithmetic", **changes):
    q = {**PAIR, **changes}
    return monaghan_viscosity(vdotr, q["r2"], q["h_ij"], q["c_i"], q["c_j"], q["rho_i"],
                              q["rho_j"], q["alpha"], q["beta"], q["eta2"], f_i, f_j,
                              VISCOSITY_DENSITIES[viscosity_density])


def test_viscosity_approaching_pair_hand_value():
    assert engine_pi(-0.5) == hand(PI_APPROACHING)


def test_viscosity_receding_pair_is_zero():
    assert engine_pi(+0.5) == 0.0
    assert engine_pi(0.0) == 0.0  # a pair moving sideways neither approaches nor recedes


def test_viscosity_alpha_and_beta_terms_separately():
    # alpha only: -cbar mu / rhobar = -2 (-100/101) / 2 = 100/101
    assert engine_pi(-0.5, beta=0.0) == hand(100.0 / 101.0)
    # beta only: 2 mu^2 / 2 = 10000/10201
    assert engine_pi(-0.5, alpha=0.0) == hand(10000.0 / 10201.0)


def test_viscosity_eta_softening():
    # eta^2 = 0: mu = -0.25 / 0.25 = -1, Pi = 1 + 1 = 2 (differs from 20100/10201 by 1.5 %)
    assert engine_pi(-0.5, eta2=0.0) == hand(2.0)
    # eta^2 = 1: mu = -0.25 / (0.25 + 0.25) = -1/2, Pi = 1/2 + 1/4 = 3/4
    assert engine_pi(-0.5, eta2=1.0) == hand(0.75)


def test_viscosity_balsara_mean_factor():
    # (f_i + f_j)/2 = (0.2 + 0.6)/2 = 0.4
    assert engine_pi(-0.5, 0.2, 0.6) == hand(0.4 * PI_APPROACHING)


def test_balsara_factor_hand_values():
    """f = |div| / (|div| + |curl| + 1e-4 c/h): |div| = 3, curl = 1, c/h = 1e4 => 3/5."""
    f = balsara_factor(np.array([-3.0, 2.0]), np.array([1.0, 0.0]), np.array([1e4, 1.0]),
                       np.array([1.0, 1e4]))
    np.testing.assert_allclose(f, [3.0 / 5.0, 2.0 / (2.0 + 1e-8)], rtol=HAND_TOLERANCE)


def test_two_particle_forces_hand_values():
    """Two particles through hydro_forces: x_ij = (0.3, 0.4, 0), h = 0.5 each (so h_ij = 0.5
    under every symmetrisation), q = 1, dW/dr = f'(1)/(pi h^4) = -0.75/(pi/16) = -12/pi.
    P/rho^2 = 1 (i) and 1/9 (j); m = (2, 5); v_ij = (-1, -0.5, 7); Pi = 20100/10201 as above.
    a_i = -m_j (1 + 1/9 + Pi) (dW/dr / r) x_ij, du_i/dt = m_j (1 + Pi/2) (dW/dr / r) v_ij.x_ij,
    v_sig = c_i + c_j - 3 v.r / r = 1 + 3 + 3 = 7 for both."""
    position = np.array([[0.3, 0.4, 0.0], [0.0, 0.0, 0.0]])
    velocity = np.array([[-1.0, -0.5, 7.0], [0.0, 0.0, 0.0]])
    mass = np.array([2.0, 5.0])
    h = np.array([0.5, 0.5])
    density = np.array([1.0, 3.0])
    pressure = np.array([1.0, 1.0])  # P_j / rho_j^2 = 1/9
    sound_speed = np.array([1.0, 3.0])
    g = (-12.0 / np.pi) / 0.5
    x_ij = np.array([0.3, 0.4, 0.0])
    expected_a_i = -5.0 * (1.0 + 1.0 / 9.0 + PI_APPROACHING) * g * x_ij
    expected_a_j = +2.0 * (1.0 + 1.0 / 9.0 + PI_APPROACHING) * g * x_ij
    expected_du_i = 5.0 * (1.0 + 0.5 * PI_APPROACHING) * g * (-0.5)
    expected_du_j = 2.0 * (1.0 / 9.0 + 0.5 * PI_APPROACHING) * g * (-0.5)
    for name in SYMMETRISATIONS:
        a, dudt, vsig = engine_forces(position, velocity, mass, h, density, pressure, sound_speed,
                                      name, "cubic_spline", Box(None, periodic=False))
        np.testing.assert_allclose(a[0], expected_a_i, rtol=HAND_TOLERANCE, atol=1e-15)
        np.testing.assert_allclose(a[1], expected_a_j, rtol=HAND_TOLERANCE, atol=1e-15)
        np.testing.assert_allclose(dudt, [expected_du_i, expected_du_j], rtol=HAND_TOLERANCE)
        np.testing.assert_allclose(vsig, [7.0, 7.0], rtol=HAND_TOLERANCE)


# ---------------------------------------------------------------- pair kernel, h_i != h_j
H_I, H_J = 0.3, 1.2
# Direct formulas of each mean (Tittley et al. 2001 sec. 2): 0.75, 0.48, 0.6
PAIR_LENGTHS = {"kernel": 0.75, "arithmetic": 0.75, "harmonic": 2 * 0.3 * 1.2 / 1.5,
                "geometric": 0.6}
RADII = np.array([0.05, 0.2, 0.29, 0.45, 0.59, 0.7, 0.9, 1.1, 1.3, 1.6, 2.3])


def m4(q):
    """M4 written out piecewise (docs/design.md), for these tests only."""
    if q < 1.0:
        return 1.0 - 1.5 * q * q + 0.75 * q * q * q, -3.0 * q + 2.25 * q * q
    if q < 2.0:
        return 0.25 * (2.0 - q) ** 3, -0.75 * (2.0 - q) ** 2
    return 0.0, 0.0


def direct_pair(r, symmetrisation):
    if symmetrisation == "kernel":
        fi, dfi = m4(r / H_I)
        fj, dfj = m4(r / H_J)
        return (0.5 * (fi / (np.pi * H_I ** 3) + fj / (np.pi * H_J ** 3)),
                0.5 * (dfi / (np.pi * H_I ** 4) + dfj / (np.pi * H_J ** 4)))
    hij = PAIR_LENGTHS[symmetrisation]
    f, df = m4(r / hij)
    return f / (np.pi * hij ** 3), df / (np.pi * hij ** 4)


@pytest.mark.parametrize("symmetrisation", list(SYMMETRISATIONS))
def test_pair_length_direct_formula(symmetrisation):
    sid = symmetrisation_id(symmetrisation)
    assert pair_length(H_I, H_J, sid) == hand(PAIR_LENGTHS[symmetrisation])
    assert pair_length(H_I, H_J, sid) == pair_length(H_J, H_I, sid)  # symmetric bit for bit


@pytest.mark.parametrize("symmetrisation", list(SYMMETRISATIONS))
def test_pair_kernel_and_gradient_direct_formulas(symmetrisation):
    sid = symmetrisation_id(symmetrisation)
    kid = kernel_id("cubic_spline")
    for r in RADII:
        w_expected, dw_expected = direct_pair(r, symmetrisation)
        for a, b in ((H_I, H_J), (H_J, H_I)):
            assert pair_w(r, a, b, sid, kid) == hand(w_expected)
            assert pair_dwdr(r, a, b, sid, kid) == hand(dw_expected)


@pytest.mark.parametrize("kernel", sorted(KERNELS))
@pytest.mark.parametrize("symmetrisation", list(SYMMETRISATIONS))
def test_pair_kernel_matches_reference_backend(symmetrisation, kernel):
    sid = symmetrisation_id(symmetrisation)
    kid = kernel_id(kernel)
    for r in RADII:
        assert pair_w(r, H_I, H_J, sid, kid) == hand(
            float(ref.pair_w(r, H_I, H_J, symmetrisation, kernel)))
        assert pair_dwdr(r, H_I, H_J, sid, kid) == hand(
            float(ref.pair_dwdr(r, H_I, H_J, symmetrisation, kernel)))


# ---------------------------------------------------------------- many particles vs O(N^2)
N_RANDOM = 300
H_SPREAD = (0.04, 0.16)  # 4x spread of h (the brief asks >= 3x)


def engine_density(position, mass, h, symmetrisation, kernel, box):
    offsets, index, _, _ = neighbour_list(position, 2.0 * h, box)
    rho = np.empty(len(mass))
    count = np.empty(len(mass))
    density_sum(position, mass, h, offsets, index, kernel_lengths(box),
                symmetrisation_id(symmetrisation), kernel_id(kernel), rho, count)
    return rho, count


def engine_forces(position, velocity, mass, h, density, pressure, sound_speed, symmetrisation,
                  kernel, box, balsara=None, alpha=1.0, beta=2.0, eta2=0.01):
    n = len(mass)
    offsets, index, _, _ = neighbour_list(position, 2.0 * h, box)
    acceleration = np.empty((n, 3))
    dudt = np.empty(n)
    vsig = np.empty(n)
    hydro_forces(position, velocity, mass, h, density, pressure, sound_speed, balsara, offsets,
                 index, kernel_lengths(box), symmetrisation_id(symmetrisation), kernel_id(kernel),
                 alpha, beta, eta2, acceleration, dudt, vsig, np.empty((0, 3)), False)
    return acceleration, dudt, vsig


def random_gas(periodic, seed=5):
    rng = np.random.default_rng(seed)
    position = rng.random((N_RANDOM, 3))
    if not periodic:
        position[:20] *= 0.1  # a knot, so that the open grid is not a uniform cube
    velocity = rng.standard_normal((N_RANDOM, 3))
    mass = rng.uniform(0.5, 1.5, N_RANDOM) / N_RANDOM
    h = rng.uniform(*H_SPREAD, N_RANDOM)
    u = rng.uniform(0.5, 2.0, N_RANDOM)
    box = Box((1.0, 1.0, 1.0)) if periodic else Box(None, periodic=False)
    return position, velocity, mass, h, u, box


def reference_lengths(box):
    return box.lengths if box.periodic else None


@pytest.mark.parametrize("periodic", [True, False])
@pytest.mark.parametrize("kernel", sorted(KERNELS))
@pytest.mark.parametrize("symmetrisation", list(SYMMETRISATIONS))
def test_density_matches_reference(symmetrisation, kernel, periodic):
    position, _, mass, h, _, box = random_gas(periodic)
    assert H_SPREAD[1] / H_SPREAD[0] >= 3.0
    rho, count = engine_density(position, mass, h, symmetrisation, kernel, box)
    rho_ref, count_ref = ref.density_reference(position, mass, h, symmetrisation, kernel,
                                               reference_lengths(box))
    np.testing.assert_allclose(rho, rho_ref, rtol=REFERENCE_TOLERANCE, atol=0.0)
    np.testing.assert_array_equal(count, count_ref)


def gas_state(periodic, symmetrisation, kernel):
    position, velocity, mass, h, u, box = random_gas(periodic)
    density, _ = ref.density_reference(position, mass, h, symmetrisation, kernel,
                                       reference_lengths(box))
    pressure = (2.0 / 3.0) * density * u
    sound_speed = np.sqrt(10.0 / 9.0 * u)
    return position, velocity, mass, h, density, pressure, sound_speed, box


def worst_ratio(error, scale):
    """The assertion message: the worst error / scale, and errors where the scale is 0."""
    inside = scale > 0.0
    return (f"worst error / sum of |terms| = {np.max(error[inside] / scale[inside]):.3g} "
            f"(tolerance {REFERENCE_TOLERANCE:g}); largest error where no terms: "
            f"{np.max(error[~inside], initial=0.0):.3g}")


def assert_forces_match(engine, reference):
    """Engine against reference, each particle's error judged against its sum of |terms| (the
    pressure terms around a particle nearly cancel, so a relative test of the sum would judge
    cancellation, not the formula)."""
    acceleration, dudt, vsig = engine
    acceleration_ref, dudt_ref, vsig_ref, (scale_a, scale_du) = reference
    error_a = np.max(np.abs(acceleration - acceleration_ref), axis=1)
    assert np.all(error_a <= REFERENCE_TOLERANCE * scale_a), worst_ratio(error_a, scale_a)
    error_du = np.abs(dudt - dudt_ref)
    assert np.all(error_du <= REFERENCE_TOLERANCE * scale_du), worst_ratio(error_du, scale_du)
    np.testing.assert_allclose(vsig, vsig_ref, rtol=REFERENCE_TOLERANCE, atol=0.0)
    # the test means something only if most particles feel forces
    assert np.count_nonzero(scale_a) > 0.9 * len(scale_a)
    assert np.count_nonzero(dudt_ref) > 0.9 * len(dudt_ref)


@pytest.mark.parametrize("periodic", [True, False])
@pytest.mark.parametrize("kernel", sorted(KERNELS))
@pytest.mark.parametrize("symmetrisation", list(SYMMETRISATIONS))
def test_forces_match_reference(symmetrisation, kernel, periodic):
    state = gas_state(periodic, symmetrisation, kernel)
    position, velocity, mass, h, density, pressure, sound_speed, box = state
    engine = engine_forces(position, velocity, mass, h, density, pressure, sound_speed,
                           symmetrisation, kernel, box)
    reference = ref.hydro_reference(position, velocity, mass, h, density, pressure, sound_speed,
                                    symmetrisation, kernel, lengths=reference_lengths(box))
    assert_forces_match(engine, reference)


@pytest.mark.parametrize("periodic", [True, False])
@pytest.mark.parametrize("symmetrisation", list(SYMMETRISATIONS))
def test_balsara_forces_match_reference(symmetrisation, periodic):
    """div v, |curl v| (Monaghan 1992 eq. 4.1 form) and the Balsara-limited forces."""
    kernel = "cubic_spline"
    state = gas_state(periodic, symmetrisation, kernel)
    position, velocity, mass, h, density, pressure, sound_speed, box = state
    offsets, index, _, _ = neighbour_list(position, 2.0 * h, box)
    divergence = np.empty(len(mass))
    curl = np.empty(len(mass))
    velocity_divergence_curl(position, velocity, mass, density, h, offsets, index,
                             kernel_lengths(box), symmetrisation_id(symmetrisation),
                             kernel_id(kernel), divergence, curl)
    div_ref, curl_ref, (div_scale, curl_scale) = ref.divergence_curl_reference(
        position, velocity, mass, density, h, symmetrisation, kernel, reference_lengths(box))
    assert np.all(np.abs(divergence - div_ref) <= REFERENCE_TOLERANCE * div_scale)
    assert np.all(np.abs(curl - curl_ref) <= REFERENCE_TOLERANCE * curl_scale)
    f = balsara_factor(div_ref, curl_ref, sound_speed, h)
    assert 0.05 < np.median(f) < 0.95  # the limiter acts on these random velocities
    engine = engine_forces(position, velocity, mass, h, density, pressure, sound_speed,
                           symmetrisation, kernel, box, balsara=f)
    reference = ref.hydro_reference(position, velocity, mass, h, density, pressure, sound_speed,
                                    symmetrisation, kernel, balsara=f,
                                    lengths=reference_lengths(box))
    assert_forces_match(engine, reference)


# ---------------------------------------------------------------- energy, every symmetrisation
def hot_medium_with_cold_knot(seed=7, n=1500, n_cold=150):
    """A random hot medium with a dense cold knot moving through it at about Mach 0.8: h in
    the knot is ~4x smaller than outside, so every pair across its edge has h_i != h_j."""
    rng = np.random.default_rng(seed)
    hot = rng.random((n - n_cold, 3))
    cold = 0.5 + 0.04 * rng.standard_normal((n_cold, 3))
    position = np.vstack([hot, cold]) % 1.0
    velocity = 0.05 * rng.standard_normal((n, 3))
    velocity[-n_cold:] += [0.8, 0.0, 0.0]
    u = np.concatenate([np.full(n - n_cold, 1.0), np.full(n_cold, 1e-2)])
    return Particles(position, velocity, np.full(n, 1.0 / n), u)


H_RATIO_MINIMUM = 3.0  # the set-up's point: a spread of h as in the drag runs (h_hot/h_clump 2.7)


@pytest.mark.parametrize("symmetrisation", list(SYMMETRISATIONS))
def test_energy_conserved_with_unequal_h(symmetrisation):
    """Kinetic + thermal energy of an adiabatic box is conserved by the hydro forces up to the
    KDK truncation error: for any pair-symmetric dW_ij, sum m_i v_i . a_i = -sum m_i du_i/dt
    (Monaghan 1992 sec. 3), whatever the symmetrisation and however h evolves."""
    particles = hot_medium_with_cold_knot()
    result = run(particles, Box((1.0, 1.0, 1.0)),
                 [Hydro(symmetrisation=symmetrisation), Conservation()], t_end=10.0,
                 n_steps=200, progress=False)
    c = result.records["conservation"]
    assert len(c["time"]) == 201
    h = result.particles.smoothing_length
    assert np.max(h) / np.min(h) >= H_RATIO_MINIMUM
    energy = c["kinetic"] + c["thermal"]
    assert np.max(np.abs(energy - energy[0])) / energy[0] < ENERGY_TOLERANCE


# ---------------------------------------------------------------- the grad-h equations
DH_TOLERANCE = 1e-6  # the centred difference's error, O(step^2 h^2 W''') ~ 1e-10 relative,
# is far below this; an analytic slip (a missing self term, 3 W for 2 W) is O(1)


@pytest.mark.parametrize("periodic", [True, False])
@pytest.mark.parametrize("kernel", sorted(KERNELS))
def test_density_h_derivative_matches_a_finite_difference(kernel, periodic):
    position, _, mass, h, _, box = random_gas(periodic)
    offsets, index, _, _ = neighbour_list(position, 2.0 * h, box)
    rho, count, rho_dh = (np.empty(len(mass)) for _ in range(3))
    density_sum(position, mass, h, offsets, index, kernel_lengths(box),
                symmetrisation_id("arithmetic"), kernel_id(kernel), rho, count,
                density_dh=rho_dh)
    expected = ref.density_dh_reference(position, mass, h, kernel, reference_lengths(box))
    np.testing.assert_allclose(rho_dh, expected, rtol=DH_TOLERANCE,
                               atol=DH_TOLERANCE * np.abs(expected).max())


def test_grad_h_factor_formula_and_floor():
    h = np.array([1.0, 1.0, 2.0])
    rho = np.array([1.0, 2.0, 1.0])
    rho_dh = np.array([0.0, -1.5, -1.5])  # 1 + h rho_dh / (3 rho) = 1, 0.75, 0 (floored)
    np.testing.assert_allclose(grad_h_factors(h, rho, rho_dh),
                               [1.0, 1.0 / 0.75, 1.0 / GRAD_H_DENOMINATOR_FLOOR])


@pytest.mark.parametrize("periodic", [True, False])
@pytest.mark.parametrize("kernel", sorted(KERNELS))
@pytest.mark.parametrize("symmetrisation", list(SYMMETRISATIONS))
def test_grad_h_forces_match_reference(symmetrisation, kernel, periodic):
    position, velocity, mass, h, density, pressure, sound_speed, box = gas_state(
        periodic, symmetrisation, kernel)
    factor = np.random.default_rng(3).uniform(0.7, 1.4, len(mass))  # any f_i: the loop's job
    offsets, index, _, _ = neighbour_list(position, 2.0 * h, box)
    n = len(mass)
    acceleration, dudt, vsig = np.empty((n, 3)), np.empty(n), np.empty(n)
    hydro_forces(position, velocity, mass, h, density, pressure, sound_speed, None, offsets,
                 index, kernel_lengths(box), symmetrisation_id(symmetrisation), kernel_id(kernel),
                 1.0, 2.0, 0.01, acceleration, dudt, vsig, np.empty((0, 3)), False,
                 grad_h_factor=factor)
    reference = ref.grad_h_hydro_reference(position, velocity, mass, h, density, pressure,
                                           sound_speed, factor, symmetrisation, kernel,
                                           lengths=reference_lengths(box))
    assert_forces_match((acceleration, dudt, vsig), reference)


@pytest.mark.parametrize("symmetrisation", ["arithmetic", "kernel"])
def test_energy_conserved_by_the_grad_h_equations(symmetrisation):
    particles = hot_medium_with_cold_knot()
    result = run(particles, Box((1.0, 1.0, 1.0)),
                 [Hydro(symmetrisation=symmetrisation, equations="grad_h"), Conservation()],
                 t_end=10.0, n_steps=200, progress=False)
    c = result.records["conservation"]
    energy = c["kinetic"] + c["thermal"]
    assert np.max(np.abs(energy - energy[0])) / energy[0] < ENERGY_TOLERANCE
    drift = np.abs(c["momentum"][-1] - c["momentum"][0]).max()
    scale = np.sum(result.particles.mass * np.linalg.norm(result.particles.velocity, axis=1))
    assert drift / scale < 1e-13  # the pair term is antisymmetric: round-off only
