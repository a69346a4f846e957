"""spf score's remora and shell rows for drag_decelerating (issue 25): spf's own neighbourhood
measurement made from a snapshot series and judged by spf's criterion (comparisons.drag
.remoras). Known answers: a series with K hot particles riding with the clump counts K remoras;
the same hot particles falling behind at 0.6 of the clump's travel (above the comoving fraction
0.5), or none at all, count 0; a series too sparse for the window measures none and fails the
window rule. A reduced series (score_drag_reduced) re-judges to the same rows."""

from types import SimpleNamespace

import numpy as np
import pytest

from comparisons.drag import remoras, setup
from comparisons.harness import score_drag, score_drag_reduced
from comparisons.harness.runner import resolve_params
from comparisons.scenes import drag_decelerating
from spf.particles import Box, Particles

RIDERS = 7  # hot particles placed to ride with the clump
SAMPLES = 100  # snapshots after t = 0: spf's neighbourhood cadence


def _series(p, samples=SAMPLES, lag=0.0, riders=RIDERS, seed=5):
    """(series, masks): the clump (GroupIDs 1) moving along x at V, hot particles at rest
    uniformly in the box except ``riders`` of them that keep fixed offsets from the clump,
    falling behind it by ``lag`` of its travel."""
    rng = np.random.default_rng(seed)
    n_hot, n_clump, length = setup.hot_particle_count(p), p.n_clump, p.box_mpc
    rho_hot = p.hot_density_gcc / setup.UNITS.density_g_cm3
    hot = rng.uniform(0.0, length, (n_hot, 3))
    ball = rng.normal(0.0, 0.003, (n_clump, 3))
    offsets = rng.uniform(-0.06, 0.06, (riders, 3))  # well inside 3 h_ij = 0.2 Mpc
    mass = np.concatenate([np.full(n_hot, rho_hot * length ** 3 / n_hot),
                           np.full(n_clump, p.clump_mass_msun / 1e10 / n_clump)])
    group = np.r_[np.zeros(n_hot), np.ones(n_clump)].astype(np.int32)
    series, masks = [], []
    for t in np.linspace(0.0, p.t_end, samples + 1):
        travel = p.velocity_kms * t
        centre = np.array([p.start_fraction * length + travel, 0.5 * length, 0.5 * length])
        position = np.vstack([hot, centre + ball])
        velocity = np.zeros((n_hot + n_clump, 3))
        velocity[n_hot:, 0] = p.velocity_kms
        position[:riders] = centre + offsets - [lag * travel, 0.0, 0.0]
        velocity[:riders, 0] = (1.0 - lag) * p.velocity_kms
        particles = Particles(position % length, velocity, mass, np.ones(n_hot + n_clump),
                              smoothing_length=np.full(n_hot + n_clump, 0.05),
                              density=np.full(n_hot + n_clump, rho_hot),
                              ids=np.arange(n_hot + n_clump) + 1, group=group)
        series.append(SimpleNamespace(time=float(t), particles=particles,
                                      box=Box((length,) * 3)))
        masks.append(group == setup.CLUMP)
    return series, masks


def _rows(p, series, masks, h_clump=0.036, h_hot=0.0985):
    record = score_drag.neighbourhood_record(series, masks, p)
    rows, remora = score_drag.remora_rows_for(record, p, h_clump, h_hot, claims=True)
    return {r.check: r for r in rows}, remora, record


@pytest.fixture(scope="module")
def p():
    return resolve_params(drag_decelerating, {})


def test_riders_are_counted_as_remoras(p):
    rows, remora, record = _rows(p, *_series(p))
    assert len(record["time"]) == SAMPLES  # one sample per snapshot after t = 0
    assert rows["remoras"].measured == RIDERS
    assert rows["remoras: sample interval / t_end"].measured == pytest.approx(1 / SAMPLES)
    assert rows["run length: samples in the remora window"].passed is True
    # the riders sit within 0.06 sqrt(3) Mpc of the centre: they make the stacked shell peak
    assert rows["correlation shell: 1 + xi at the peak"].measured > 1.0


def test_particles_falling_behind_or_absent_are_not_remoras(p):
    lagging, _, _ = _rows(p, *_series(p, lag=0.6))  # 0.6 of the clump's travel > 0.5
    assert lagging["remoras"].measured == 0
    assert lagging["run length: samples in the remora window"].passed is True
    none, _, _ = _rows(p, *_series(p, riders=0))
    assert none["remoras"].measured == 0


def test_a_series_too_sparse_for_the_window_measures_no_remoras(p):
    # 8 snapshots: the window (one residence diameter of travel, 0.4 Mpc) holds < 10 samples
    rows, remora, _ = _rows(p, *_series(p, samples=8))
    assert remora["window_samples"] < remoras.MIN_WINDOW_SAMPLES
    assert np.isnan(rows["remoras"].measured)
    assert rows["run length: samples in the remora window"].passed is False


def test_a_reduced_series_rejudges_to_the_same_rows(p, tmp_path):
    series, masks = _series(p)
    motion = [score_drag.clump_motion(s.particles, m, p.box_mpc) for s, m in zip(series, masks)]
    measured = {"time": np.array([s.time for s in series]),
                "centre": np.array([c for c, _, _ in motion]),
                "velocity": np.array([v for _, v, _ in motion]),
                "half_mass_radius": np.array([h for _, _, h in motion]),
                "h_clump": 0.036, "h_hot": 0.0985, "h_ij": 0.06725,
                "clump_density_end": series[-1].particles.density[masks[-1]],
                "neighbourhood": score_drag.neighbourhood_record(series, masks, p)}
    scene = drag_decelerating
    rows, _, _ = score_drag.judged_rows(scene, p, measured)
    code = {"name": "TestCode", "version": "0.1", "revision": "", "source": "the test"}
    path = tmp_path / "reduced.hdf5"
    score_drag_reduced.write_reduced(path, measured, p, code)
    again, summary = score_drag_reduced.score_reduced(path)
    assert [r.check for r in again] == [r.check for r in rows]
    for a, b in zip(rows, again):
        assert a.measured == pytest.approx(b.measured, rel=1e-6, nan_ok=True), a.check
    assert {r.check: r for r in again}["remoras"].measured == RIDERS
    assert summary["case"] == "TestCode 0.1"
    # what it keeps: the remora radius at every sample, the shell's reach at the last only
    every, last = score_drag_reduced.kept_radii(p, 0.036, 0.0985)
    assert every < last < setup.NEIGHBOURHOOD_RADIUS_MPC


def test_the_count_allows_the_start_s_cleared_sphere_and_no_more(p):
    full = setup.cost(p).particles

    def series(*counts):
        return [SimpleNamespace(particles=SimpleNamespace(n=n), label=f"s{k}")
                for k, n in enumerate(counts)]

    allowance = score_drag.cleared_allowance(p)
    assert 1 <= allowance < 10  # 0.3 hot particles expected in the 36 kpc sphere
    assert score_drag.count_problems(p, series(full - 1, full - 1)) == []  # glass seed 2
    assert score_drag.count_problems(p, series(full - allowance - 1))  # another n_hot
    assert score_drag.count_problems(p, series(full, full - 1))  # two runs mixed
