"""The gravity verification scenes (issue 4): every quick case passes its checks through the runner;
the full-size cases are marked slow. Plus the two facts the scenes rest on: the Plummer sampler is
in virial equilibrium, and spf's KDK and REBOUND's DKD leapfrog are the same map once REBOUND
starts half a step later.
"""
from __future__ import annotations

import numpy as np
import pytest

from comparisons.scenes import gravity_forces, gravity_orbits, gravity_periodic
from comparisons.harness.runner import SceneError, resolve_params, run_scene
from comparisons.harness.verify import cases
from reference.rebound_adapter import softened_total_energy
from spf.integrator import run
from spf.physics import Gravity

SCENES = (gravity_forces, gravity_periodic, gravity_orbits)

# 2T/|W| of an N = 2e4 sphere scatters by ~1/sqrt(N) ~ 0.7 %; truncation and softening move it by
# ~1 % (measured 0.999 and 1.000 at eps = 0.05, 0.990 at eps = 0.001, seeds 4 and 5); 3 % covers
# both and still fails a sampler whose speeds are off by 2 %.
VIRIAL_TOLERANCE = 0.03
# Same map, different rounding: 40 steps of a 50-body system cannot amplify 1e-16 beyond ~1e-14
# (measured 9e-16); from the same start, KDK and DKD part by O(dt^2) (measured 4e-5).
CONJUGATE_TOLERANCE = 1e-12
SAME_START_FLOOR = 1e-7


def _cases(tier):
    return [pytest.param(scene, case, overrides, id=f"{scene.NAME}-{case}")
            for scene in SCENES for case, overrides in cases(scene, tier).items()]


def _assert_passes(scene, case, overrides, out_dir):
    _, checks, summary = run_scene(scene, overrides, out_dir, case=case, write_snapshots=False)
    failed = [f"{c.check}: {c.measured:.3g} vs {c.tolerance:.3g}" for c in checks if c.judged and not c.passed]
    assert not failed, failed
    assert any(c.kind != "info" for c in checks)
    assert (out_dir / summary["figure"]).exists()


@pytest.mark.parametrize("scene, case, overrides", _cases("quick"))
def test_quick_case_passes(scene, case, overrides, tmp_path):
    _assert_passes(scene, case, overrides, tmp_path)


@pytest.mark.slow
@pytest.mark.parametrize("scene, case, overrides", _cases("full"))
def test_full_case_passes(scene, case, overrides, tmp_path):
    _assert_passes(scene, case, overrides, tmp_path)


def test_force_scenes_take_no_step():
    particles, box, _ = gravity_forces.initial_conditions(gravity_forces.Params(n_particles=50))
    result = run(particles, box, [Gravity(0.05)], 0.0, n_steps=0)
    assert result.steps == 0 and result.time == 0.0
    np.testing.assert_array_equal(result.particles.position, particles.position)


def test_unknown_model_is_a_scene_error():
    with pytest.raises(SceneError, match="unknown model"):
        resolve_params(gravity_forces, {"model": "king"})
    with pytest.raises(SceneError, match="unknown distribution"):
        resolve_params(gravity_periodic, {"distribution": "lattice"})


def test_plummer_sampler_is_in_virial_equilibrium():
    position, velocity, mass = gravity_forces.sphere("plummer", 20_000, seed=4, velocities=True)
    from spf.gravity import accelerations

    _, potential = accelerations(position, mass, gravity_forces.PLUMMER_SOFTENING, method="tree",
                                 return_potential=True)
    kinetic = 0.5 * np.sum(mass * np.sum(velocity ** 2, axis=1))
    binding = -0.5 * np.sum(mass * potential)
    assert 2.0 * kinetic / binding == pytest.approx(1.0, abs=VIRIAL_TOLERANCE)


def test_kdk_matches_rebound_dkd_from_the_conjugate_start():
    p = gravity_orbits.Params(n_particles=50, crossing_times=0.1)
    particles, box, _ = gravity_orbits.initial_conditions(p)
    steps = 40
    result = run(particles, box, [Gravity(p.softening)], steps * p.dt,
                 **gravity_orbits.run_options(p))
    start = gravity_orbits.conjugate_start(particles.position, particles.velocity,
                                           particles.mass, p)
    [(x, v)] = gravity_orbits.rebound_leapfrog_states(*start, particles.mass, p, [steps])
    [(x_same, _)] = gravity_orbits.rebound_leapfrog_states(particles.position, particles.velocity,
                                                           particles.mass, p, [steps])
    assert result.steps == steps
    assert gravity_orbits.rms_difference(result.particles.position, x - 0.5 * p.dt * v) \
        <= CONJUGATE_TOLERANCE
    # the conjugation is what makes them agree: from the same start they differ at O(dt^2)
    assert gravity_orbits.rms_difference(result.particles.position, x_same) >= SAME_START_FLOOR
    # and energy is what both conserve
    e0 = softened_total_energy(particles.position, particles.velocity, particles.mass,
                               p.softening)
    e1 = softened_total_energy(result.particles.position, result.particles.velocity,
                               particles.mass, p.softening)
    assert abs(e1 / e0 - 1.0) <= gravity_orbits.ENERGY_TOLERANCE
