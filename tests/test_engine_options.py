"""Known answers for the engine's named choices (spf.physics.Hydro, issue 12 item 3):
neighbour_count, density_estimate, viscosity_density and tc92_group. Each is checked by hand
on two particles and against the O(N^2) reference (tests/reference_sph.py) on a few hundred
particles with unequal h; the defaults are today's choices.
"""

import numpy as np
import pytest

import reference_sph as ref
from spf.density import density_sum
from spf.hydro import VISCOSITY_DENSITIES, hydro_forces, monaghan_viscosity
from spf.integrator import run
from spf.kernels import kernel_id
from spf.neighbours import kernel_lengths, neighbour_list
from spf.particles import Box, Particles
from spf.physics import Conservation, Hydro
from spf.symmetrisation import SYMMETRISATIONS, symmetrisation_id
from test_engine_known_answers import (HAND_TOLERANCE, PI_APPROACHING, REFERENCE_TOLERANCE,
                                       assert_forces_match, hand, random_gas, reference_lengths)

OPEN = Box(None, periodic=False)
MOMENTUM_TOLERANCE = 1e-12  # pair forces stay antisymmetric: round-off only (as for defaults)


# ---------------------------------------------------------------- validation and recording
@pytest.mark.parametrize("field, value, valid", [
    ("neighbour_count", "all", "support, interacting"),
    ("density_estimate", "scatter", "symmetrised, gather"),
    ("viscosity_density", "max", "arithmetic, geometric, harmonic"),
])
def test_unknown_choice_names_the_valid_ones(field, value, valid):
    with pytest.raises(ValueError, match=f"{field} '{value}'; valid: {valid}"):
        Hydro(**{field: value})


def test_tc92_group_needs_the_tc92_kernel_and_a_tag():
    with pytest.raises(ValueError, match="needs kernel 'cubic_spline_tc92'"):
        Hydro(tc92_group=1)
    with pytest.raises(ValueError, match="-1 .* or a group tag >= 0, got -3"):
        Hydro(kernel="cubic_spline_tc92", tc92_group=-3)


def test_defaults_are_recorded_in_the_repr():
    text = repr(Hydro())
    for field in ("neighbour_count='support'", "density_estimate='symmetrised'",
                  "viscosity_density='arithmetic'", "tc92_group=-1"):
        assert field in text


# ---------------------------------------------------------------- viscosity_density
# The pair of test_engine_known_answers (rho_i = 1, rho_j = 3): numerator of Pi_ij
# -alpha cbar mu + beta mu^2 = 2 (100/101) + 2 (100/101)^2 = 40200/10201.
PI_NUMERATOR = 40200.0 / 10201.0


@pytest.mark.parametrize("mode, rhobar", [("arithmetic", 2.0), ("geometric", 3.0 ** 0.5),
                                          ("harmonic", 1.5)])
def test_viscosity_density_hand_values(mode, rhobar):
    from test_engine_known_answers import PAIR

    value = monaghan_viscosity(-0.5, PAIR["r2"], PAIR["h_ij"], PAIR["c_i"], PAIR["c_j"],
                               PAIR["rho_i"], PAIR["rho_j"], PAIR["alpha"], PAIR["beta"],
                               PAIR["eta2"], 1.0, 1.0, VISCOSITY_DENSITIES[mode])
    assert value == hand(PI_NUMERATOR / rhobar)
    if mode == "arithmetic":
        assert value == hand(PI_APPROACHING)


# ---------------------------------------------------------------- neighbour_count
# Two particles 1.0 apart, h_i = 0.3, h_j = 1.2: within 2 h_j, not within 2 h_i; the pair
# reaches of W_ij are 2 x (0.75, 0.75, 0.48, 0.6) for kernel, arithmetic, harmonic, geometric.
COUNT_INTERACTING = {"kernel": 2, "arithmetic": 2, "harmonic": 1, "geometric": 2}


def two_particles(r=1.0, h_i=0.3, h_j=1.2):
    position = np.array([[0.0, 0.0, 0.0], [r, 0.0, 0.0]])
    return position, np.array([2.0, 5.0]), np.array([h_i, h_j])


def engine_density(position, mass, h, symmetrisation, kernel, box, counting="support",
                   estimate="symmetrised"):
    offsets, index, _, _ = neighbour_list(position, 2.0 * h, box)
    rho = np.empty(len(mass))
    count = np.empty(len(mass))
    density_sum(position, mass, h, offsets, index, kernel_lengths(box),
                symmetrisation_id(symmetrisation), kernel_id(kernel), rho, count, counting,
                estimate)
    return rho, count


@pytest.mark.parametrize("symmetrisation", list(SYMMETRISATIONS))
def test_neighbour_count_hand_values(symmetrisation):
    position, mass, h = two_particles()
    _, support = engine_density(position, mass, h, symmetrisation, "cubic_spline", OPEN)
    np.testing.assert_array_equal(support, [1, 2])  # i itself; j and i within 2 h_j
    _, interacting = engine_density(position, mass, h, symmetrisation, "cubic_spline", OPEN,
                                    counting="interacting")
    np.testing.assert_array_equal(interacting, [COUNT_INTERACTING[symmetrisation]] * 2)


# ---------------------------------------------------------------- density_estimate
def test_gather_density_hand_values():
    """rho_i = m_i W(0, h_i) + m_j W(r, h_i): q = 1/1.2 for j (M4 inner piece), q > 2 for i."""
    position, mass, h = two_particles()
    rho, _ = engine_density(position, mass, h, "harmonic", "cubic_spline", OPEN,
                            estimate="gather")
    q = 1.0 / 1.2
    f = 1.0 - 1.5 * q * q + 0.75 * q ** 3
    assert rho[0] == hand(2.0 / (np.pi * 0.3 ** 3))
    assert rho[1] == hand((5.0 + 2.0 * f) / (np.pi * 1.2 ** 3))


# Every kernel under the default choices is tested in test_engine_known_answers; here one
# kernel per symmetrisation keeps the number of compiled loop variants (and the suite's time)
# down, with Wendland's once to cover a second kernel shape.
@pytest.mark.parametrize("periodic", [True, False])
@pytest.mark.parametrize("symmetrisation, kernel", [(name, "cubic_spline")
                                                    for name in SYMMETRISATIONS]
                         + [("harmonic", "wendland_c2")])
@pytest.mark.parametrize("counting, estimate", [("interacting", "symmetrised"),
                                                ("support", "gather"),
                                                ("interacting", "gather")])
def test_density_options_match_reference(symmetrisation, kernel, periodic, counting, estimate):
    position, _, mass, h, _, box = random_gas(periodic)
    rho, count = engine_density(position, mass, h, symmetrisation, kernel, box, counting,
                                estimate)
    rho_ref, count_ref = ref.density_reference(position, mass, h, symmetrisation, kernel,
                                               reference_lengths(box), counting, estimate)
    np.testing.assert_allclose(rho, rho_ref, rtol=REFERENCE_TOLERANCE, atol=0.0)
    np.testing.assert_array_equal(count, count_ref)


# ---------------------------------------------------------------- forces: rhobar and TC92 group
def engine_forces(position, velocity, mass, h, density, pressure, sound_speed, symmetrisation,
                  kernel, box, viscosity_density="arithmetic", group=None, tc92_group=-1):
    n = len(mass)
    offsets, index, _, _ = neighbour_list(position, 2.0 * h, box)
    acceleration = np.empty((n, 3))
    dudt = np.empty(n)
    vsig = np.empty(n)
    hydro_forces(position, velocity, mass, h, density, pressure, sound_speed, None, offsets,
                 index, kernel_lengths(box), symmetrisation_id(symmetrisation), kernel_id(kernel),
                 1.0, 2.0, 0.01, acceleration, dudt, vsig, np.empty((0, 3)), False,
                 viscosity_density, group, tc92_group)
    return acceleration, dudt, vsig


def test_tc92_group_hand_values():
    """Two particles 0.2 apart, h = 0.5 (q = 0.4 < 2/3), at rest, P/rho^2 = 1 each, m_j = 3:
    a_i = -m_j (2) dW/dr / r x_ij with dW/dr = -1/(pi h^4) (TC92 hold) inside the group and
    f'(0.4)/(pi h^4) = (-1.2 + 0.36)/(pi h^4) elsewhere."""
    position = np.array([[0.2, 0.0, 0.0], [0.0, 0.0, 0.0]])
    mass = np.array([3.0, 3.0])
    h = np.array([0.5, 0.5])
    ones = np.ones(2)
    held = -3.0 * 2.0 * (-1.0 / (np.pi * 0.5 ** 4)) / 0.2 * 0.2
    plain = -3.0 * 2.0 * (-0.84 / (np.pi * 0.5 ** 4)) / 0.2 * 0.2
    for tags, tc92_group, expected in (([4, 4], 4, held), ([4, 0], 4, plain), ([0, 0], 4, plain),
                                       ([0, 0], -1, held)):
        a, _, _ = engine_forces(position, np.zeros((2, 3)), mass, h, ones, ones, ones, "arithmetic",
                                "cubic_spline_tc92", OPEN, group=np.array(tags, np.int32),
                                tc92_group=tc92_group)
        assert a[0, 0] == hand(expected) and a[1, 0] == hand(-expected)


@pytest.mark.parametrize("periodic", [True, False])
@pytest.mark.parametrize("symmetrisation", list(SYMMETRISATIONS))
@pytest.mark.parametrize("viscosity_density, tc92_group", [("geometric", -1), ("harmonic", -1),
                                                           ("arithmetic", 1), ("harmonic", 0)])
def test_force_options_match_reference(symmetrisation, periodic, viscosity_density, tc92_group):
    kernel = "cubic_spline_tc92"
    position, velocity, mass, h, u, box = random_gas(periodic)
    group = (np.arange(len(mass)) % 3 == 0).astype(np.int32)  # a third in group 1
    density, _ = ref.density_reference(position, mass, h, symmetrisation, kernel,
                                       reference_lengths(box))
    pressure = (2.0 / 3.0) * density * u
    sound_speed = np.sqrt(10.0 / 9.0 * u)
    engine = engine_forces(position, velocity, mass, h, density, pressure, sound_speed,
                           symmetrisation, kernel, box, viscosity_density, group, tc92_group)
    pairs = None
    if tc92_group >= 0:
        member = group == tc92_group
        pairs = member[:, None] & member[None, :]
    reference = ref.hydro_reference(position, velocity, mass, h, density, pressure, sound_speed,
                                    symmetrisation, kernel, lengths=reference_lengths(box),
                                    viscosity_density=viscosity_density, tc92_pairs=pairs)
    assert_forces_match(engine, reference)
    # and the choice matters here: the default reference differs beyond round-off
    default = ref.hydro_reference(position, velocity, mass, h, density, pressure, sound_speed,
                                  symmetrisation, kernel, lengths=reference_lengths(box))
    assert np.max(np.abs(default[0] - engine[0])) > 1e3 * HAND_TOLERANCE * np.max(default[3][0])


def test_options_keep_momentum_exact():
    """Pairs in and out of the TC92 group, geometric rhobar, gather density, interacting
    count: every pair force stays antisymmetric, so momentum is conserved to round-off."""
    rng = np.random.default_rng(4)
    n = 800
    position = rng.random((n, 3))
    position[:100] = (0.5 + 0.03 * rng.standard_normal((100, 3))) % 1.0
    velocity = 0.1 * rng.standard_normal((n, 3))
    velocity[:100] += [0.5, 0.0, 0.0]
    group = (np.arange(n) < 100).astype(np.int32)
    particles = Particles(position, velocity, np.full(n, 1.0 / n),
                          np.where(group == 1, 0.05, 1.0), group=group)
    spec = Hydro(kernel="cubic_spline_tc92", tc92_group=1, viscosity_density="geometric",
                 density_estimate="gather", neighbour_count="interacting", h_min=0.005)
    result = run(particles, Box((1.0, 1.0, 1.0)), [spec, Conservation()], t_end=10.0,
                 n_steps=40, progress=False)
    momentum = result.records["conservation"]["momentum"]
    scale = np.sum(particles.mass[:, None] * np.abs(particles.velocity))
    assert np.abs(momentum - momentum[0]).max() / scale < MOMENTUM_TOLERANCE
