"""The drag mechanism's diagnostics (comparisons.drag.diagnostics) and the pinning rule
(comparisons.drag.mechanism) on inputs with known answers, before they describe any run."""

import numpy as np
import pytest

from comparisons.drag import cases, diagnostics, mechanism
from spf.integrator import run
from spf.particles import Box, Particles
from spf.physics import ConstantVelocity, GroupNeighbourhood, Gravity, Hydro

POISSON_SIGMAS = 4.0  # a uniform medium's n/n0 lies within 4 Poisson sigmas of 1 in every bin


def _record(offsets_per_sample, n_others, velocity=(1.0, 0.0, 0.0), fields=None):
    """A HotNeighbourhood result built by hand: one (k, 3) offset array per sample."""
    sizes = [len(x) for x in offsets_per_sample]
    record = {"offsets": np.concatenate([[0], np.cumsum(sizes)]).astype(np.int64),
              "offset": np.concatenate(offsets_per_sample),
              "time": np.arange(len(sizes), dtype=float),
              "velocity": np.tile(np.asarray(velocity, float), (len(sizes), 1)),
              "n_others": np.full(len(sizes), n_others),
              "ids": np.concatenate([np.arange(s) for s in sizes]).astype(np.int64)}
    total = record["offset"].shape[0]
    record.update({"h": np.ones(total), "n_neigh": np.full(total, 52.0),
                   **{kind: np.zeros((total, 3)) for kind in diagnostics.KINDS}})
    record.update(fields or {})
    return record


def _uniform(rng, n_box, radius, void=0.0):
    """Offsets within ``radius`` of the centre of a unit box holding n_box uniform points,
    with none inside ``void``."""
    x = rng.random((n_box, 3)) - 0.5
    r = np.linalg.norm(x, axis=1)
    return x[(r < radius) & (r >= void)]


BINS = np.concatenate([[0.0], np.linspace(0.01, 0.4, 40)])  # 0.01-wide bins


def test_a_uniform_medium_has_n_over_n0_of_one():
    rng = np.random.default_rng(11)
    samples = [_uniform(rng, 20000, 0.45) for _ in range(10)]
    profile = diagnostics.density_profile(_record(samples, 20000), range(10), BINS, 1.0)
    poisson = 1.0 / np.sqrt(profile.expected)
    assert np.all(np.abs(profile.n_over_n0 - 1.0) <= POISSON_SIGMAS * poisson)


@pytest.mark.parametrize("void", [0.083, 0.12, 0.2])
def test_a_sharp_void_is_found_within_half_a_bin(void):
    rng = np.random.default_rng(12)
    samples = [_uniform(rng, 20000, 0.45, void) for _ in range(10)]
    profile = diagnostics.density_profile(_record(samples, 20000), range(10), BINS, 1.0)
    edge, first = diagnostics.void_edge(profile)
    assert abs(edge - void) <= 0.5 * 0.01
    assert BINS[first - 1] <= edge < BINS[first + 1] and profile.n_over_n0[first] >= 0.5


def test_no_void_and_a_profile_that_never_rises():
    flat = diagnostics.DensityProfile(BINS, None, None, np.ones(len(BINS) - 1))
    assert diagnostics.void_edge(flat) == (0.5 * BINS[1], 0)
    empty = diagnostics.DensityProfile(BINS, None, None, np.zeros(len(BINS) - 1))
    edge, holding = diagnostics.void_edge(empty)
    assert np.isnan(edge) and holding == -1


def test_the_edge_state_reads_the_two_bins_about_the_edge():
    x = np.array([[0.045, 0, 0], [0.056, 0, 0], [0.066, 0, 0], [0.2, 0, 0]])
    record = _record([x], 100, fields={"h": np.array([1.0, 3.0, 7.0, 9.0]),
                                       "n_neigh": np.array([50.0, 70.0, 80.0, 52.0])})
    h, n, count = diagnostics.edge_state(record, [0], BINS, 6)  # bins [0.05, 0.06), [0.06, 0.07)
    assert (h, n, count) == (5.0, 75.0, 2)


def test_forces_by_kind_split_and_project_on_the_motion():
    """hydro = pressure + viscous exactly; only the component along the clump's motion counts;
    only the chosen ids, over every sample they appear in."""
    x = np.zeros((3, 3))
    hydro = np.array([[3.0, 5.0, 0.0], [1.0, 0.0, 0.0], [100.0, 0.0, 0.0]])
    viscous = np.array([[1.0, 0.0, 7.0], [-1.0, 0.0, 0.0], [0.0, 0.0, 0.0]])
    gravity = np.array([[-2.0, 0.0, 0.0], [-4.0, 0.0, 0.0], [0.0, 0.0, 0.0]])
    record = _record([x, x], 3, velocity=(2.0, 0.0, 0.0),
                     fields={"hydro": np.vstack([hydro, hydro]),
                             "viscous": np.vstack([viscous, viscous]),
                             "gravity": np.vstack([gravity, gravity])})
    f = diagnostics.forces_by_kind(record, [0, 1], ids=(0, 1))
    assert f["n"] == 4
    assert f["hydro"] == 2.0 and f["viscous"] == 0.0 and f["gravity"] == -3.0
    assert f["pressure"] == 2.0
    # particle 0 alone: pressure = hydro - viscous = 2 (a split taking hydro + viscous gives 4)
    one = diagnostics.forces_by_kind(record, [0], ids=(0,))
    assert one["pressure"] == 2.0 and one["viscous"] == 1.0
    assert one["pressure"] + one["viscous"] == one["hydro"]
    across = _record([x], 3, velocity=(0.0, 1.0, 0.0), fields={"hydro": hydro})
    assert diagnostics.forces_by_kind(across, [0], ids=(0,))["hydro"] == 5.0
    none = diagnostics.forces_by_kind(record, [0, 1], ids=())
    assert none["n"] == 0 and np.isnan(none["pressure"])


def test_the_measurement_records_what_the_engine_computed():
    """In a small run, HotNeighbourhood holds the particles GroupNeighbourhood finds, with the
    engine's own h, neighbour count and accelerations by kind (hydro = pressure + viscous)."""
    rng = np.random.default_rng(3)
    n_hot, n_clump = 1500, 40
    position = np.vstack([rng.random((n_hot, 3)), 0.5 + 0.02 * rng.standard_normal((n_clump, 3))])
    group = np.r_[np.zeros(n_hot), np.ones(n_clump)].astype(np.int32)
    particles = Particles(position % 1.0, np.zeros((n_hot + n_clump, 3)),
                          np.full(n_hot + n_clump, 1.0 / n_hot),
                          np.r_[np.full(n_hot, 1.0), np.full(n_clump, 1e-3)], group=group)
    times = (0.02, 0.05)  # the last at t_end: the final state
    physics = [Hydro(h_min=0.01, split_viscosity=True),
               Gravity(softening=0.02, method="p3m", softening_kernel="spline", G=0.01,
                       options={"n_mesh": 16}, background_group=0),
               ConstantVelocity(1, (1.0, 0.0, 0.0)),
               GroupNeighbourhood(1, times, 0.3, (0.01, 0.1, 0.3)),
               diagnostics.HotNeighbourhood(1, times, 0.3)]
    result = run(particles, Box((1.0, 1.0, 1.0)), physics, t_end=0.05, n_steps=10,
                 progress=False)
    hot, neighbourhood = result.records["hot_neighbourhood"], result.records["neighbourhood"]
    assert len(hot["time"]) == 2
    for k in range(2):
        s = diagnostics.sample(hot, k)
        start, end = neighbourhood["offsets"][k], neighbourhood["offsets"][k + 1]
        assert np.array_equal(np.sort(hot["ids"][s]), np.sort(neighbourhood["ids"][start:end]))
    assert np.all(hot["h"] >= 0.01) and np.all(hot["n_neigh"] >= 1)
    assert np.any(hot["viscous"] != 0.0) and np.any(hot["gravity"] != 0.0)
    # the last sample's accelerations are the final state's
    last = diagnostics.sample(hot, 1)
    final = result.particles
    order = np.argsort(final.ids)
    index = order[np.searchsorted(final.ids[order], hot["ids"][last])]
    assert np.allclose(hot["h"][last], final.smoothing_length[index])


def test_the_measurement_says_what_it_lacks():
    particles = Particles(np.random.default_rng(1).random((200, 3)), np.zeros((200, 3)),
                          np.full(200, 0.005), np.ones(200),
                          group=np.r_[np.zeros(195), np.ones(5)].astype(np.int32))
    with pytest.raises(ValueError, match="viscous_acceleration.*split_viscosity"):
        run(particles, Box((1.0, 1.0, 1.0)),
            [Hydro(), diagnostics.HotNeighbourhood(1, (0.0,), 0.3)], t_end=0.01, n_steps=2,
            progress=False)


@pytest.mark.parametrize("ratio, error, expected", [
    (1.01, 0.03, "pinned"),            # consistent with 1, 8 standard errors from 1.26
    (1.25, 0.03, "follows the mean"),  # the converse
    (1.13, 0.1, "undecided"),          # consistent with both
    (0.7, 0.03, "undecided"),          # consistent with neither
    (1.0, float("nan"), "undecided"),  # no realisation scatter: nothing to decide with
])
def test_the_pinning_rule(ratio, error, expected):
    assert mechanism.pinning(ratio, error, nominal=1.26) == expected


def _found(**settings):
    """measure()'s dict for hand-set settings: {label: {quantity: (value, error)}}."""
    out = {}
    for label, values in settings.items():
        out[label] = {"K/H": values.get("K/H", (1.35, 0.05)), "S": values.get("S", (1.0, 0.02)),
                      "edge arithmetic": values.get("edge", (60.0, 1.0)),
                      "E": values.get("E", (1.0, 0.02)),
                      "pinning": "pinned"}
    return out


def test_the_floor_rule():
    floor = mechanism.FLOOR_SETTING
    sets_edge = _found(defaults={}, **{floor: {"edge": (30.0, 1.0)}})
    assert mechanism.floor_rule(sets_edge)[:2] == ("the floor sets the edge",
                                                   "lowering the floor does not restore the "
                                                   "spread")
    unmoved = _found(defaults={}, **{floor: {"edge": (61.0, 1.0), "K/H": (2.3, 0.2)}})
    assert mechanism.floor_rule(unmoved)[:2] == ("the floor does not set the edge",
                                                 "lowering the floor restores the spread")
    between = _found(defaults={}, **{floor: {"edge": (45.0, 1.0)}})
    assert mechanism.floor_rule(between)[0] == "undecided"
    assert mechanism.floor_rule(_found(defaults={})) is None


def test_the_clump_floor_rule():
    clump = mechanism.CLUMP_FLOOR_SETTING
    defaults = {"E": (1.0, 0.01)}
    apart = _found(defaults=defaults, **{clump: {"E": (1.1, 0.02), "K/H": (2.3, 0.2)}})
    assert mechanism.clump_floor_rule(apart)[:2] == (
        "the edges separate when the floors differ",
        "lowering the clump's floor restores the spread")
    together = _found(defaults=defaults, **{clump: {"E": (1.02, 0.02), "edge": (61.0, 1.0)}})
    verdicts = mechanism.clump_floor_rule(together)
    assert verdicts[:2] == ("the edges stay together",
                            "lowering the clump's floor does not restore the spread")
    assert verdicts[3] == pytest.approx(61.0 / 60.0)
    assert mechanism.clump_floor_rule(_found(defaults=defaults)) is None
    # one realisation with an edge: no standard error, so nothing to decide with
    alone = _found(defaults=defaults, **{clump: {"E": (1.03, float("nan")),
                                                 "K/H": (1.4, float("nan"))}})
    assert mechanism.clump_floor_rule(alone)[:2] == (
        "undecided", "the spread: undecided (a standard error is missing)")


def test_the_clump_floor_setting_keeps_the_medium_floor():
    from comparisons.drag import cases, setup
    from comparisons.scenes import drag_fixed

    p = drag_fixed.Params(**cases.CLUMP_FLOOR_SETTING)
    default = drag_fixed.Params()
    assert setup.medium_h_floor(p) == setup.medium_h_floor(default)
    assert p.h_min_kpc == 0.5 * default.h_min_kpc
    assert p.clear_radius_kpc == default.clear_radius_kpc
    hydro = setup.hydro(p)
    assert hydro.h_min == 0.5 * setup.hydro(default).h_min
    assert dict(hydro.h_min_groups) == {setup.MEDIUM: setup.medium_h_floor(default)}


@pytest.mark.parametrize("limit", cases.MECHANISM_H_CHANGE_LIMITS)
def test_the_lag_rule(limit):
    lag = mechanism.LAG_SETTINGS[limit]
    restored = _found(defaults={}, **{lag: {"S": (1.2, 0.03)}})
    assert mechanism.lag_rule(restored, limit) == "supported"
    assert mechanism.lag_rule(_found(defaults={}, **{lag: {}}), limit) == "not supported"
    assert mechanism.lag_rule(_found(**{lag: {}}), limit) is None
    other = [x for x in cases.MECHANISM_H_CHANGE_LIMITS if x != limit][0]
    assert mechanism.lag_rule(restored, other) is None


@pytest.mark.parametrize("kernel", ["cubic_spline", "cubic_spline_tc92", "wendland_c2"])
@pytest.mark.parametrize("symmetrisation", ["kernel", "arithmetic", "geometric", "harmonic"])
def test_a_hot_particle_at_its_rim_feels_the_clump_inside_2_h_clump_in_every_mean(
        symmetrisation, kernel):
    """docs/mechanism_plan.md ("Why the pinning can be exact"), with the engine's own pair
    kernel: a hot particle whose h holds the clump particle at its kernel's rim (2 h_i = r)
    interacts with it exactly when r < 2 h_c, whatever the mean of h."""
    from spf.kernels import KERNELS
    from spf.symmetrisation import SYMMETRISATIONS, pair_dwdr

    h_c = 36.0
    for r in np.linspace(2.5, 140.5, 70):  # steps of 2 kpc, never exactly 2 h_c = 72
        force = pair_dwdr(r, 0.5 * r, h_c, SYMMETRISATIONS[symmetrisation], KERNELS[kernel])
        assert (force != 0.0) == (r < 2.0 * h_c), r
