"""Kernels and the neighbour search against quadrature and brute force."""

import numpy as np
import pytest
from scipy.integrate import quad

from spf.kernels import KERNELS, kernel_dwdr_array, kernel_id, kernel_w_array
from spf.neighbours import brute_force_pairs, neighbour_list, row_pairs
from spf.particles import Box

KERNEL_NORMALISATION_TOLERANCE = 1e-6  # issue 2: integral of W over space = 1 to 1e-6
GRADIENT_FD_TOLERANCE = 1e-6  # central differences with step 1e-5 h are accurate to ~1e-9 f'


@pytest.mark.parametrize("name", sorted(KERNELS))
def test_kernel_integrates_to_one(name):
    kid = kernel_id(name)
    h = 0.7
    integral, _ = quad(lambda r: 4 * np.pi * r * r * kernel_w_array(np.array([r]), h, kid)[0],
                       0.0, 2.0 * h, points=[h], epsabs=1e-13, epsrel=1e-13)
    assert abs(integral - 1.0) < KERNEL_NORMALISATION_TOLERANCE


def test_cubic_spline_values():
    """W(0, h) = 1/(pi h^3) and f(1) = 1/4 (docs/design.md: M4 with support 2h)."""
    kid = kernel_id("cubic_spline")
    h = 1.3
    w = kernel_w_array(np.array([0.0, h, 2.0 * h, 3.0 * h]), h, kid)
    assert w[0] == pytest.approx(1.0 / (np.pi * h ** 3), rel=1e-15)
    assert w[1] == pytest.approx(0.25 / (np.pi * h ** 3), rel=1e-15)
    assert w[2] == 0.0 and w[3] == 0.0


@pytest.mark.parametrize("name", ["cubic_spline", "wendland_c2"])
def test_gradient_matches_finite_difference(name):
    kid = kernel_id(name)
    h = 0.9
    r = np.linspace(0.01, 1.99, 57) * h
    step = 1e-5 * h
    fd = (kernel_w_array(r + step, h, kid) - kernel_w_array(r - step, h, kid)) / (2 * step)
    analytic = kernel_dwdr_array(r, h, kid)
    scale = np.abs(analytic).max()
    assert np.max(np.abs(fd - analytic)) < GRADIENT_FD_TOLERANCE * scale


def test_tc92_gradient_is_held_at_its_peak():
    """Thomas & Couchman 1992: dW/dr = dW/dr(2h/3) for r < 2h/3, unchanged beyond."""
    tc = kernel_id("cubic_spline_tc92")
    m4 = kernel_id("cubic_spline")
    h = 1.0
    inner = np.array([0.0, 0.2, 0.5, 0.6])
    assert np.allclose(kernel_dwdr_array(inner, h, tc), -1.0 / np.pi)
    outer = np.array([0.7, 1.0, 1.5])
    assert np.array_equal(kernel_dwdr_array(outer, h, tc), kernel_dwdr_array(outer, h, m4))
    assert np.array_equal(kernel_w_array(inner, h, tc), kernel_w_array(inner, h, m4))


def test_unknown_kernel_lists_valid_ones():
    with pytest.raises(ValueError, match="cubic_spline"):
        kernel_id("gaussian")


def _mixed_particles(rng, n, periodic):
    position = rng.random((n, 3))
    # Crowd some particles onto faces, edges and corners, where periodic images matter.
    position[:40] = rng.choice([0.0, 1e-9, 1.0 - 1e-9, 0.5], size=(40, 3))
    if periodic:
        position[position >= 1.0] = 0.0
    # h spread by 10x: a dense "clump" of small h next to large-h "medium".
    radius = np.where(rng.random(n) < 0.3, 0.025, 0.25) * rng.uniform(0.8, 1.2, n)
    return position, radius


def _found(offsets, index, n):
    """The pair list as an n x n matrix, after checking that no row lists a neighbour twice."""
    found = np.zeros((n, n), dtype=bool)
    for i in range(n):
        neighbours = index[offsets[i]:offsets[i + 1]]
        assert len(np.unique(neighbours)) == len(neighbours), f"duplicate neighbours of {i}"
        found[i, neighbours] = True
    return found


@pytest.mark.parametrize("periodic", [True, False])
def test_neighbour_list_matches_brute_force(periodic):
    rng = np.random.default_rng(42)
    position, radius = _mixed_particles(rng, 700, periodic)
    box = Box((1.0, 1.0, 1.0)) if periodic else Box(None, periodic=False)
    offsets, index, gather_count, order = neighbour_list(position, radius, box)
    expected = brute_force_pairs(position, radius, box)
    assert np.array_equal(_found(offsets, index, len(position)), expected)
    # gather counts are the one-sided r < R_i counts
    d = position[:, None, :] - position[None, :, :]
    if periodic:
        d -= np.round(d)
    r = np.sqrt((d ** 2).sum(-1))
    one_sided = (r < radius[:, None]).sum(axis=1) - 1
    assert np.array_equal(gather_count, one_sided)
    assert np.array_equal(np.sort(order), np.arange(len(position)))


@pytest.mark.parametrize("periodic", [True, False])
@pytest.mark.parametrize("spread", ["mixed", "log-uniform", "uniform"])
def test_row_pairs_match_brute_force_on_their_rows_only(periodic, spread):
    """The rows of a subset, from the grids per level of R: each the full list's row (r_ij <
    max(R_i, R_j), no duplicates), every other row empty; R spread two ways (a 10x clump
    and medium; log-uniform over 30x, so that many levels hold few particles) and not at all."""
    rng = np.random.default_rng(7)
    position, radius = _mixed_particles(rng, 700, periodic)
    if spread == "log-uniform":
        radius = 0.012 * np.exp(rng.uniform(0.0, np.log(30.0), radius.size))
    elif spread == "uniform":
        radius = np.full(radius.size, 0.09)
    box = Box((1.0, 1.0, 1.0)) if periodic else Box(None, periodic=False)
    rows = np.sort(rng.choice(len(position), 250, replace=False))
    offsets, index = row_pairs(position, radius, box, rows)
    # with room given per row (one pass), too little for some rows: the same list
    room = np.diff(offsets)[rows] + rng.integers(-3, 4, rows.size)
    one_pass = row_pairs(position, radius, box, rows, capacity=np.maximum(room, 0))
    assert np.array_equal(one_pass[0], offsets) and np.array_equal(one_pass[1], index)
    expected = brute_force_pairs(position, radius, box)
    expected[np.setdiff1d(np.arange(len(position)), rows)] = False
    assert np.array_equal(_found(offsets, index, len(position)), expected)
    assert offsets[-1] == expected.sum() and expected.sum() > 0


def test_row_pairs_refuse_a_search_radius_beyond_half_the_box():
    position = np.random.default_rng(0).random((50, 3))
    with pytest.raises(ValueError, match="exceeds half the periodic box"):
        row_pairs(position, np.full(50, 0.6), Box((1.0, 1.0, 1.0)), np.arange(5))


def test_neighbour_list_matches_kdtree_non_cubic_box():
    from scipy.spatial import cKDTree

    rng = np.random.default_rng(3)
    lengths = np.array([2.0, 0.5, 0.5])
    position = rng.random((3000, 3)) * lengths
    radius = np.full(3000, 0.11)
    box = Box(tuple(lengths))
    offsets, index, _, _ = neighbour_list(position, radius, box)
    tree = cKDTree(position, boxsize=lengths)
    pairs = tree.query_pairs(0.11, output_type="ndarray")
    assert offsets[-1] == 2 * len(pairs)


def test_search_radius_beyond_half_box_is_refused():
    position = np.random.default_rng(0).random((50, 3))
    with pytest.raises(ValueError, match="exceeds half the periodic box"):
        neighbour_list(position, np.full(50, 0.6), Box((1.0, 1.0, 1.0)))
