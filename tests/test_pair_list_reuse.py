"""Reuse of the pair list between builds (the Verlet skin) and across the particles' re-sorting.

The loops need every pair within 2 max(h_i, h_j) now; a list built earlier to radii R may be
reused only while neighbours.skin_covers says it still holds all of them.
"""

import numpy as np
import pytest

from spf import terms
from spf.integrator import run
from spf.neighbours import (brute_force_pairs, neighbour_list, permute_pairs, skin_covers,
                            skin_use, widen_rows)
from spf.particles import Box, Particles
from spf.physics import Hydro

# Reused and rebuilt lists hold the same contributing pairs in different orders: round-off of
# the sums (1e-16 per step) grown over RUN_STEPS steps of a random gas.
REUSE_TOLERANCE = 1e-9
RUN_STEPS = 20


def listed_pairs(offsets, index):
    n = len(offsets) - 1
    mask = np.zeros((n, n), dtype=bool)
    for i in range(n):
        mask[i, index[offsets[i]:offsets[i + 1]]] = True
    return mask


def needed_pairs(position, h, box):
    return brute_force_pairs(position, 2.0 * h, box)  # r < 2 max(h_i, h_j), i != j


@pytest.mark.parametrize("seed", range(6))
def test_skin_covers_only_lists_that_hold_every_needed_pair(seed):
    """Random motions and h changes: whenever skin_covers accepts the old list, brute force
    confirms it holds every pair needed now; and it accepts small motions at all."""
    rng = np.random.default_rng(seed)
    n = 400
    box = Box((1.0, 1.0, 1.0))
    position = rng.random((n, 3))
    knot = rng.random(n) < 0.2  # small-h particles moving together through the rest
    h = np.where(knot, 0.02, 0.07) * rng.uniform(0.9, 1.1, n)
    radius = 2.0 * h * 1.1
    offsets, index, _, _ = neighbour_list(position, radius, box)
    listed = listed_pairs(offsets, index)
    accepted = 0
    for trial in range(40):
        scale = 10.0 ** rng.uniform(-3.5, -1.5)
        moved = position + scale * rng.standard_normal((n, 3)) * np.where(knot, 0.1, 1.0)[:, None]
        moved[knot] += scale * 3.0 * np.array([1.0, 0.0, 0.0])  # the knot drifts coherently
        moved %= 1.0
        h_now = h * rng.uniform(1.0 - 3 * scale, 1.0 + 3 * scale, n)
        if skin_covers(moved, position, box.lengths, h_now, radius):
            accepted += 1
            missing = needed_pairs(moved, h_now, box) & ~listed
            assert not missing.any(), f"trial {trial}: {missing.sum()} needed pairs not listed"
    assert accepted > 0


def test_skin_covers_the_small_h_knot_by_its_partners_skin():
    """A knot of small h moving coherently through particles at rest: the knot's own pairs
    keep their distances, and its pairs with the medium are judged by the medium's wider
    skin, so the list is reused after moves beyond the knot's skin (0.1 x 2 h_knot)."""
    rng = np.random.default_rng(1)
    n = 600
    box = Box((1.0, 1.0, 1.0))
    position = rng.random((n, 3))
    knot = np.arange(n) < 60
    position[knot] = 0.5 + 0.01 * rng.standard_normal((60, 3))
    h = np.where(knot, 0.005, 0.08)
    radius = 2.0 * h * 1.1
    moved = position.copy()
    moved[knot, 0] += 0.005  # 5 x the knot's skin, 1/3 of the medium's
    assert skin_covers(moved, position, box.lengths, h, radius)
    offsets, index, _, _ = neighbour_list(position, radius, box)
    assert not (needed_pairs(moved, h, box) & ~listed_pairs(offsets, index)).any()
    moved[knot, 0] += 0.02  # now beyond the medium's skin too
    assert not skin_covers(moved, position, box.lengths, h, radius)


def test_permuted_pair_list_is_the_list_of_the_permuted_particles():
    rng = np.random.default_rng(2)
    n = 500
    box = Box((1.0, 1.0, 1.0))
    position = rng.random((n, 3))
    radius = rng.uniform(0.05, 0.2, n)
    offsets, index, _, _ = neighbour_list(position, radius, box)
    order = rng.permutation(n)
    new_offsets, new_index = permute_pairs(offsets, index, order)
    expected = brute_force_pairs(position[order], radius[order], box)
    assert np.array_equal(listed_pairs(new_offsets, new_index), expected)
    for k in (0, 17, n - 1):  # each row keeps its order (so sums over it are unchanged)
        row = index[offsets[order[k]]:offsets[order[k] + 1]]
        inverse = np.argsort(order)
        assert np.array_equal(new_index[new_offsets[k]:new_offsets[k + 1]], inverse[row])


@pytest.mark.parametrize("seed", range(4))
def test_widened_rows_list_the_pairs_of_a_rebuild(seed):
    """A few rows widened (widen_rows) hold exactly the pairs of a list rebuilt to the wider
    radii, each once; a row widened past a neighbour's radius appears in that neighbour's row."""
    rng = np.random.default_rng(seed)
    n = 300
    box = Box((1.0, 1.0, 1.0))
    position = rng.random((n, 3))
    radius = rng.uniform(0.08, 0.16, n)
    offsets, index, _, _ = neighbour_list(position, radius, box)
    rows = np.sort(rng.choice(n, size=7, replace=False))
    wider = radius.copy()
    wider[rows] *= rng.uniform(1.1, 1.8, rows.size)
    new_offsets, new_index = widen_rows(offsets, index, position, wider, rows, box.lengths)
    expected = brute_force_pairs(position, wider, box)
    assert np.array_equal(listed_pairs(new_offsets, new_index), expected)
    assert new_offsets[-1] == expected.sum()  # no pair listed twice
    assert expected.sum() > listed_pairs(offsets, index).sum()  # the widening added pairs


def test_skin_use_is_what_skin_covers_compares():
    """skin_covers accepts a list exactly when skin_use <= radius at every particle."""
    rng = np.random.default_rng(3)
    n = 200
    position = rng.random((n, 3))
    h = rng.uniform(0.03, 0.06, n)
    moved = (position + 0.004 * rng.standard_normal((n, 3))) % 1.0
    use = skin_use(moved, position, np.ones(3), h)
    assert np.all(use >= 2.0 * h)
    for radius in (use * 1.001, use * 0.999, np.where(np.arange(n) == 5, use * 0.999, use * 2)):
        assert skin_covers(moved, position, np.ones(3), h, radius) == bool(np.all(use <= radius))


def knotted_gas(n=1500, seed=7):
    rng = np.random.default_rng(seed)
    position = rng.random((n, 3))
    position[:150] = (0.5 + 0.04 * rng.standard_normal((150, 3))) % 1.0
    velocity = 0.05 * rng.standard_normal((n, 3))
    velocity[:150] += [0.8, 0.0, 0.0]
    u = np.where(np.arange(n) < 150, 1e-2, 1.0)
    return Particles(position, velocity, np.full(n, 1.0 / n), u)


def test_reused_lists_give_the_results_of_rebuilt_ones(monkeypatch):
    """The default skin (lists reused, permuted at every re-sort) against skin 0 (rebuilt every
    step): the same run to round-off, with fewer builds."""
    builds = []
    original = terms.HydroTerm.__init__

    def init(self, spec, state):
        original(self, spec, state)
        builds.append(self)

    monkeypatch.setattr(terms.HydroTerm, "__init__", init)
    box = Box((1.0, 1.0, 1.0))
    results = {}
    for skin in (0.0, 0.3):
        results[skin] = run(knotted_gas(), box, [Hydro(neighbour_skin=skin)], t_end=10.0,
                            n_steps=RUN_STEPS, reorder_every=3, progress=False)
    assert builds[0].builds == RUN_STEPS + 1
    assert builds[1].builds < RUN_STEPS // 2
    a, b = (results[s].particles for s in (0.0, 0.3))
    order_a, order_b = np.argsort(a.ids), np.argsort(b.ids)
    for field in ("position", "velocity", "internal_energy", "density", "smoothing_length"):
        x, y = getattr(a, field)[order_a], getattr(b, field)[order_b]
        assert np.max(np.abs(x - y)) <= REUSE_TOLERANCE * np.max(np.abs(x)), field
