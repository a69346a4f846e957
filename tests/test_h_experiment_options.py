"""The engine options of the h-response experiments (spf.physics.Hydro.h_min_groups and
h_change_limit; spf.density) on inputs with known answers."""

import numpy as np
import pytest

from spf.density import h_floor, hydra_update
from spf.integrator import run
from spf.particles import Box, Particles
from spf.physics import ConstantVelocity, Hydro


def test_the_change_limit_caps_the_hydra_factor_both_ways():
    h = np.ones(3)
    n_neigh = np.array([1.0, 52.0, 5000.0])  # far too few, just right, far too many
    free = hydra_update(h, n_neigh, 52, 0.0)
    assert free[0] > 1.5 and free[1] == 1.0 and free[2] < 0.9  # Thacker et al.'s own steps
    capped = hydra_update(h, n_neigh, 52, 0.0, change_limit=0.1)
    assert np.allclose(capped, [1.1, 1.0, 1.0 / 1.1])
    assert np.array_equal(hydra_update(h, n_neigh, 52, 0.0, change_limit=np.inf), free)
    # a limit wider than the step changes nothing; the floor still applies after the cap
    assert np.array_equal(hydra_update(h, n_neigh, 52, 0.0, change_limit=10.0), free)
    assert np.allclose(hydra_update(h, n_neigh, 52, 0.95, change_limit=0.1), [1.1, 1.0, 0.95])


def test_a_floor_per_group():
    group = np.array([0, 1, 0, 2], dtype=np.int32)
    assert h_floor(0.5, (), group) == 0.5
    assert np.array_equal(h_floor(0.5, ((0, 0.25),), group), [0.25, 0.5, 0.25, 0.5])
    floors = h_floor(0.5, ((0, 0.25), (2, 1.0)), group)
    assert np.array_equal(hydra_update(np.full(4, 0.1), np.full(4, 52.0), 52, floors),
                          [0.25, 0.5, 0.25, 1.0])


def _dense_cloud_in_a_medium(seed=2, n_hot=1500, n_clump=100):
    rng = np.random.default_rng(seed)
    position = np.vstack([rng.random((n_hot, 3)), 0.5 + 0.01 * rng.standard_normal((n_clump, 3))])
    group = np.r_[np.zeros(n_hot), np.ones(n_clump)].astype(np.int32)
    return Particles(position % 1.0, np.zeros((n_hot + n_clump, 3)),
                     np.full(n_hot + n_clump, 1.0 / n_hot), np.ones(n_hot + n_clump), group=group)


@pytest.mark.parametrize("smoothing", ["hydra", "exact"])
def test_a_lower_medium_floor_frees_the_medium_and_not_the_clump(smoothing):
    """With h_min above the medium's natural h, the medium sits on the floor; giving the medium
    (group 0) a lower floor lets its h fall to its own, while the clump keeps h_min."""
    h_min = 0.2  # the medium's natural h is ~0.1 (52 neighbours among 1500 in a unit box)
    results = {}
    for groups in ((), ((0, 0.02),)):
        result = run(_dense_cloud_in_a_medium(), Box((1.0, 1.0, 1.0)),
                     [Hydro(h_min=h_min, smoothing=smoothing, h_min_groups=groups)],
                     t_end=1e-4, n_steps=30, progress=False)
        results[groups] = result.particles
    on_floor, freed = results[()], results[((0, 0.02),)]
    medium = on_floor.group == 0
    assert np.all(on_floor.smoothing_length == h_min)
    assert np.median(freed.smoothing_length[medium]) < 0.7 * h_min
    assert np.all(freed.smoothing_length[~medium] == h_min)


def test_the_options_refuse_bad_values():
    with pytest.raises(ValueError, match="h_change_limit must be > 0"):
        Hydro(h_change_limit=0.0)
    with pytest.raises(ValueError, match="smoothing 'exact' has none"):
        Hydro(h_change_limit=0.1, smoothing="exact")
    with pytest.raises(ValueError, match="h_min_groups must hold"):
        Hydro(h_min_groups=((0, -1.0),))
    with pytest.raises(ValueError, match="h_min_groups must hold"):
        Hydro(h_min_groups=((True, 0.1),))


def test_the_group_floors_follow_the_particles_when_they_are_re_sorted():
    """The integrator re-sorts the particles after each pair-list build: the floors must go
    with their particles. A clump crossing the box (many builds) keeps h_min on every particle
    while the medium about it may fall to its own, lower floor."""
    h_min = 0.2
    particles = _dense_cloud_in_a_medium()
    result = run(particles, Box((1.0, 1.0, 1.0)),
                 [Hydro(h_min=h_min, h_min_groups=((0, 0.02),)),
                  ConstantVelocity(1, (20.0, 0.0, 0.0))],
                 t_end=0.02, n_steps=40, progress=False)
    final = result.particles
    assert not np.array_equal(final.ids, np.sort(final.ids))  # re-sorted at least once
    clump = final.group == 1
    assert np.all(final.smoothing_length[clump] == h_min)
    assert np.median(final.smoothing_length[~clump]) < 0.7 * h_min
