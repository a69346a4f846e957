"""Drag-suite diagnostics on constructed particle sets with known answers, and the momentum
budget of the constant-velocity constraint. The checks across cases: tests/test_drag_tiers.py."""

import numpy as np

from comparisons.drag import analysis
from spf.integrator import run
from spf.particles import Box, Particles
from spf.physics import Conservation, ConstantVelocity, GroupForce, Hydro

CORRELATION_NOISE_TOLERANCE = 0.1  # Poisson noise on ~1e4 pairs per shell is ~1 %: 10 % is gross
MOMENTUM_BUDGET_TOLERANCE = 1e-12  # hydro pair forces are antisymmetric: only round-off remains


def test_correlation_of_uniform_points_is_zero():
    rng = np.random.default_rng(4)
    points = rng.random((20000, 3))
    centres = rng.random((200, 3))
    bins = np.linspace(0.02, 0.2, 10)
    _, xi = analysis.correlation_about(points, centres, 1.0, bins, density=20000.0)
    assert np.all(np.abs(xi) < CORRELATION_NOISE_TOLERANCE)


def test_correlation_finds_a_shell():
    """Points on a thin shell of radius 0.1 about each centre give a peak in that bin only."""
    rng = np.random.default_rng(5)
    centres = rng.random((50, 3))
    direction = rng.standard_normal((50, 200, 3))
    direction /= np.linalg.norm(direction, axis=2)[..., None]
    shell = (centres[:, None, :] + 0.1 * direction).reshape(-1, 3) % 1.0
    background = rng.random((5000, 3))
    points = np.vstack([shell, background])
    bins = np.array([0.05, 0.08, 0.095, 0.105, 0.12, 0.15])
    r, xi = analysis.correlation_about(points, centres, 1.0, bins, density=len(points))
    assert int(np.argmax(xi)) == 2 and 0.095 < r[2] < 0.105
    assert xi[2] > 10 * max(xi[0], xi[1], xi[3], xi[4])


def test_constraint_impulse_closes_the_momentum_budget():
    """With the clump held at constant velocity, momentum changes only by what the constraint
    injects: p(t) - p(0) = constraint impulse, to round-off (hydro only, no mesh gravity)."""
    rng = np.random.default_rng(8)
    n_hot, n_clump = 1200, 60
    position = np.vstack([rng.random((n_hot, 3)), 0.3 + 0.02 * rng.standard_normal((n_clump, 3))])
    velocity = np.zeros((n_hot + n_clump, 3))
    u = np.r_[np.full(n_hot, 1.0), np.full(n_clump, 1e-3)]
    group = np.r_[np.zeros(n_hot), np.ones(n_clump)].astype(np.int32)
    particles = Particles(position % 1.0, velocity, np.full(n_hot + n_clump, 1.0 / n_hot), u,
                          group=group)
    result = run(particles, Box((1.0, 1.0, 1.0)),
                 [Hydro(h_min=0.01), ConstantVelocity(1, (1.0, 0.0, 0.0)),
                  GroupForce(1, "hydro", name="drag"), Conservation()],
                 t_end=1.0, n_steps=60, progress=False)
    c = result.records["conservation"]
    budget = c["momentum"] - c["momentum"][0] - c["constraint_impulse"]
    scale = particles.mass[group == 1].sum() * 1.0
    assert np.abs(budget).max() / scale < MOMENTUM_BUDGET_TOLERANCE
    drag = result.records["drag"]["force"]
    assert np.all(np.isfinite(drag)) and drag[len(drag) // 2:, 0].mean() < 0.0


def test_shell_peak_finds_position_height_and_width():
    r = np.arange(2.0, 400.0, 4.0)
    xi = 99.0 * np.exp(-0.5 * ((r - 138.0) / 4.25) ** 2)  # 1 + xi peaks at 100, FWHM 10 kpc
    xi[r < 40.0] = 500.0  # a higher peak outside the search range is ignored
    radius, height, width = analysis.shell_peak(r, xi, 60.0, 300.0)
    assert radius == 138.0 and np.isclose(height, 100.0)
    assert abs(width - 10.0) <= 1.5  # interpolated half-maximum crossings on 4 kpc bins


def test_kernel_average_rule_is_the_larger_smoothing_length():
    assert analysis.pair_length(0.1, 0.036, "kernel") == 0.1
    assert np.isclose(analysis.pair_length(0.1, 0.036, "arithmetic"), 0.068)
    assert np.isclose(analysis.pair_length(0.1, 0.036, "harmonic"), 2 * 0.1 * 0.036 / 0.136)
    assert np.isclose(analysis.pair_length(0.1, 0.036, "geometric"), np.sqrt(0.0036))
