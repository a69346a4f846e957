"""Individual time steps: the substep of the hierarchical kick-drift-kick leapfrog.

The bins, limiter and wake-up are spf.time_bins. One substep runs from the current tick to the
next tick at which some particle's step ends:
1. the particles whose step ended now (every particle at a segment's start) take new bins: the
   largest power-of-two fraction of the segment below their own limits, capped where the
   current tick admits no longer step, then limited to 4x their neighbours' steps; a
   constrained group (ConstantVelocity) takes its members' smallest bin, so it steps as one;
   mid-step neighbours whose steps are now too long are woken (their steps cut short);
2. kick: v += a dt_i/2, u += (du/dt) dt_i/2 for the particles starting a step, then their
   group constraints;
3. drift every particle to the next tick: x += v dt (a mid-step particle's v is its half-step
   velocity, constant over its step, so this is its leapfrog drift, done in pieces);
4. the particles whose step ends there are active: forces for them alone, at the positions of
   all and everyone's predicted v + a (t - t_mid,i) and u + (du/dt) (t - t_mid,i)
   (spf.hydro_active: inactive neighbours' densities predicted by the continuity equation
   from their last evaluation, their h kept); a force term without a subset
   computation (gravity, repulsion) computes all particles, and only the active rows are kept;
5. kick: v += a dt_i/2, u += (du/dt) dt_i/2 for the active particles, then their constraints;
6. their limits for their next steps (the global step's criteria, per particle).
The run is synchronised at every output (a segment's end), where every particle has ended a
step. Particle updates (force evaluations of one particle) count the work: N per global step,
the active particles per substep here.
"""

import numpy as np

from .errors import NumericalBreakdown
from .neighbours import kernel_lengths
from .particles import wrap_positions
from .time_bins import (LIMITER_BINS, LIMITER_FACTOR, MAX_BIN, alignment_cap, bins_from_limits,
                        floor_log2, limited_bins, synchronise_groups, wake_ups)

TICKS = 1 << MAX_BIN
PER_PARTICLE = ("ti_begin", "ti_end", "time_bin", "dt_limit")


def predict(state, terms, lead, constrain_dt):
    """Velocities and internal energies predicted ``lead`` after the particles' last kick (one
    time for all, the global step's half step, or one per particle) for a force evaluation; the
    constraints see the predicted velocities with ``constrain_dt``. A negative predicted energy
    (which the second half-kick may undo) would make the sound speed imaginary, so it is floored
    at 0; the predictor only feeds the force evaluation."""
    p = state.particles
    per_particle = lead[:, None] if np.ndim(lead) else lead
    predicted_velocity = p.velocity + per_particle * state.acceleration
    for c in terms.constraints:
        c.constrain(state, predicted_velocity, constrain_dt, False)
    if terms.adiabatic:
        return predicted_velocity, np.maximum(p.internal_energy + lead * state.dudt, 0.0)
    return predicted_velocity, p.internal_energy


def unsupported(terms):
    """Why these terms cannot run with individual time steps (None if they can)."""
    for term in terms.constraints:
        if not getattr(term, "individual_steps", False):
            return (f"the constraint {type(term.spec).__name__} acts through every kick with "
                    "one step for all particles; use time_stepping='global'")
    for term in terms.forces:
        gas = getattr(term, "gas", None)
        if gas is not None and not gas.all_gas:
            # spf.hydro_active works on whole-particle arrays; a gas subset is not wired in
            return ("the active-subset hydro (spf.hydro_active) supports gas-only runs; this "
                    f"run has {gas.n - gas.n_gas} collisionless particles; use "
                    "time_stepping='global'")
    return None


def start(state, terms, acceleration_factor, dt_max, t_end):
    """Set up the bin state of a fresh run (after the forces at t = 0)."""
    n = state.particles.n
    pp = state.per_particle
    pp["ti_begin"] = np.zeros(n, dtype=np.int64)
    pp["ti_end"] = np.zeros(n, dtype=np.int64)
    pp["time_bin"] = np.zeros(n, dtype=np.int64)
    pp["dt_limit"] = np.empty(n)
    everyone = np.arange(n)
    pp["dt_limit"][:], state.time_bins["limiter"] = particle_limits(
        state, terms.forces, acceleration_factor, dt_max, t_end, everyone)
    state.time_bins.update(segment_start=float(state.time), segment_length=None, tick=TICKS)
    for term in terms.forces:
        if hasattr(term, "start_individual"):
            term.start_individual(state)


def particle_limits(state, forces, acceleration_factor, dt_max, t_end, which):
    """(dt limit per particle of ``which``, the criterion of the smallest): each force term's
    limits, the acceleration criterion acceleration_factor sqrt(l_i/|a_i|) and dt_max, as
    integrator._timestep takes their minimum over all particles. Raises NumericalBreakdown
    if a limit collapsed (not > 0, NaN, or below the collapse fraction of t_end)."""
    from .integrator import DT_COLLAPSE_FRACTION

    limit = np.full(which.size, float(dt_max))
    code = np.zeros(which.size, dtype=np.int64)
    names = ["dt_max"]

    def take(values, name):
        names.append(name)
        values = np.broadcast_to(values, limit.shape)
        smaller = (values < limit) | ~(values == values)
        limit[smaller] = values[smaller]
        code[smaller] = len(names) - 1

    a = np.sqrt(np.einsum("ij,ij->i", state.acceleration[which], state.acceleration[which]))
    for term in forces:
        if hasattr(term, "particle_timestep_limits"):
            for criterion, values in term.particle_timestep_limits(state, which).items():
                take(values, f"{term.name}.{criterion}")
        else:
            take(float(term.timestep(state)), f"{term.name}.timestep")
        with np.errstate(divide="ignore"):
            ratio = np.where(a > 0.0, np.sqrt(term.length_scale(state)[which] / a), np.inf)
        take(acceleration_factor * ratio, f"{term.name}.acceleration")
    k = int(np.argmin(np.where(limit == limit, limit, -np.inf)))
    bad = ~(limit > 0.0) | (limit < DT_COLLAPSE_FRACTION * t_end)
    if bad.any():
        k = int(np.flatnonzero(bad)[0])
        i = int(which[k])
        p = state.particles
        raise NumericalBreakdown(
            f"time step collapsed to {limit[k]!r} at step {state.step}, t = {state.time:.6g}: "
            f"set by {names[code[k]]} at particle {i} (id {int(p.ids[i])}, h = "
            f"{p.smoothing_length[i]:.3g}, u = {p.internal_energy[i]:.3g})",
            quantity="time step", particle=i, step=state.step, time=float(state.time),
            particle_id=int(p.ids[i]))
    return limit, f"{names[code[k]]} (individual)"


def _time(bins_state, tick):
    if tick == TICKS:
        return bins_state["segment_end"]
    return bins_state["segment_start"] + _ticks_to_time(bins_state["segment_length"], tick)


def _ticks_to_time(segment, ticks):
    return segment * np.ldexp(np.asarray(ticks, dtype=np.float64), -MAX_BIN)


def _groups(terms):
    return [c for c in terms.constraints if getattr(c, "mask", None) is not None]


def _constrain(state, constraints, selected, velocity, half, record):
    """Apply each constraint whose group lies in ``selected`` (bool mask) to ``velocity``."""
    for c in constraints:
        if selected[c.mask].all():
            c.constrain(state, velocity, half, record)


def _neighbours(state, forces, rows):
    """The pair rows of the particles ``rows`` (the limiter's), or None without gas."""
    for term in forces:
        if hasattr(term, "neighbours"):
            return term.neighbours(state, rows)
    return None


def _start_segment(state, target):
    tb = state.time_bins
    tb.update(segment_start=float(state.time), segment_end=float(target),
              segment_length=float(target) - float(state.time), tick=0)
    state.per_particle["ti_begin"][:] = 0
    state.per_particle["ti_end"][:] = 0


def _assign_bins(state, terms, starting, starting_mask, pairs, lengths):
    """New bins of the particles starting a step (limits, alignment, limiter, groups)."""
    tb, pp, p = state.time_bins, state.per_particle, state.particles
    bins = pp["time_bin"]
    cap = alignment_cap(tb["tick"], MAX_BIN)
    candidates = bins_from_limits(pp["dt_limit"][starting], tb["segment_length"], cap)
    if np.any(candidates < 0):  # a limit the collapse check passed is never below a tick
        raise RuntimeError("a time-step limit below one tick of the time line")
    bins[starting] = candidates
    masks = [c.mask for c in _groups(terms)]
    while True:
        if pairs is not None:
            limited_bins(starting, starting_mask, bins, pairs[0], pairs[1], p.position,
                         p.smoothing_length, lengths, LIMITER_BINS, MAX_BIN)
        if not synchronise_groups(masks, starting_mask, bins):
            break
    pp["ti_begin"][starting] = tb["tick"]
    pp["ti_end"][starting] = tb["tick"] + (np.int64(1) << bins[starting])


def _wake(state, terms, starting, pairs, lengths):
    """Cut short the steps of mid-step particles whose neighbours now step much faster: take
    back the part of their first half-kick beyond the new end and correct their drift so far."""
    tb, pp, p = state.time_bins, state.per_particle, state.particles
    ti_begin, ti_end = pp["ti_begin"], pp["ti_end"]
    new_end = ti_end.copy()
    if pairs is None or not wake_ups(starting, pp["time_bin"], ti_begin, ti_end, tb["tick"],
                                     pairs[0], pairs[1], p.position, p.smoothing_length,
                                     lengths, LIMITER_FACTOR, new_end):
        return 0
    groups = _groups(terms)
    for c in groups:
        if np.any(new_end[c.mask] != ti_end[c.mask]):
            new_end[c.mask] = new_end[c.mask].min()
    woken_mask = new_end != ti_end
    woken = np.flatnonzero(woken_mask)
    segment = tb["segment_length"]
    taken_back = 0.5 * _ticks_to_time(segment, ti_end[woken] - new_end[woken])
    elapsed = _ticks_to_time(segment, tb["tick"] - ti_begin[woken])
    before = p.velocity[woken]
    p.velocity[woken] -= taken_back[:, None] * state.acceleration[woken]
    if terms.adiabatic:
        p.internal_energy[woken] -= taken_back * state.dudt[woken]
    _constrain(state, groups, woken_mask, p.velocity, None, True)
    p.position[woken] += elapsed[:, None] * (p.velocity[woken] - before)
    wrap_positions(p.position, state.box)
    ti_end[woken] = new_end[woken]
    pp["time_bin"][woken] = floor_log2(new_end[woken] - ti_begin[woken])
    return woken.size


def _kick(state, terms, which, mask):
    """Half a kick of the particles ``which`` over their own steps, then their constraints."""
    pp, p = state.per_particle, state.particles
    half = 0.5 * _ticks_to_time(state.time_bins["segment_length"],
                                pp["ti_end"][which] - pp["ti_begin"][which])
    p.velocity[which] += half[:, None] * state.acceleration[which]
    if terms.adiabatic:
        p.internal_energy[which] += half * state.dudt[which]
    # (the step argument is None: ConstantVelocity does not use it, Damping is refused)
    _constrain(state, _groups(terms), mask, p.velocity, None, True)


def _active_forces(state, forces, velocity, internal_energy, active):
    """Forces of the active particles into their rows of the state's accelerations and du/dt;
    the other rows keep the values of their last evaluation (those their kicks use), and so do
    the per-particle arrays a term replaces whole (gravity's acceleration, say)."""
    n = state.particles.n
    kept_acceleration, kept_dudt = state.acceleration, state.dudt
    kept = dict(state.per_particle)
    state.acceleration, state.dudt = np.zeros((n, 3)), np.zeros(n)
    state.active = active
    try:
        for term in forces:
            term.add_forces(state, velocity, internal_energy)
    finally:
        state.active = None
        fresh_acceleration, fresh_dudt = state.acceleration, state.dudt
        state.acceleration, state.dudt = kept_acceleration, kept_dudt
    kept_acceleration[active] = fresh_acceleration[active]
    kept_dudt[active] = fresh_dudt[active]
    for key, fresh in state.per_particle.items():
        old = kept.get(key)
        if old is not None and fresh is not old and np.shape(fresh) == np.shape(old):
            old[active] = fresh[active]  # a term wrote every row: keep the inactive ones
            state.per_particle[key] = old


def substep(state, terms, outputs, acceleration_factor, dt_max, t_end):
    """One substep (module docstring); returns (dt, what set the smallest new step, landed on
    an output)."""
    tb, pp, p = state.time_bins, state.per_particle, state.particles
    if tb["tick"] == TICKS:
        _start_segment(state, outputs[state.next_output])
    lengths = kernel_lengths(state.box)
    starting_mask = pp["ti_end"] == tb["tick"]
    starting = np.flatnonzero(starting_mask)
    pairs = _neighbours(state, terms.forces, starting)
    _assign_bins(state, terms, starting, starting_mask, pairs, lengths)
    _kick(state, terms, starting, starting_mask)
    state.woken += _wake(state, terms, starting, pairs, lengths)

    now, segment = tb["tick"], tb["segment_length"]
    ti_begin, ti_end = pp["ti_begin"], pp["ti_end"]
    tick = int(ti_end.min())
    t_now, t_next = _time(tb, now), _time(tb, tick)
    dt = t_next - t_now
    p.position += dt * p.velocity
    wrap_positions(p.position, state.box)
    active_mask = ti_end == tick
    active = np.flatnonzero(active_mask)
    # each particle's predictor from its own step's midpoint: t - t_mid,i
    since_mid = _ticks_to_time(segment, (tick - ti_begin) - 0.5 * (ti_end - ti_begin))
    predicted_velocity, predicted_u = predict(state, terms, since_mid, None)
    # time since each particle's last force evaluation (at the start of its step), for the
    # continuity prediction of inactive neighbours' densities (spf.hydro_active)
    state.since_force = _ticks_to_time(segment, tick - ti_begin)
    try:
        _active_forces(state, terms.forces, predicted_velocity, predicted_u, active)
    except ValueError as error:
        raise NumericalBreakdown(
            f"numerical breakdown at step {state.step + 1}, t = {t_next:.6g}: the force "
            f"evaluation refused the state: {error}", quantity="force evaluation",
            step=state.step + 1, time=float(t_next)) from error
    finally:
        state.since_force = None
    _kick(state, terms, active, active_mask)
    tb["tick"] = tick
    state.time = t_next
    state.step += 1
    state.particle_updates += int(active.size)
    state.synchronised = active.size == p.n
    pp["dt_limit"][active], label = particle_limits(state, terms.forces, acceleration_factor,
                                                    dt_max, t_end, active)
    limiter, tb["limiter"] = tb["limiter"], label
    return dt, limiter, tick == TICKS
