"""Collisionless particles beside gas: the hydro term acts on the gas alone (spf.species)."""

import numpy as np
import pytest

from spf.integrator import run
from spf.particles import PARTICLE_TYPE_COLLISIONLESS, Box, Particles
from spf.physics import Conservation, Gravity, Hydro

MOMENTUM_ROUND_OFF = 1e-12  # antisymmetric pair forces (SPH and gravity): round-off only
# A lattice at rest feels round-off forces only; after a few steps |v| relative to the sound
# speed stays at accumulated round-off (1e-16 per operation, ~1e3 operations per particle)
REST_VELOCITY_ROUND_OFF = 1e-10


def mixed(n_gas=700, n_dark=350, seed=3, box=1.0, moving=True, shuffle=True):
    """Random gas (random velocities and u) and collisionless particles, interleaved at random
    so that the gas is not a contiguous block."""
    rng = np.random.default_rng(seed)
    n = n_gas + n_dark
    position = rng.random((n, 3)) * box
    velocity = 0.3 * rng.standard_normal((n, 3)) if moving else np.zeros((n, 3))
    kind = np.r_[np.zeros(n_gas, np.int32), np.full(n_dark, PARTICLE_TYPE_COLLISIONLESS, np.int32)]
    u = np.where(kind == 0, rng.uniform(0.5, 1.5, n), 0.0)
    mass = np.where(kind == 0, 1.0, 6.5) / n
    particles = Particles(position, velocity, mass, u, particle_type=kind)
    if shuffle:
        particles = particles.take(rng.permutation(n))
    return particles


def by_id(particles, name):
    order = np.argsort(particles.ids)
    return getattr(particles, name)[order]


def test_collisionless_particles_leave_the_gas_bit_for_bit_and_feel_no_hydro():
    """The gas of a mixed box evolves exactly as the same gas alone (same steps, same state bit
    for bit, through pair-list reuse and re-sorting); the collisionless particles keep their
    velocities exactly and have zero hydro acceleration, density and du/dt."""
    both = mixed()
    gas_only = both.take(np.flatnonzero(both.particle_type == 0))
    box = Box((1.0, 1.0, 1.0))
    kwargs = dict(n_steps=30, reorder_every=5, progress=False)
    alone = run(gas_only, box, [Hydro()], 1.0, **kwargs)
    result = run(both, box, [Hydro()], 1.0, **kwargs)
    assert result.steps == alone.steps == 30
    np.testing.assert_array_equal(result.dt_history, alone.dt_history)
    gas = result.particles.particle_type == 0
    mixed_gas = result.particles.take(np.flatnonzero(gas))
    for name in ("position", "velocity", "internal_energy", "density", "smoothing_length",
                 "pressure"):
        np.testing.assert_array_equal(by_id(mixed_gas, name), by_id(alone.particles, name),
                                      err_msg=name)
    dark = result.particles.take(np.flatnonzero(~gas))
    start = both.take(np.flatnonzero(both.particle_type == PARTICLE_TYPE_COLLISIONLESS))
    np.testing.assert_array_equal(by_id(dark, "velocity"), by_id(start, "velocity"))
    assert np.all(dark.density == 0.0) and np.all(dark.internal_energy == 0.0)


def test_collisionless_particles_do_not_limit_the_hydro_step():
    """A cold, dense knot of collisionless particles (h = 0) changes no time step: the hydro
    length scale of a collisionless particle is infinite."""
    both = mixed(moving=False)
    dark = both.particle_type == PARTICLE_TYPE_COLLISIONLESS
    both.position[dark] = 0.5 + 1e-4 * (both.position[dark] - 0.5)
    result = run(both, Box((1.0, 1.0, 1.0)), [Hydro()], 1.0, n_steps=3, progress=False)
    gas_only = both.take(np.flatnonzero(~dark))
    alone = run(gas_only, Box((1.0, 1.0, 1.0)), [Hydro()], 1.0, n_steps=3, progress=False)
    np.testing.assert_array_equal(result.dt_history, alone.dt_history)


def lattice(n_side, offset):
    g = (np.arange(n_side) + offset) / n_side
    return np.array(np.meshgrid(g, g, g, indexing="ij")).reshape(3, -1).T.copy()


def test_mixed_lattice_at_rest_stays_at_rest():
    """Gas on a cubic lattice and collisionless particles on the body-centred one, at rest in
    a periodic box with SPH and periodic gravity: every particle is a centre of symmetry, so
    the forces vanish, and the box stays at rest to round-off with its momentum at round-off.
    The exact h solve keeps every gas h equal (hydra's update would split lattice shells at
    round-off), and a mesh of 20 cells is commensurate with both lattices, so the mesh forces
    share their symmetry (measured: a 10^-8 residual on a mesh that is not)."""
    n_side = 10
    gas = lattice(n_side, 0.5)
    dark = lattice(n_side, 0.0)
    n = len(gas)
    kind = np.r_[np.zeros(n, np.int32), np.full(n, PARTICLE_TYPE_COLLISIONLESS, np.int32)]
    particles = Particles(np.vstack([gas, dark]), np.zeros((2 * n, 3)),
                          np.r_[np.full(n, 1.0 / n), np.full(n, 6.5 / n)],
                          np.r_[np.ones(n), np.zeros(n)], particle_type=kind)
    sound_speed = np.sqrt(10.0 / 9.0)
    specs = [Hydro(smoothing="exact"),
             Gravity(softening=0.02, method="p3m", softening_kernel="spline", G=1e-3,
                     options={"n_mesh": 2 * n_side}), Conservation()]
    result = run(particles, Box((1.0, 1.0, 1.0)), specs, 0.05, progress=False)
    speed = np.sqrt(np.einsum("ij,ij->i", result.particles.velocity, result.particles.velocity))
    assert speed.max() / sound_speed < REST_VELOCITY_ROUND_OFF
    momentum = result.records["conservation"]["momentum"]
    mass = result.particles.mass
    assert np.abs(momentum).max() / (mass.sum() * sound_speed) < MOMENTUM_ROUND_OFF


def test_mixed_cloud_conserves_momentum_with_gravity():
    """A moving cloud of gas and dark matter in an open box with SPH and direct gravity: total
    momentum (both species) stays at round-off relative to sum m|v|."""
    particles = mixed(n_gas=400, n_dark=200)
    particles.velocity -= np.average(particles.velocity, axis=0, weights=particles.mass)
    specs = [Hydro(), Gravity(softening=0.05, method="direct", G=1.0), Conservation()]
    result = run(particles, Box(None, periodic=False), specs, 1.0, n_steps=20, progress=False)
    momentum = result.records["conservation"]["momentum"]
    v = result.particles.velocity
    scale = np.sum(result.particles.mass * np.sqrt(np.einsum("ij,ij->i", v, v)))
    assert np.abs(momentum).max() / scale < MOMENTUM_ROUND_OFF


def test_hydro_term_without_gas_is_refused():
    particles = mixed(n_gas=0, n_dark=60)
    with pytest.raises(ValueError, match="needs gas particles"):
        run(particles, Box((1.0, 1.0, 1.0)), [Hydro()], 1.0, n_steps=1, progress=False)
