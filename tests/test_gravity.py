"""Gravity solvers against REBOUND, Ewald summation, and closed forms; the Ewald reference itself.

Particle counts keep every test well under 20 s on one numba thread (conftest.py).
"""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import quad

import reference.ewald as ewald
# The REBOUND, net-force and tree tolerances are the gravity_forces scene's (reasons there).
from comparisons.scenes.gravity_forces import (NET_FORCE_TOLERANCE, REBOUND_RELATIVE_TOLERANCE,
                                        TREE_MEDIAN_TOLERANCE, TREE_P99_TOLERANCE)
from reference.ewald import CUBIC_SELF_POTENTIAL, ewald_accelerations
from reference.rebound_adapter import (rebound_accelerations, rebound_leapfrog_positions,
                                       softened_total_energy)
from spf.gravity import GRAVITY_METHODS, SOFTENING_KERNELS, accelerations
from spf.gravity.softening import KERNEL_SPLINE, softened_shapes
from spf.gravity.tree import build_octree

# theta -> 0 opens every node, leaving the direct sum in a different order.
TREE_EXACT_TOLERANCE = 1e-12
# The brief's accuracy target for the periodic solver at its default settings.
PERIODIC_RMS_TOLERANCE = 1e-3
PERIODIC_P99_TOLERANCE = 1e-2
# Potential error relative to the rms potential; the mesh error at r ~ r_s is ~1e-4 (measured).
PERIODIC_POTENTIAL_TOLERANCE = 1e-3
# A lone particle feels no mesh self-force: symmetric TSC + spectral gradient cancel it exactly.
PERIODIC_SELF_FORCE_TOLERANCE = 1e-12
# Ewald sums are converged to rounding (alpha L = 4, 27 images, |h|^2 <= 70: terms < 1e-16).
EWALD_ROUNDING_TOLERANCE = 1e-12
# At r = 0.01 L the first lattice term beyond the linear one is ~(r/L)^5 of Newton: 1e-10.
EWALD_SMALL_SEPARATION_TOLERANCE = 1e-8
# Softening shapes are polynomials evaluated in double precision.
SHAPE_ROUNDING_TOLERANCE = 1e-13
# quad integration of the M4 kernel mass is converged to ~1e-12 of the value.
SPLINE_INTEGRAL_TOLERANCE = 1e-10
# Energy identity E = T + sum m phi / 2 holds to rounding of N^2 pair sums.
ENERGY_TOLERANCE = 1e-12
# Node moments are sums of N terms: rounding only.
MOMENT_ROUNDING_TOLERANCE = 1e-12
# alpha L = 3.3 leaves erfc(3.3 x 1.5) ~ 1e-11 in the omitted images; 1e-8 leaves headroom.
EWALD_SPLIT_TOLERANCE = 1e-8
# Wrapping moves positions by whole boxes, changing the last bits of coordinates only.
TRANSLATION_TOLERANCE = 1e-9
# Leapfrog is second order: the radius of a circular orbit wobbles by ~(2 pi dt/P)^2 ~ 1e-5.
LEAPFROG_RADIUS_TOLERANCE = 1e-4
# After one period the phase error ~ (dt/P)^2 x 2 pi x radius ~ 1e-6 of the orbit, 1e-3 is loose.
LEAPFROG_PERIOD_TOLERANCE = 1e-3

BOX = 1.0


# ----------------------------------------------------------------------------- particle sets
def plummer_sphere(n, seed, scale=1.0):
    """Plummer (1911) sphere positions: M(<r)/M = r^3/(r^2+a^2)^(3/2), outer 1% mass cut."""
    rng = np.random.default_rng(seed)
    u = rng.uniform(0.0, 0.99, n)
    r = scale / np.sqrt(u ** (-2.0 / 3.0) - 1.0)
    return _on_spheres(r, rng)


def hernquist_sphere(n, seed, scale=1.0):
    """Hernquist (1990) sphere positions: M(<r)/M = r^2/(r+a)^2, outer 1% mass cut."""
    rng = np.random.default_rng(seed)
    root_u = np.sqrt(rng.uniform(0.0, 0.99, n))
    r = scale * root_u / (1.0 - root_u)
    return _on_spheres(r, rng)


def _on_spheres(r, rng):
    direction = rng.normal(size=(r.size, 3))
    direction /= np.linalg.norm(direction, axis=1)[:, None]
    return np.ascontiguousarray(r[:, None] * direction)


def uniform_box(n, seed):
    return np.random.default_rng(seed).uniform(0.0, BOX, (n, 3))


def clustered_box(n, seed):
    """Half uniform, half in five Plummer clumps of scale 0.02 L: pair forces span 1e5."""
    rng = np.random.default_rng(seed)
    n_clumps = 5
    per_clump = (n // 2) // n_clumps
    parts = [rng.uniform(0.0, BOX, (n - n_clumps * per_clump, 3))]
    for centre in rng.uniform(0.0, BOX, (n_clumps, 3)):
        parts.append(centre + plummer_sphere(per_clump, int(rng.integers(1 << 30)), scale=0.02))
    return np.mod(np.concatenate(parts), BOX)


def relative_errors(acc, acc_ref):
    return np.linalg.norm(acc - acc_ref, axis=1) / np.linalg.norm(acc_ref, axis=1)


# ----------------------------------------------------------------------------- softening
def m4_enclosed_mass(u):
    """Mass fraction of the M4 kernel of support 1 inside u, by quadrature (independent of spf)."""
    def density(s):
        w = 1.0 - 6.0 * s * s + 6.0 * s ** 3 if s < 0.5 else 2.0 * (1.0 - s) ** 3
        return 4.0 * math.pi * s * s * 8.0 / math.pi * w
    if u >= 1.0:
        return 1.0
    if u <= 0.5:
        return quad(density, 0.0, u, epsabs=0, epsrel=1e-13)[0]
    return (quad(density, 0.0, 0.5, epsabs=0, epsrel=1e-13)[0]
            + quad(density, 0.5, u, epsabs=0, epsrel=1e-13)[0])


def m4_shapes(r, support):
    """(F, P) of the M4-smeared point mass from its enclosed mass: F = M(r)/r^3, P = int F s ds."""
    force = np.array([m4_enclosed_mass(x / support) / x ** 3 for x in r])
    potential = np.array([
        1.0 / x if x >= support else
        1.0 / support + quad(lambda s: m4_enclosed_mass(s / support) / s ** 2, x, support,
                             epsabs=0, epsrel=1e-12, points=[0.5 * support])[0]
        for x in r])
    return force, potential


def test_plummer_shapes_are_rebound_law():
    r = np.linspace(0.0, 3.0, 31)
    force, potential = softened_shapes(r, 0, 0.3)
    np.testing.assert_allclose(force, (r ** 2 + 0.09) ** -1.5, rtol=SHAPE_ROUNDING_TOLERANCE)
    np.testing.assert_allclose(potential, (r ** 2 + 0.09) ** -0.5, rtol=SHAPE_ROUNDING_TOLERANCE)


@pytest.mark.parametrize("convention, factor", [("gadget", 2.8), ("two_eps", 2.0)])
def test_spline_is_newtonian_beyond_support(convention, factor):
    eps = 0.05
    support = factor * eps
    r = np.array([support, 1.0001 * support, 2 * support, 10 * support])
    pos = np.array([[0.0, 0.0, 0.0], [r[0], 0.0, 0.0]])
    acc, pot = accelerations(pos, np.ones(2), eps, softening_kernel="spline",
                             spline_convention=convention, return_potential=True)
    assert acc[1, 0] == pytest.approx(-1.0 / r[0] ** 2, rel=SHAPE_ROUNDING_TOLERANCE)
    assert pot[1] == pytest.approx(-1.0 / r[0], rel=SHAPE_ROUNDING_TOLERANCE)
    force, potential = softened_shapes(r, KERNEL_SPLINE, support)
    np.testing.assert_allclose(force, r ** -3.0, rtol=SHAPE_ROUNDING_TOLERANCE)
    np.testing.assert_allclose(potential, 1.0 / r, rtol=SHAPE_ROUNDING_TOLERANCE)


def test_spline_is_finite_at_origin_and_plummer_equivalent():
    eps = 0.1
    support = 2.8 * eps
    force, potential = softened_shapes(np.array([0.0]), KERNEL_SPLINE, support)
    assert force[0] == pytest.approx(32.0 / (3.0 * support ** 3), rel=SHAPE_ROUNDING_TOLERANCE)
    # GADGET's h = 2.8 eps makes the central potential the Plummer value -G m/eps
    assert potential[0] == pytest.approx(1.0 / eps, rel=SHAPE_ROUNDING_TOLERANCE)
    acc = accelerations(np.zeros((2, 3)), np.ones(2), eps, softening_kernel="spline")
    assert np.all(acc == 0.0)


def test_spline_shapes_are_the_smeared_point_mass():
    support = 1.3
    r = support * np.array([0.01, 0.2, 0.4999, 0.5, 0.5001, 0.7, 0.95, 0.9999])
    force, potential = softened_shapes(r, KERNEL_SPLINE, support)
    force_ref, potential_ref = m4_shapes(r, support)
    np.testing.assert_allclose(force, force_ref, rtol=SPLINE_INTEGRAL_TOLERANCE)
    np.testing.assert_allclose(potential, potential_ref, rtol=SPLINE_INTEGRAL_TOLERANCE)


def test_unknown_softening_kernel_lists_valid_ones():
    with pytest.raises(ValueError, match="plummer.*spline"):
        accelerations(np.zeros((1, 3)), np.ones(1), 0.1, softening_kernel="gaussian")
    with pytest.raises(ValueError, match="spline_convention"):
        accelerations(np.zeros((1, 3)), np.ones(1), 0.1, softening_kernel="spline",
                      spline_convention="hydra")
    assert set(SOFTENING_KERNELS) == {"plummer", "spline"}


# ----------------------------------------------------------------------------- direct vs REBOUND
@pytest.mark.parametrize("sampler", [plummer_sphere, hernquist_sphere])
def test_direct_matches_rebound_basic(sampler):
    pos = sampler(1000, seed=11)
    mass = np.random.default_rng(12).uniform(0.5, 1.5, 1000) / 1000
    eps = 0.02
    acc = accelerations(pos, mass, eps, method="direct", G=2.5)
    acc_ref = rebound_accelerations(pos, mass, eps, G=2.5)
    assert relative_errors(acc, acc_ref).max() <= REBOUND_RELATIVE_TOLERANCE


def test_direct_net_force_vanishes():
    pos = hernquist_sphere(1000, seed=3)
    mass = np.random.default_rng(4).uniform(0.5, 1.5, 1000) / 1000
    acc = accelerations(pos, mass, 0.01)
    net = np.linalg.norm((mass[:, None] * acc).sum(axis=0))
    typical = np.sum(mass * np.linalg.norm(acc, axis=1))
    assert net <= NET_FORCE_TOLERANCE * typical


def test_direct_potential_gives_softened_energy():
    pos = plummer_sphere(500, seed=5)
    vel = np.random.default_rng(6).normal(scale=0.3, size=(500, 3))
    mass = np.full(500, 1.0 / 500)
    _, pot = accelerations(pos, mass, 0.03, return_potential=True)
    energy = 0.5 * np.sum(mass * (vel ** 2).sum(axis=1)) + 0.5 * np.sum(mass * pot)
    assert energy == pytest.approx(softened_total_energy(pos, vel, mass, 0.03), rel=ENERGY_TOLERANCE)


# ----------------------------------------------------------------------------- tree vs direct
@pytest.fixture(scope="module")
def sphere_10k():
    pos = plummer_sphere(10_000, seed=21)
    mass = np.full(10_000, 1.0 / 10_000)
    return pos, mass


@pytest.mark.parametrize("kernel", ["plummer", "spline"])
def test_tree_accuracy_at_default_theta(sphere_10k, kernel):
    pos, mass = sphere_10k
    eps = 0.01
    acc_tree = accelerations(pos, mass, eps, method="tree", softening_kernel=kernel)
    acc_direct = accelerations(pos, mass, eps, method="direct", softening_kernel=kernel)
    err = relative_errors(acc_tree, acc_direct)
    assert np.median(err) <= TREE_MEDIAN_TOLERANCE
    assert np.percentile(err, 99) <= TREE_P99_TOLERANCE


def test_tree_error_falls_with_theta(sphere_10k):
    pos, mass = sphere_10k
    pos, mass = pos[:3000], mass[:3000]
    acc_direct = accelerations(pos, mass, 0.01)
    medians = [np.median(relative_errors(accelerations(pos, mass, 0.01, method="tree", theta=t),
                                         acc_direct)) for t in (0.8, 0.5, 0.3)]
    assert medians[0] > medians[1] > medians[2]


def test_tree_with_tiny_theta_is_the_direct_sum():
    pos = hernquist_sphere(800, seed=8)
    mass = np.random.default_rng(9).uniform(0.5, 1.5, 800)
    acc, pot = accelerations(pos, mass, 0.02, method="tree", theta=1e-6, return_potential=True)
    acc_d, pot_d = accelerations(pos, mass, 0.02, return_potential=True)
    assert relative_errors(acc, acc_d).max() <= TREE_EXACT_TOLERANCE
    np.testing.assert_allclose(pot, pot_d, rtol=TREE_EXACT_TOLERANCE)


def test_tree_root_holds_total_mass_and_centre():
    pos = plummer_sphere(2000, seed=10)
    mass = np.random.default_rng(10).uniform(0.5, 1.5, 2000)
    tree = build_octree(pos, mass)
    assert tree.node_mass[0] == pytest.approx(mass.sum(), rel=MOMENT_ROUNDING_TOLERANCE)
    np.testing.assert_allclose(tree.com[0], (mass[:, None] * pos).sum(0) / mass.sum(),
                               atol=MOMENT_ROUNDING_TOLERANCE)
    leaves = np.flatnonzero(tree.is_leaf)
    assert (tree.end[leaves] - tree.start[leaves]).sum() == 2000  # leaves partition the particles


# ----------------------------------------------------------------------------- Ewald reference
def test_ewald_single_particle_feels_no_force():
    acc, pot = ewald_accelerations(np.array([[0.3, 0.2, 0.7]]), np.array([2.0]), BOX,
                                   return_potential=True)
    assert np.abs(acc).max() <= EWALD_ROUNDING_TOLERANCE
    # its own images and the background: Madelung constant of the cubic lattice
    assert pot[0] == pytest.approx(2.0 ** 2 * CUBIC_SELF_POTENTIAL / 2.0, rel=EWALD_ROUNDING_TOLERANCE)


@pytest.mark.parametrize("separation", [0.001, 0.003, 0.01])
def test_ewald_small_separation_is_newton_plus_background(separation):
    """a = -G m r/r^3 + (4 pi/3) G (m/L^3) r: the background sphere's push; images cancel to O(r^3)."""
    direction = np.array([1.0, 2.0, -0.5]) / math.sqrt(5.25)
    pos = np.array([[0.4, 0.5, 0.6], [0.4, 0.5, 0.6] + separation * direction])
    acc = ewald_accelerations(pos, np.array([1.0, 0.0]), BOX)
    expected = (-1.0 / separation ** 2 + 4.0 * math.pi / 3.0 * separation / BOX ** 3) * direction
    assert np.linalg.norm(acc[1] - expected) <= EWALD_SMALL_SEPARATION_TOLERANCE / separation ** 2


def test_ewald_pair_is_antisymmetric():
    pos = uniform_box(2, seed=1)
    acc = ewald_accelerations(pos, np.ones(2), BOX)
    np.testing.assert_allclose(acc[0], -acc[1], atol=EWALD_ROUNDING_TOLERANCE * np.abs(acc).max())


@pytest.mark.parametrize("offset", [(0.5, 0, 0), (0, 0.5, 0), (0.5, 0.5, 0), (0.5, 0.5, 0.5)])
def test_ewald_force_vanishes_at_half_box(offset):
    pos = np.array([[0.1, 0.2, 0.3], [0.1, 0.2, 0.3] + np.array(offset) * BOX])
    acc = ewald_accelerations(pos, np.ones(2), BOX)
    assert np.abs(acc).max() <= EWALD_ROUNDING_TOLERANCE


def test_ewald_has_cubic_symmetry():
    """Permuting or flipping the axes of the separation permutes or flips the force."""
    d = np.array([0.13, -0.31, 0.22])
    base = ewald_accelerations(np.array([np.zeros(3), d]), np.array([1.0, 0.0]), BOX)[1]
    for perm in ([1, 2, 0], [2, 0, 1], [0, 2, 1]):
        for signs in ([1, 1, 1], [-1, 1, 1], [1, -1, -1]):
            dd = np.array(signs) * d[perm]
            acc = ewald_accelerations(np.array([np.zeros(3), dd]), np.array([1.0, 0.0]), BOX)[1]
            np.testing.assert_allclose(acc, np.array(signs) * base[perm],
                                       atol=EWALD_ROUNDING_TOLERANCE * np.abs(base).max())


def test_ewald_does_not_depend_on_split(monkeypatch):
    pos = clustered_box(60, seed=2)
    mass = np.random.default_rng(2).uniform(0.5, 1.5, 60)
    acc, pot = ewald_accelerations(pos, mass, BOX, return_potential=True)
    monkeypatch.setattr(ewald, "ALPHA_TIMES_BOX", 3.3)
    monkeypatch.setattr(ewald, "MAX_H_SQUARED", 50)
    acc2, pot2 = ewald_accelerations(pos, mass, BOX, return_potential=True)
    assert np.abs(acc2 - acc).max() <= EWALD_SPLIT_TOLERANCE * np.abs(acc).max()
    assert np.abs(pot2 - pot).max() <= EWALD_SPLIT_TOLERANCE * np.abs(pot).max()


# ----------------------------------------------------------------------------- P3M vs Ewald
@pytest.fixture(scope="module", params=["random", "clustered"])
def periodic_set(request):
    pos = uniform_box(800, seed=31) if request.param == "random" else clustered_box(800, seed=32)
    mass = np.random.default_rng(33).uniform(0.5, 1.5, 800) / 800
    acc, pot = ewald_accelerations(pos, mass, BOX, return_potential=True)
    return request.param, pos, mass, acc, pot


def test_p3m_forces_match_ewald(periodic_set):
    name, pos, mass, acc_ref, _ = periodic_set
    acc = accelerations(pos, mass, 0.0, method="p3m", box=BOX)
    err = relative_errors(acc, acc_ref)
    assert np.sqrt(np.mean(err ** 2)) <= PERIODIC_RMS_TOLERANCE, name
    assert np.percentile(err, 99) <= PERIODIC_P99_TOLERANCE, name


def test_p3m_potentials_match_ewald(periodic_set):
    name, pos, mass, _, pot_ref = periodic_set
    _, pot = accelerations(pos, mass, 0.0, method="p3m", box=BOX, return_potential=True)
    assert np.sqrt(np.mean((pot - pot_ref) ** 2) / np.mean(pot_ref ** 2)) <= PERIODIC_POTENTIAL_TOLERANCE


def test_p3m_is_blind_to_box_translation(periodic_set):
    """Shifting every particle by a box period, or wrapping them, changes nothing."""
    _, pos, mass, _, _ = periodic_set
    acc = accelerations(pos, mass, 0.0, method="p3m", box=BOX)
    acc_shifted = accelerations(pos + np.array([BOX, -2 * BOX, 3 * BOX]), mass, 0.0, method="p3m",
                                box=BOX)
    np.testing.assert_allclose(acc_shifted, acc, rtol=TRANSLATION_TOLERANCE,
                               atol=TRANSLATION_TOLERANCE * np.abs(acc).max())


def test_p3m_lone_particle_feels_no_force():
    pos = np.array([[0.123, 0.456, 0.789]])
    acc = accelerations(pos, np.ones(1), 0.0, method="p3m", box=BOX)
    assert np.abs(acc).max() <= PERIODIC_SELF_FORCE_TOLERANCE


def test_p3m_plummer_matches_softened_ewald():
    # eps small against r_cut = 0.117 L: the Plummer tail beyond r_cut, (3/2)(eps/r_cut)^2 ~ 4e-4
    # of a pair force there, is then within the tolerance (module docstring of spf.gravity.periodic)
    eps = 0.002
    pos = clustered_box(600, seed=41)
    mass = np.full(600, 1.0 / 600)
    acc_ref = ewald_accelerations(pos, mass, BOX, plummer_softening=eps)
    acc = accelerations(pos, mass, eps, method="p3m", box=BOX)
    err = relative_errors(acc, acc_ref)
    assert np.sqrt(np.mean(err ** 2)) <= PERIODIC_RMS_TOLERANCE
    assert np.percentile(err, 99) <= PERIODIC_P99_TOLERANCE


def test_p3m_spline_is_ewald_plus_kernel_correction():
    """Spline softening is compact, so periodic spline = Ewald + (M4 - Newton) for near pairs."""
    eps = 0.01
    support = 2.8 * eps
    pos = clustered_box(600, seed=42)
    mass = np.full(600, 1.0 / 600)
    acc_ref = ewald_accelerations(pos, mass, BOX)
    d = pos[:, None, :] - pos[None, :, :]
    d -= BOX * np.round(d / BOX)
    r = np.linalg.norm(d, axis=2)
    i, j = np.nonzero((r < support) & (r > 0.0))
    force_m4, _ = m4_shapes(r[i, j], support)
    np.add.at(acc_ref, i, -(mass[j] * (force_m4 - r[i, j] ** -3.0))[:, None] * d[i, j])
    acc = accelerations(pos, mass, eps, method="p3m", box=BOX, softening_kernel="spline")
    err = relative_errors(acc, acc_ref)
    assert i.size > 100  # the clumps put many pairs inside the support
    assert np.sqrt(np.mean(err ** 2)) <= PERIODIC_RMS_TOLERANCE
    assert np.percentile(err, 99) <= PERIODIC_P99_TOLERANCE


# ----------------------------------------------------------------------------- input validation
def test_unknown_method_lists_valid_ones():
    with pytest.raises(ValueError, match=r"method='fmm'.*\['direct', 'p3m', 'tree'\]"):
        accelerations(np.zeros((2, 3)), np.ones(2), 0.1, method="fmm")
    assert set(GRAVITY_METHODS) == {"direct", "tree", "p3m"}


def test_periodic_method_requires_box():
    with pytest.raises(ValueError, match="box"):
        accelerations(np.zeros((2, 3)), np.ones(2), 0.1, method="p3m")
    with pytest.raises(ValueError, match="box"):
        accelerations(np.zeros((2, 3)), np.ones(2), 0.1, method="p3m", box=-1.0)
    with pytest.raises(ValueError, match="box"):
        accelerations(np.zeros((2, 3)), np.ones(2), 0.1, method="direct", box=1.0)


def test_nan_positions_rejected():
    pos = np.zeros((3, 3))
    pos[1, 2] = np.nan
    with pytest.raises(ValueError, match="pos.*particle 1"):
        accelerations(pos, np.ones(3), 0.1)


@pytest.mark.parametrize("pos, mass, softening, match", [
    (np.zeros((3, 2)), np.ones(3), 0.1, "pos"),
    (np.zeros((3, 3)), np.ones(2), 0.1, "mass"),
    (np.zeros((3, 3)), -np.ones(3), 0.1, "mass"),
    (np.zeros((3, 3)), np.ones(3), -0.1, "softening"),
    (np.zeros((3, 3)), np.ones(3), float("nan"), "softening"),
])
def test_bad_arrays_and_softening_rejected(pos, mass, softening, match):
    with pytest.raises(ValueError, match=match):
        accelerations(pos, mass, softening)


def test_bad_solver_options_rejected():
    pos = uniform_box(10, seed=0)
    with pytest.raises(TypeError, match="n_mesh"):
        accelerations(pos, np.ones(10), 0.1, method="tree", n_mesh=32)
    with pytest.raises(ValueError, match="theta"):
        accelerations(pos, np.ones(10), 0.1, method="tree", theta=0.0)
    with pytest.raises(ValueError, match="box/2"):
        accelerations(pos, np.ones(10), 0.0, method="p3m", box=BOX, n_mesh=8)
    with pytest.raises(ValueError, match="spline support"):
        accelerations(pos, np.ones(10), 0.1, method="p3m", box=BOX, softening_kernel="spline")


# ----------------------------------------------------------------------------- REBOUND adapter
def test_rebound_leapfrog_keeps_a_circular_binary_circular():
    """Equal masses at separation 1, v = sqrt(G M/(4 a)) each: the separation stays 1."""
    pos = np.array([[-0.5, 0.0, 0.0], [0.5, 0.0, 0.0]])
    speed = math.sqrt(2.0 / 4.0)
    vel = np.array([[0.0, -speed, 0.0], [0.0, speed, 0.0]])
    period = 2.0 * math.pi / math.sqrt(2.0)
    dt = period / 2000
    times = dt * np.array([0, 500, 1000, 2000])
    track = rebound_leapfrog_positions(pos, vel, np.ones(2), 0.0, dt, times)
    separation = np.linalg.norm(track[:, 1] - track[:, 0], axis=1)
    np.testing.assert_allclose(separation, 1.0, rtol=LEAPFROG_RADIUS_TOLERANCE)
    np.testing.assert_allclose(track[-1], pos, atol=LEAPFROG_PERIOD_TOLERANCE)  # one full period
    with pytest.raises(ValueError, match="multiples of dt"):
        rebound_leapfrog_positions(pos, vel, np.ones(2), 0.0, dt, [0.5 * dt])


# ----------------------------------------------------------------------------- drivers
@pytest.mark.parametrize("method", ["direct", "tree", "p3m"])
def test_parallel_and_serial_drivers_agree_exactly(method, monkeypatch):
    """Small N runs the serial driver; both drivers do the same sums per target, in one order."""
    import spf.gravity.direct
    import spf.gravity.periodic_short_range
    import spf.gravity.tree
    pos = clustered_box(1500, seed=51)
    mass = np.random.default_rng(52).uniform(0.5, 1.5, 1500)
    box = BOX if method == "p3m" else None
    results = []
    for threshold in (0, 10 ** 9):
        for module in (spf.gravity.direct, spf.gravity.tree, spf.gravity.periodic_short_range):
            monkeypatch.setattr(module, "PARALLEL_MIN_PARTICLES", threshold)
        results.append(accelerations(pos, mass, 0.003, method=method, box=box,
                                     softening_kernel="spline", return_potential=True))
    np.testing.assert_array_equal(results[0][0], results[1][0])
    np.testing.assert_array_equal(results[0][1], results[1][1])
