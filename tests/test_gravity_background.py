"""P3M with a background group (spf.gravity.periodic.p3m_solver(background=...)): the pairs of
two background particles are left out and every other pair keeps P3M's law.

By linearity in the masses, the accelerations must equal those of the full P3M at every
foreground particle (it feels every particle) and those of the full P3M with the background's
masses set to zero at every background particle (it feels the foreground only), term for term:
the same mesh (deposit, FFT, interpolation at the same positions) and the same pair law.
"""

import numpy as np
import pytest

from spf.gravity import accelerations
from spf.physics import Gravity

# The same sums in another order (the cross pair loop against the stencil copy, the mesh read
# at a subset): round-off of a sum of ~1e3 terms of both signs, relative to the largest force.
ROUND_OFF = 1e-12


def clumped_medium(n_medium=3000, n_clump=60, seed=0):
    rng = np.random.default_rng(seed)
    position = np.vstack([rng.random((n_medium, 3)),
                          (0.3 + 0.01 * rng.standard_normal((n_clump, 3))) % 1.0])
    mass = np.concatenate([np.full(n_medium, 1.0 / n_medium), np.full(n_clump, 0.2 / n_clump)])
    background = np.arange(n_medium + n_clump) < n_medium
    return position, mass, background


@pytest.mark.parametrize("softening_kernel, softening", [("spline", 0.02), ("plummer", 0.002),
                                                         ("plummer", 0.0)])
@pytest.mark.parametrize("n_mesh", [32, 16])
def test_background_pairs_left_out_others_kept(softening_kernel, softening, n_mesh):
    position, mass, background = clumped_medium()
    if softening == 0.0:  # Newton: no coincident particles
        position[-1] += 1e-3
    options = dict(method="p3m", softening_kernel=softening_kernel, box=1.0, n_mesh=n_mesh)
    got = accelerations(position, mass, softening, background=background, **options)
    every = accelerations(position, mass, softening, **options)
    foreground_only = accelerations(position, np.where(background, 0.0, mass), softening,
                                    **options)
    expected = np.where(background[:, None], foreground_only, every)
    scale = np.abs(expected).max()
    assert np.abs(got - expected).max() <= ROUND_OFF * scale
    # and the background's own pairs did matter (the check can fail)
    assert np.abs(every - expected).max() > 1e3 * ROUND_OFF * scale


def test_all_background_or_none():
    position, mass, background = clumped_medium(n_medium=500, n_clump=20)
    options = dict(method="p3m", softening_kernel="spline", box=1.0, n_mesh=16)
    nothing = accelerations(position, mass, 0.05, background=np.ones(len(mass), bool), **options)
    assert np.array_equal(nothing, np.zeros_like(nothing))
    none = accelerations(position, mass, 0.05, background=np.zeros(len(mass), bool), **options)
    every = accelerations(position, mass, 0.05, **options)
    assert np.abs(none - every).max() <= ROUND_OFF * np.abs(every).max()


def test_background_is_refused_where_it_is_not_implemented():
    position, mass, background = clumped_medium(n_medium=100, n_clump=10)
    with pytest.raises(ValueError, match="p3m"):
        accelerations(position, mass, 0.01, method="direct", background=background)
    with pytest.raises(ValueError, match="shape"):
        accelerations(position, mass, 0.01, method="p3m", box=1.0, n_mesh=16,
                      background=background[:-1])
    with pytest.raises(ValueError, match="accelerations only"):
        accelerations(position, mass, 0.01, method="p3m", box=1.0, n_mesh=16,
                      background=background, return_potential=True)
    with pytest.raises(ValueError, match="background_group"):
        Gravity(softening=0.1, method="tree", background_group=0)
