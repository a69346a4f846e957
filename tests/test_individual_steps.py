"""Individual time steps (spf.time_bins, spf.individual, spf.hydro_active) against known answers
and against the global step.

- bins from a desired step: power-of-two fractions of the segment, floor and ceiling cases;
- the limiter: after limiting, no starting particle's bin is more than LIMITER_BINS (4x) above
  any neighbour's, and the bins are the largest that satisfy this (against a brute-force fixed
  point); a mid-step particle is woken when a neighbour's step drops, and its step is then
  exactly the KDK step of the shortened length;
- the active-subset hydro gives the active rows of the full evaluation bit for bit;
- synchronisation: every particle at every output and at t_end, each time reached exactly;
- with every particle in one bin the scheme is the global step to round-off;
- conservation on the Sedov scene, and Sod and Sedov errors against the global-step runs
  within the scenes' own stated allowances.
"""

import functools
from types import SimpleNamespace

import numpy as np
import pytest

from comparisons.common.engine_options import HydroOptions, step_options
from comparisons.common.parameters import problems
from comparisons.common.peer_rule import peer_bound
from comparisons.harness.runner import run_scene
from comparisons.scenes import sedov, sod
from spf import individual
from spf.integrator import State, _compute_forces, _start, run
from spf.neighbours import kernel_lengths, neighbour_list
from spf.particles import Box, Particles
from spf.physics import Conservation, ConstantVelocity, Damping, Hydro
from spf.time_bins import (LIMITER_BINS, LIMITER_FACTOR, MAX_BIN, alignment_cap,
                           bins_from_limits, floor_log2, limited_bins, step_length, wake_ups)

TICKS = 1 << MAX_BIN
# Bin arithmetic is exact (ldexp); a limit one ulp either side of a power of two must land on
# the right side of it.
ONE_ULP = np.finfo(float).eps
# Every particle in one bin: the same kicks, drifts and forces as the global step; only the
# time is summed differently (the tick's time T k / 2^40 against t += dt), an ulp or so per
# step, which the forces carry along: ~1e-16 per step over the 16 steps here (measured 4e-16).
ONE_BIN_ROUND_OFF = 1e-13
# Net momentum with individual steps: a pair's forces act on its two particles over steps of
# different lengths, so the net impulse is an integration error O(dt^2) like the KDK energy
# error, not round-off; held to a tenth of the Sedov scene's 1 % energy budget (measured
# 4.7e-5 at 16^3).
INDIVIDUAL_MOMENTUM_TOLERANCE = 0.1 * sedov.ENERGY_TOLERANCE
# A few floating-point operations on values of order one (a kick, a drift, an exp): their
# results agree with the hand formula to a few ulps, 1e-14 leaves ~50 (the same arithmetic in
# another order, not another formula).
FEW_OPERATIONS = 1e-14
# The continuity prediction is one multiply and one exp per particle, in the test's order: an
# ulp or so (2.2e-16) of disagreement at most.
ONE_OPERATION = 1e-15
# A held group's mass-weighted mean velocity against its target of order 0.1: the constraint
# sets it exactly, then a sum over the group's members adds an ulp per member.
HELD_CENTRE_ROUND_OFF = 1e-15
# The same pairs summed in another order (a substep's rows come from neighbours.row_pairs, the
# global step's from the full list): each sum of ~60 terms of either sign moves by a few ulps
# of its largest term; held to 1e-14 of the quantity's largest value (measured 4e-16).
PAIR_ORDER_ROUND_OFF = 1e-14


def _same_to_pair_order(a, b):
    """a and b equal but for the order of the pair sums (PAIR_ORDER_ROUND_OFF)."""
    scale = float(np.max(np.abs(b))) if np.size(b) else 0.0
    return np.allclose(a, b, rtol=0.0, atol=PAIR_ORDER_ROUND_OFF * scale)


# ------------------------------------------------------------------------------- bin arithmetic
@pytest.mark.parametrize("segment", [1.0, 0.3, 7.25e-4])
def test_bins_from_limits_floor_and_ceiling(segment):
    k = np.array([0, 1, 5, 17, 39])
    exact = segment * np.ldexp(1.0, -k)  # T / 2^k: exactly a bin's step
    limits = np.concatenate([
        exact,                                # exactly a step: that bin (the ceiling case)
        exact * (1.0 - ONE_ULP),              # one ulp short: the next bin down (floor)
        exact * 1.999,                        # below the next power of two up: the same bin
        [2.0 * segment, np.inf],              # longer than the segment: the cap
        [0.5 * segment * 2.0 ** -MAX_BIN],    # below one tick: no bin (-1)
    ])
    bins = bins_from_limits(limits, segment, MAX_BIN)
    expected = np.concatenate([MAX_BIN - k, MAX_BIN - k - 1, MAX_BIN - k, [MAX_BIN, MAX_BIN],
                               [-1]])
    assert bins.tolist() == expected.tolist()
    held = bins >= 0
    steps = step_length(segment, bins[held])
    assert np.all(steps <= limits[held])  # a step never exceeds its limit ...
    # ... and is more than half of it (or the segment itself)
    assert np.all((steps > 0.5 * limits[held]) | (bins[held] == MAX_BIN))


def test_bins_from_limits_respects_a_lower_cap_and_random_limits():
    segment = 0.37
    assert bins_from_limits([segment], segment, 12).tolist() == [12]
    rng = np.random.default_rng(4)
    limits = segment * 10.0 ** rng.uniform(-11, 0, 5000)
    bins = bins_from_limits(limits, segment, MAX_BIN)
    steps = step_length(segment, bins)
    assert np.all(steps <= limits) and np.all(2.0 * steps > limits)


def test_alignment_and_floor_log2():
    assert alignment_cap(0) == MAX_BIN  # the segment's start admits every bin
    assert alignment_cap(12) == 2  # 12 = 3 x 4
    assert alignment_cap(1) == 0
    assert alignment_cap(1 << 39) == 39
    assert alignment_cap(3 << 20, cap=10) == 10
    assert floor_log2(np.array([1, 2, 3, 4, 6, 1 << 40], dtype=np.int64)).tolist() == \
        [0, 1, 1, 2, 2, 40]


# ------------------------------------------------------------------------------------ limiter
def _chain(n, spacing=1.0, h=0.6):
    """Particles on a line, each reaching only its nearest neighbours (2h = 1.2 spacing)."""
    position = np.zeros((n, 3))
    position[:, 0] = spacing * np.arange(n)
    box = Box(None, periodic=False)
    offsets, index, _, _ = neighbour_list(position, np.full(n, 2.0 * h), box)
    return position, np.full(n, h), offsets, index, kernel_lengths(box)


def test_limiter_known_answer_on_a_chain():
    position, h, offsets, index, lengths = _chain(7)
    bins = np.array([40, 40, 40, 0, 40, 40, 3], dtype=np.int64)
    starting = np.arange(7)
    limited_bins(starting, np.ones(7, bool), bins, offsets, index, position, h, lengths,
                 LIMITER_BINS, MAX_BIN)
    # particle 3 wants bin 0: its neighbours at most 2, theirs 4, ...; 6 wants 3 itself
    assert bins.tolist() == [6, 4, 2, 0, 2, 4, 3]


def test_limiter_holds_a_mid_step_neighbour_fixed():
    position, h, offsets, index, lengths = _chain(4)
    bins = np.array([40, 40, 5, 40], dtype=np.int64)  # particle 2 is in the middle of a step
    starting = np.array([0, 1, 3])
    mask = np.array([True, True, False, True])
    limited_bins(starting, mask, bins, offsets, index, position, h, lengths, LIMITER_BINS,
                 MAX_BIN)
    assert bins.tolist() == [9, 7, 5, 7]


def _brute_force_limit(bins, starting_mask, pairs):
    """The largest bins <= the desired ones with b_i <= b_j + LIMITER_BINS for every pair of a
    starting i: repeat the constraint until nothing changes (a fixed point, O(N^2) passes)."""
    bins = bins.copy()
    changed = True
    while changed:
        changed = False
        for i, j in pairs:
            if starting_mask[i] and bins[i] > bins[j] + LIMITER_BINS:
                bins[i] = bins[j] + LIMITER_BINS
                changed = True
    return bins


@pytest.mark.parametrize("seed", range(4))
def test_limiter_bins_are_the_largest_within_4x_of_every_neighbour(seed):
    rng = np.random.default_rng(seed)
    n = 300
    position = rng.random((n, 3))
    h = rng.uniform(0.04, 0.12, n)  # a 3x spread: r < 2 max(h_i, h_j) is not symmetric in h
    box = Box((1.0, 1.0, 1.0))
    offsets, index, _, _ = neighbour_list(position, 2.0 * h, box)
    lengths = kernel_lengths(box)
    desired = rng.integers(10, MAX_BIN + 1, n)
    desired[rng.choice(n, 5, replace=False)] = 0  # a few particles hit by a shock
    starting_mask = rng.random(n) < 0.7
    bins = desired.copy()
    # the mid-step ones already satisfy the limiter among themselves (as the scheme keeps them)
    mid = np.flatnonzero(~starting_mask)
    pairs = [(i, int(j)) for i in range(n) for j in index[offsets[i]:offsets[i + 1]]
             if np.linalg.norm((position[i] - position[j] + 0.5) % 1.0 - 0.5)
             < 2.0 * max(h[i], h[j])]
    everyone = np.ones(n, bool)
    bins[mid] = _brute_force_limit(desired, everyone, pairs)[mid]
    expected = _brute_force_limit(bins, starting_mask, pairs)
    limited = bins.copy()
    limited_bins(np.flatnonzero(starting_mask), starting_mask, limited, offsets, index,
                 position, h, lengths, LIMITER_BINS, MAX_BIN)
    assert np.all(limited <= bins)
    for i, j in pairs:
        if starting_mask[i]:
            assert limited[i] <= limited[j] + LIMITER_BINS, (i, j, limited[i], limited[j])
    assert limited.tolist() == expected.tolist()  # the largest such bins, not just any


def test_wake_up_when_a_neighbour_drops():
    """A particle in the middle of a long step whose neighbour starts a step more than 4x
    shorter ends when that neighbour's step ends; a far particle, and a neighbour within 4x,
    keep their steps."""
    position, h, offsets, index, lengths = _chain(5)
    tick = 3 << 20  # the current tick
    # 0: mid-step, bin 30, 1: starting now with bin 20, 2: mid-step bin 22 (4x of 20: kept),
    # 3: mid-step bin 30 but only 2's neighbour, 4: mid-step bin 30, far
    bins = np.array([30, 20, 22, 30, 30], dtype=np.int64)
    ti_begin = np.array([0, tick, 1 << 22, 0, 0], dtype=np.int64)
    ti_end = ti_begin + (np.int64(1) << bins)
    ti_end[1] = tick + (1 << 20)
    new_end = ti_end.copy()
    woken = wake_ups(np.array([1]), bins, ti_begin, ti_end, tick, offsets, index, position, h,
                     lengths, LIMITER_FACTOR, new_end)
    assert woken == 1
    assert new_end.tolist() == [tick + (1 << 20), *ti_end[1:].tolist()]


def test_a_woken_step_is_the_kdk_step_of_its_new_length():
    """The wake-up takes back the part of the first half-kick beyond the new end and corrects
    the drift made with it: v, x and u are those of a KDK step of the shortened length."""
    segment = 0.8
    n = 2
    x0 = np.array([[0.1, 0.2, 0.3], [0.6, 0.6, 0.6]])
    v0 = np.array([[1.0, -2.0, 0.5], [0.0, 0.0, 0.0]])
    a0 = np.array([[3.0, 1.0, -4.0], [0.0, 0.0, 0.0]])
    u0, dudt0 = np.array([2.0, 1.0]), np.array([-1.5, 0.0])
    begin, old_end, now, new_end = 0, 1 << 30, 1 << 28, (1 << 28) + (1 << 26)
    old = segment * np.ldexp(float(old_end - begin), -MAX_BIN)
    new = segment * np.ldexp(float(new_end - begin), -MAX_BIN)
    elapsed = segment * np.ldexp(float(now - begin), -MAX_BIN)
    v_half = v0 + 0.5 * old * a0  # as the first half-kick of the long step left it
    particles = Particles((x0 + elapsed * v_half) % 1.0, v_half.copy(), np.ones(n),
                          u0 + 0.5 * old * dudt0, smoothing_length=np.full(n, 0.01))
    state = State(particles=particles, box=Box((1.0, 1.0, 1.0)), acceleration=a0, dudt=dudt0)
    state.time_bins.update(tick=now, segment_length=segment)
    state.per_particle.update(ti_begin=np.array([begin, now]), ti_end=np.array([old_end, now + 4]),
                              time_bin=np.array([30, 2]))
    # particle 1 starts a step of (new_end - now) ticks beside 0
    state.particles.position[1] = state.particles.position[0] + [0.005, 0.0, 0.0]
    state.per_particle["time_bin"][1] = 26
    state.per_particle["ti_end"][1] = new_end
    terms = SimpleNamespace(adiabatic=True, constraints=[])
    offsets = np.array([0, 1, 2])
    index = np.array([1, 0])
    assert individual._wake(state, terms, np.array([1]), (offsets, index),
                            kernel_lengths(state.box)) == 1
    assert state.per_particle["ti_end"][0] == new_end
    expected_v = v0[0] + 0.5 * new * a0[0]
    np.testing.assert_allclose(state.particles.velocity[0], expected_v, rtol=FEW_OPERATIONS)
    np.testing.assert_allclose(state.particles.position[0], (x0[0] + elapsed * expected_v) % 1.0,
                               rtol=FEW_OPERATIONS)
    assert state.particles.internal_energy[0] == pytest.approx(u0[0] + 0.5 * new * dudt0[0],
                                                               rel=1e-14)
    assert state.per_particle["time_bin"][0] == floor_log2(np.array([new_end - begin]))[0]


# ---------------------------------------------------------------- active-subset hydro (exact)
def _noisy_box(n=800, seed=2):
    rng = np.random.default_rng(seed)
    return Particles(rng.random((n, 3)), 0.3 * rng.standard_normal((n, 3)), np.full(n, 1.0 / n),
                     rng.uniform(0.5, 1.5, n))


@pytest.mark.parametrize("options", [{}, {"equations": "grad_h"}, {"balsara": True},
                                     {"smoothing": "exact"}])
def test_active_subset_forces_equal_the_full_evaluation_on_active_rows(options):
    """At the same positions, velocities, energies and h, the subset evaluation's active rows
    are the full evaluation's but for the order of the pair sums (the same loops over the same
    pairs; the inactive neighbours carry the density and factors the full evaluation gives
    them), and the inactive rows keep their previous forces."""
    box = Box((1.0, 1.0, 1.0))
    physics = [Hydro(**options)]
    n_sph = physics[0].n_sph

    def started():
        state, terms = _start(_noisy_box(), box, physics)
        # N_neigh = N_SPH makes hydra's h update the identity (s = 1, a = 0.4: h (0.6 + 0.4)),
        # so both evaluations below see the same h everywhere
        state.per_particle["n_neigh"][:] = n_sph
        terms.forces[0].start_individual(state)
        return state, terms

    full, full_terms = started()
    _compute_forces(full, full_terms.forces, full.particles.velocity,  # the global step's
                    full.particles.internal_energy)
    full_terms.forces[0].start_individual(full)  # div v at the new h
    state, terms = started()
    p = state.particles
    active = np.sort(np.random.default_rng(0).choice(p.n, p.n // 3, replace=False))
    inactive = np.setdiff1d(np.arange(p.n), active)
    kept_acceleration, kept_dudt = state.acceleration.copy(), state.dudt.copy()
    individual._active_forces(state, terms.forces, p.velocity, p.internal_energy, active)
    assert np.array_equal(p.smoothing_length, full.particles.smoothing_length)
    assert _same_to_pair_order(state.acceleration[active], full.acceleration[active])
    assert _same_to_pair_order(state.dudt[active], full.dudt[active])
    assert _same_to_pair_order(p.density[active], full.particles.density[active])
    assert np.array_equal(state.per_particle["n_neigh"][active],
                          full.per_particle["n_neigh"][active])  # a count: exact
    for key in ("signal_speed", "hydro_dudt", "div_v"):
        assert _same_to_pair_order(state.per_particle[key][active],
                                   full.per_particle[key][active]), key
    assert np.array_equal(state.acceleration[inactive], kept_acceleration[inactive])
    assert np.array_equal(state.dudt[inactive], kept_dudt[inactive])


# An SPH velocity divergence of a linear field on a lattice more than 3h inside its surface:
# the kernel sum's discreteness error only (Monaghan 1992 sec. 2), measured 0.66 % for 52
# neighbours; 2 % keeps it a test of the sign, the 1/rho_i and the factor 3.
LATTICE_DIVERGENCE = 2e-2


def test_inactive_densities_follow_the_continuity_equation():
    """An open lattice in homologous expansion v = H (x - c): its interior div v is 3H, and an
    inactive particle's pressure is taken at rho_j exp(-(div v)_j (t - t_j)), its stored
    density left as evaluated."""
    n_side = 12
    grid = (np.arange(n_side) + 0.5) / n_side
    position = np.stack(np.meshgrid(grid, grid, grid, indexing="ij"), -1).reshape(-1, 3)
    hubble = 2.0
    velocity = hubble * (position - 0.5)
    n = len(position)
    # rho ~ 8 so that a lost 1/rho_i in div v shows
    particles = Particles(position, velocity, np.full(n, 8.0 / n), np.full(n, 1.0))
    box = Box(None, periodic=False)
    spec = Hydro(n_sph=52)
    state, terms = _start(particles, box, [spec])
    terms.forces[0].start_individual(state)
    p = state.particles
    interior = np.all(np.abs(p.position - 0.5) < 0.5 - 3.0 * p.smoothing_length[:, None], axis=1)
    assert interior.sum() >= 27
    div_v = state.per_particle["div_v"]
    np.testing.assert_allclose(div_v[interior], 3.0 * hubble, rtol=LATTICE_DIVERGENCE)
    active = np.flatnonzero(interior)[::2]
    inactive = np.setdiff1d(np.arange(n), active)
    stored = p.density.copy()
    since = np.full(n, 0.01)
    state.since_force = since
    individual._active_forces(state, terms.forces, p.velocity, p.internal_energy, active)
    assert np.array_equal(p.density[inactive], stored[inactive])
    expected = (spec.gamma - 1.0) * stored * np.exp(-div_v * since) * p.internal_energy
    np.testing.assert_allclose(p.pressure[inactive], expected[inactive], rtol=ONE_OPERATION)
    assert np.all(p.pressure[inactive][interior[inactive]]
                  < (spec.gamma - 1.0) * stored[inactive][interior[inactive]])  # expanding


# ------------------------------------------------------------------------- runs of the engine
def _blast(n_side=12, seed=1, hot=16):
    """A small point blast: a jittered lattice in the periodic unit box at u = 1e-4 with unit
    energy in the ``hot`` particles nearest the centre: the steps span ~10 bins."""
    rng = np.random.default_rng(seed)
    grid = (np.arange(n_side) + 0.5) / n_side
    position = np.stack(np.meshgrid(grid, grid, grid, indexing="ij"), -1).reshape(-1, 3)
    position = (position + rng.uniform(-0.15, 0.15, position.shape) / n_side) % 1.0
    n = len(position)
    u = np.full(n, 1e-4)
    nearest = np.argsort(np.linalg.norm(position - 0.5, axis=1))[:hot]
    u[nearest] += n / hot  # E = 1 with m = 1/n
    return Particles(position, np.zeros((n, 3)), np.full(n, 1.0 / n), u)


BOX = Box((1.0, 1.0, 1.0))


def _fields(particles):
    return {name: getattr(particles, name) for name in
            ("position", "velocity", "internal_energy", "density", "smoothing_length")}


def test_every_particle_is_synchronised_at_every_output_and_at_the_end():
    outputs = []

    def on_output(state):
        pp = state.per_particle
        outputs.append((state.time, state.synchronised, state.time_bins.get("tick"),
                        bool(np.all(pp["ti_end"] == state.time_bins.get("tick")))))

    t_end, output_times = 0.03, (0.0041, 0.0123)  # not binary fractions of one another
    result = run(_blast(), BOX, [Hydro(), Conservation()], t_end, output_times=output_times,
                 on_output=on_output, progress=False, time_stepping="individual")
    assert result.time == t_end  # exactly
    assert [t for t, *_ in outputs] == [0.0, *output_times, t_end]  # each time exactly
    for t, synchronised, tick, all_end in outputs[1:]:
        assert synchronised and tick == TICKS and all_end, t
    # the steps did differ: fewer updates than a particle per substep, and wake-ups happened
    assert result.particle_updates < result.steps * result.particles.n
    assert result.woken > 0
    # the energy record holds the synchronised states only, the outputs among them
    recorded = result.records["conservation"]["time"]
    assert set(outputs_t for outputs_t, *_ in outputs) <= set(recorded.tolist())


def test_a_held_group_steps_as_one():
    """A ConstantVelocity group takes its members' smallest bin: after every substep its
    members share one step (begin and end), and its centre of mass moves at the target."""
    particles = _blast()
    near = np.argsort(np.linalg.norm(particles.position - 0.3, axis=1))[:30]
    particles.group[near] = 1
    target = np.array([0.1, 0.0, 0.0])
    shared = []

    def after_substep(state):
        pp, held = state.per_particle, state.particles.group == 1
        shared.append(np.unique(pp["ti_begin"][held]).size == np.unique(pp["ti_end"][held]).size
                      == 1)

    result = run(particles, BOX, [Hydro(), ConstantVelocity(1, tuple(target))], 0.02,
                 progress=after_substep, time_stepping="individual")
    assert result.particle_updates < result.steps * particles.n and all(shared)
    p = result.particles
    held = p.group == 1
    centre = (p.mass[held, None] * p.velocity[held]).sum(axis=0) / p.mass[held].sum()
    np.testing.assert_allclose(centre, target, atol=HELD_CENTRE_ROUND_OFF)


def test_one_bin_for_every_particle_is_the_global_step_to_round_off():
    """With dt_max a power-of-two fraction of t_end below every particle's own limits, every
    particle sits in one bin and the individual scheme takes the global step's 16 steps."""
    particles = _noisy_box(600, seed=5)
    t_end = 0.016
    dt_max = t_end / 16  # the noisy box's Courant step is ~0.01
    physics = [Hydro(), Conservation()]
    steps = {mode: run(particles, BOX, physics, t_end, dt_max=dt_max, progress=False,
                       time_stepping=mode) for mode in ("global", "individual")}
    glob, indiv = steps["global"], steps["individual"]
    assert glob.steps == indiv.steps == 16
    assert indiv.particle_updates == glob.particle_updates == 16 * particles.n
    assert indiv.time == t_end
    for name, value in _fields(glob.particles).items():
        other = getattr(indiv.particles, name)
        scale = np.max(np.abs(value))
        assert np.max(np.abs(other - value)) <= ONE_BIN_ROUND_OFF * scale, name


def test_individual_steps_refuse_what_they_cannot_run():
    with pytest.raises(ValueError, match="Damping"):
        run(_noisy_box(200), BOX, [Hydro(), Damping(timescale=1.0)], 0.01, progress=False,
            time_stepping="individual")
    mixed = _noisy_box(400)
    mixed.particle_type[::2] = 1  # collisionless: the active subset is gas-only
    with pytest.raises(ValueError, match="collisionless"):
        run(mixed, BOX, [Hydro()], 0.01, progress=False, time_stepping="individual")
    with pytest.raises(ValueError, match="unknown time_stepping"):
        run(_noisy_box(200), BOX, [Hydro()], 0.01, progress=False, time_stepping="bins")


def test_the_option_is_global_by_default_and_reaches_the_integrator():
    assert HydroOptions.time_stepping == "global"
    for scene in (sod, sedov):
        assert scene.Params().time_stepping == "global"
        assert step_options(scene.Params())["time_stepping"] == "global"
    assert step_options(sod.Params(time_stepping="individual"))["time_stepping"] == "individual"
    assert problems(sod.Params, {"time_stepping": "bins"}, "sod")  # refused before a run
    assert not problems(sod.Params, {"time_stepping": "individual"}, "sod")


# ------------------------------------------------- the scenes: individual against global steps
@functools.lru_cache(maxsize=None)
def _scene_run(scene_name, items):
    scene = {"sod": sod, "sedov": sedov}[scene_name]
    result, checks, summary = run_scene(scene, dict(items), progress=False)
    return result, {c.check: c for c in checks}, summary


def _both(scene_name, **overrides):
    return tuple(_scene_run(scene_name, tuple(sorted({**overrides, "time_stepping": mode}.items())))
                 for mode in ("global", "individual"))


SEDOV_16 = {"resolution": 16}  # 4,096 particles, t = 0.05: the scene's whole blast
# 3x the scene's length (a conservation run past the similarity rows): the shell reaches the
# cold gas of the top bins, which without the wake-up is hit mid-step (energy 3.7 %, net
# momentum 5e-3 when the wake-up was switched off)
SEDOV_16_LONG = {"resolution": 16, "t_end": 0.15, "long_run": True}


def test_sedov_conserves_energy_and_momentum_with_individual_steps():
    (glob, _, _), (indiv, checks, summary) = _both("sedov", **SEDOV_16_LONG)
    assert summary["time_stepping"] == "individual"
    assert indiv.particle_updates < 0.5 * glob.particle_updates  # the bins did their work
    assert indiv.woken > 0
    assert checks["total energy drift"].measured <= sedov.ENERGY_TOLERANCE
    assert checks["net momentum / sum m|v_r|"].measured <= INDIVIDUAL_MOMENTUM_TOLERANCE


def test_sedov_with_individual_steps_agrees_with_the_global_step():
    """The blast's own measures within the scene's stated errors of the global-step run: the
    shock radius within its tolerance of one ambient h, the binned peak density, the shell L1
    and the energy error within the spread of SWIFT's two schemes (the peer rule's s, measured
    at 32^3)."""
    (_, global_checks, _), (_, checks, _) = _both("sedov", **SEDOV_16)
    radius = "shock radius r_peak/R"
    assert abs(checks[radius].measured - global_checks[radius].measured) \
        <= global_checks[radius].tolerance
    spread = sedov.peer_blast(32)
    for row, key in (("binned peak density vs SWIFT at 16", "peak density"),
                     # judged against the 16^3 peer snapshots (reference/peers), hence the suffix
                     *((f"L1 {f} in {sedov.SHELL[0]} < r/R < {sedov.SHELL[1]} vs SWIFT at 16",
                        f"L1 {f}") for f in sedov.FIELDS)):
        s = abs(spread["sphenix"][key] / spread["minimal"][key] - 1.0)
        assert checks[row].measured == pytest.approx(global_checks[row].measured, rel=s), row
    # the energy error no worse than the global step's by more than that spread
    s = abs(spread["sphenix"]["energy change"] / spread["minimal"]["energy change"] - 1.0)
    assert checks["total energy drift"].measured \
        <= (1.0 + s) * global_checks["total energy drift"].measured


SOD_32 = {"resolution": 32, "initial_particles": "peer"}  # the quick case: 9,216 particles


def test_sod_l1_with_individual_steps_agrees_with_the_global_step():
    """Sod's L1 per field with individual steps within the spread of SWIFT's two schemes on
    the same particles (the peer rule's s, the scene's stated allowance for two correct
    schemes) of the global-step L1; the shock where the global step puts it, within one h."""
    (glob, global_checks, _), (indiv, checks, _) = _both("sod", **SOD_32)
    assert indiv.time == glob.time == sod.Params.t_end
    values, _ = sod.peer_l1(32)
    for field in sod.FIELDS:
        name = f"L1 {field} in {sod.WINDOW[0]} < x < {sod.WINDOW[1]}"
        _, s = peer_bound(values["minimal"][field], values["sphenix"][field], True)
        assert checks[name].measured == pytest.approx(global_checks[name].measured, rel=s), field
    shock = checks["shock position"]
    assert abs(shock.measured - global_checks["shock position"].measured) <= shock.tolerance


def test_resume_of_an_individual_step_run_is_bit_identical(tmp_path):
    """The bins, ticks and segment live in the State: a run resumed from a checkpoint taken in
    the middle of a segment (particles in different bins) ends exactly as the uninterrupted
    one."""
    from spf.checkpoint import Checkpointing, checkpoint_files

    physics = [Hydro(), Conservation()]
    options = dict(progress=False, time_stepping="individual")
    reference = run(_blast(8), BOX, physics, 0.02, **options)
    assert reference.particle_updates < reference.steps * reference.particles.n  # bins differ
    checkpoint = Checkpointing(tmp_path, every_steps=7, keep=100)
    run(_blast(8), BOX, physics, 0.02, checkpoint=checkpoint, **options)
    files = checkpoint_files(tmp_path)
    assert files
    for path in files:
        resumed = run(_blast(8), BOX, physics, 0.02, resume=path, **options)
        for name, value in _fields(reference.particles).items():
            assert np.array_equal(getattr(resumed.particles, name), value), (path.name, name)
        assert resumed.particle_updates == reference.particle_updates
        assert np.array_equal(resumed.dt_history, reference.dt_history)
