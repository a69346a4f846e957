"""Known answers for the clump's neighbourhood record (spf.physics.GroupNeighbourhood), the remora
criterion and the stacked correlation (comparisons.drag.remoras), and the statistics behind the
run-length rules (comparisons.drag.stats)."""

import numpy as np
import pytest

from comparisons.drag import remoras, stats
from spf.integrator import run
from spf.particles import Box, Particles
from spf.physics import GroupNeighbourhood

CLUMP, MEDIUM = 1, 0
AUTOCORRELATION_RTOL = 0.15  # tau_int from 2e5 AR(1) samples: its standard error is ~3 %; 15 %
# still tells tau = 4.5 from a wrong estimator (e.g. 1/(1-phi) = 5 or (1+phi)/(1-phi) = 9)
UNIFORM_XI_TOLERANCE = 0.1  # stacked 1 + xi of a uniform medium: Poisson noise on ~1e4 pairs


def test_neighbourhood_record_against_direct_computation():
    """Ids within the radius, positions relative to the centre (minimum image through a face),
    and pair counts per bin, against a direct O(N^2) count."""
    rng = np.random.default_rng(3)
    box = 1.0
    clump = (np.array([0.02, 0.5, 0.5]) + 0.01 * rng.standard_normal((5, 3))) % box
    others = rng.random((400, 3))
    position = np.vstack([clump, others])
    velocity = np.zeros((405, 3))
    velocity[:5, 0] = 2.0
    group = np.r_[np.full(5, CLUMP), np.full(400, MEDIUM)].astype(np.int32)
    particles = Particles(position, velocity, np.ones(405), np.ones(405), group=group)
    bins = (0.0, 0.05, 0.1, 0.2)
    spec = GroupNeighbourhood(CLUMP, (0.0,), 0.15, bins)
    result = run(particles, Box((box,) * 3), [spec], t_end=1.0, n_steps=0, progress=False)
    record = result.records["neighbourhood"]
    centre = record["centre"][0]
    d = others - centre
    d -= np.round(d)
    r = np.linalg.norm(d, axis=1)
    ids, rel, _ = remoras.neighbours(record, 0)
    assert sorted(ids.tolist()) == sorted((np.flatnonzero(r < 0.15) + 5).tolist())
    np.testing.assert_allclose(np.linalg.norm(rel, axis=1), np.sort(r[r < 0.15])[
        np.argsort(np.argsort(np.linalg.norm(rel, axis=1)))], rtol=1e-12)
    pair = others[None, :, :] - clump[:, None, :]
    pair -= np.round(pair)
    expected, _ = np.histogram(np.linalg.norm(pair, axis=2), bins)
    np.testing.assert_array_equal(record["pair_counts"][0], expected)
    np.testing.assert_allclose(record["velocity"][0], [2.0, 0.0, 0.0])
    assert record["n_members"][0] == 5 and record["n_others"][0] == 400


def constructed_record(samples=21, speed=1.0, duration=1.0):
    """A clump moving along +x at ``speed`` and five hot particles, by hand (relative positions):
    10 co-moving at 0.2 (a remora); 11 at rest in the medium (flows past); 12 co-moving at 0.5
    (outside the residence radius 0.3); 13 inside but drifting back at 0.6 x speed; 14 co-moving
    at 0.25 except one sample at 0.35 (not resident)."""
    times = np.linspace(0.0, duration, samples)
    centre = np.column_stack([speed * times, np.full(samples, 0.5), np.full(samples, 0.5)])
    rows = []
    for k, t in enumerate(times):
        rel = {10: [0.0, 0.2, 0.0], 11: [0.3 - speed * t, 0.05, 0.0], 12: [0.0, 0.5, 0.0],
               13: [0.42 - 0.6 * speed * t, 0.0, 0.1],
               14: [0.0, 0.0, 0.35 if k == samples // 2 else 0.25]}
        ids = np.array(sorted(rel))
        rows.append((ids, np.array([rel[i] for i in ids])))
    offsets = np.concatenate([[0], np.cumsum([len(ids) for ids, _ in rows])])
    return {"time": times, "centre": centre % 10.0,
            "velocity": np.tile([speed, 0.0, 0.0], (samples, 1)), "offsets": offsets,
            "ids": np.concatenate([ids for ids, _ in rows]),
            "position": np.vstack([x for _, x in rows]),
            "relative_velocity": np.zeros((offsets[-1], 3))}


def test_remora_criterion_known_answer():
    record = constructed_record()
    window = remoras.remora_window(record, 10.0, travel=0.6)
    assert window is not None and window.travel >= 0.6
    assert window.last == 20 and window.first == 8  # 0.6 of travel: the last 12 of 20 steps
    count = remoras.count_remoras(record, 10.0, residence_radius=0.3, window=window,
                                  comoving_fraction=0.5)
    assert count.ids == (10,)
    ratios = dict(zip(count.candidate_ids.tolist(), count.comoving_ratio))
    assert ratios[10] == pytest.approx(0.0)
    assert ratios[13] == pytest.approx(0.6)  # resident, but moved 0.6 of the clump's travel
    assert 14 in ratios and not dict(zip(count.candidate_ids, count.resident))[14]


def test_remora_window_needs_the_travel_after_the_transient():
    record = constructed_record()
    assert remoras.remora_window(record, 10.0, travel=1.5) is None  # the clump moved 1.0
    assert remoras.remora_window(record, 10.0, travel=0.6, earliest_time=0.5) is None
    assert remoras.remora_window(record, 10.0, travel=0.4, earliest_time=0.5) is not None


def test_clump_path_unwraps_the_periodic_box():
    record = constructed_record(speed=3.0)
    record["centre"][:, 0] = (record["centre"][:, 0] + 8.5) % 10.0  # crosses the face x = 10
    path = remoras.clump_path(record, 10.0)
    assert path[-1, 0] == pytest.approx(3.0)


def _uniform_record(rng, samples, n_members=20, n_others=4000, shell=None):
    bins = np.linspace(0.02, 0.2, 19)
    counts = []
    for _ in range(samples):
        members = rng.random((n_members, 3))
        others = rng.random((n_others, 3))
        if shell is not None:
            direction = rng.standard_normal((n_members, 10, 3))
            direction /= np.linalg.norm(direction, axis=2)[..., None]
            others = np.vstack([others, (members[:, None, :] + shell * direction).reshape(-1, 3)
                                % 1.0])
        pair = others[None, :, :] - members[:, None, :]
        pair -= np.round(pair)
        counts.append(np.histogram(np.linalg.norm(pair, axis=2), bins)[0])
    return {"bins": bins, "pair_counts": np.array(counts),
            "n_members": np.full(samples, n_members),
            "n_others": np.full(samples, n_others + (0 if shell is None else 10 * n_members))}


def test_stacked_correlation_of_a_uniform_medium_is_one_with_a_fair_error():
    rng = np.random.default_rng(9)
    record = _uniform_record(rng, 10)
    corr = remoras.stacked_correlation(record, 1.0, remoras.Window(0, 9, 1.0))
    assert np.all(np.abs(corr.one_plus_xi - 1.0) < UNIFORM_XI_TOLERANCE)
    pulls = (corr.one_plus_xi - 1.0) / corr.error
    assert np.sqrt(np.mean(pulls ** 2)) < 3.0  # the block error is the size of the noise
    assert corr.samples == 10


def test_stacked_correlation_finds_a_shell():
    rng = np.random.default_rng(10)
    record = _uniform_record(rng, 10, shell=0.105)
    corr = remoras.stacked_correlation(record, 1.0, remoras.Window(0, 9, 1.0))
    peak = int(np.argmax(corr.one_plus_xi))
    assert record["bins"][peak] <= 0.105 < record["bins"][peak + 1]
    assert (corr.one_plus_xi[peak] - 1.0) / corr.error[peak] > 10.0


def test_integrated_autocorrelation_time_of_an_ar1_process():
    """AR(1) x_t = phi x_{t-1} + noise has rho(t) = phi^t, so tau_int = (1 + phi)/(2(1 - phi))."""
    rng = np.random.default_rng(1)
    phi, n = 0.8, 200_000
    noise = rng.standard_normal(n)
    x = np.empty(n)
    x[0] = noise[0]
    for t in range(1, n):
        x[t] = phi * x[t - 1] + noise[t]
    expected = (1 + phi) / (2 * (1 - phi))
    assert stats.integrated_autocorrelation_time(x) == pytest.approx(expected,
                                                                     rel=AUTOCORRELATION_RTOL)
    white = stats.integrated_autocorrelation_time(rng.standard_normal(20_000))
    assert white == pytest.approx(0.5, abs=0.05)
    assert np.isnan(stats.integrated_autocorrelation_time([1.0, 2.0]))


def test_block_error_and_realisation_statistics():
    mean, error = stats.block_mean_error(np.arange(100.0), blocks=10)
    block_means = np.arange(4.5, 100, 10)
    assert mean == 49.5 and error == pytest.approx(block_means.std(ddof=1) / np.sqrt(10))
    assert np.isnan(stats.block_mean_error([1.0], blocks=10)[1])
    relative, dof = stats.pooled_relative_scatter([[9.0, 10.0, 11.0], [5.0]])
    assert dof == 2 and relative == pytest.approx(0.1)
    assert stats.excess_scatter(0.13, 0.05) == pytest.approx(0.12)
    assert stats.excess_scatter(0.05, 0.13) == 0.0
    mean, error, n, scatter = stats.realisation_mean([9.0, 10.0, 11.0], [1.0, 1.0, 1.0], 0.2)
    assert (mean, n) == (10.0, 3) and scatter == pytest.approx(2.0)
    assert error == pytest.approx(2.0 / np.sqrt(3.0))
    a, a_err = stats.fit_power_law_coefficient([0.25, 1.0, 4.0], [4.0, 2.0, 1.0],
                                               [0.1, 0.1, 0.1], -0.5)
    assert a == pytest.approx(2.0) and a_err > 0
