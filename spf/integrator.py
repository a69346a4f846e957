"""Kick-drift-kick leapfrog with a global time step, calling only the terms a scene asked for.

One step (dt chosen from the state at its start):
    v += a dt/2, u += (du/dt) dt/2          then constraints (constant velocity, damping)
    x += v dt (wrapped into a periodic box)
    forces at the new positions with predicted v + a dt/2 and u + (du/dt) dt/2
    v += a dt/2, u += (du/dt) dt/2          then constraints
This is the second-order scheme that hydra's predictor-corrector is equivalent to.
Time step: dt = min(term limits, acceleration_factor * sqrt(l_i / |a_i|), dt_max, time to the
next output), with l_i the term's length scale (h for gas, the softening for gravity).
"""

import sys
import time as wallclock
from dataclasses import dataclass, field

import numpy as np
from tqdm import tqdm

from .particles import Box, Particles, wrap_positions
from .terms import CONSTRAINT, FORCE, MEASUREMENT, build_term

ACCELERATION_FACTOR = 0.25  # dt <= 0.25 sqrt(h/|a|): GADGET-2's eta = 0.025 with h ~ 2.8 eps


@dataclass
class State:
    """Everything the step loop carries; per_particle arrays are permuted on re-sorting."""

    particles: Particles
    box: Box
    time: float = 0.0
    step: int = 0
    acceleration: np.ndarray = None
    dudt: np.ndarray = None
    per_particle: dict = field(default_factory=dict)
    constraint_impulse: np.ndarray = field(default_factory=lambda: np.zeros(3))
    cell_order: np.ndarray = None
    neighbour_pairs: int = 0


@dataclass
class RunResult:
    particles: Particles
    time: float
    steps: int
    wall_s: float
    records: dict
    constraint_impulse: np.ndarray
    dt_history: np.ndarray
    neighbour_pairs: int


def run(particles, box, physics, t_end, *, output_times=(), on_output=None,
        acceleration_factor=ACCELERATION_FACTOR, dt_max=np.inf, max_steps=10_000_000,
        reorder_every=20, progress=None, description="spf", n_steps=None):
    """Integrate ``particles`` to ``t_end`` with the given physics specs.

    n_steps: stop after exactly this many steps (at whatever time that is) instead of at t_end.

    on_output(state) is called at t = 0, at each of ``output_times`` and at t_end (each once).
    progress: None shows a tqdm bar only when stderr is a terminal.
    """
    start = wallclock.perf_counter()
    if not t_end >= 0.0:
        raise ValueError(f"t_end must be >= 0, got {t_end!r}")
    particles = particles.copy()
    wrap_positions(particles.position, box)
    particles.validate(box)
    state = State(particles=particles, box=box)
    terms = [build_term(spec, state) for spec in physics]
    forces = [t for t in terms if t.role == FORCE]
    constraints = [t for t in terms if t.role == CONSTRAINT]
    measurements = [t for t in terms if t.role == MEASUREMENT]
    adiabatic = any(getattr(t.spec, "adiabatic", False) for t in forces)

    outputs = sorted({float(t) for t in output_times if 0.0 < t < t_end} | {float(t_end)})
    for c in constraints:
        c.constrain(state, particles.velocity, 0.0, False)  # set up, not counted as impulse
    _compute_forces(state, forces, particles.velocity, particles.internal_energy)
    for m in measurements:
        m.record(state)
    if on_output is not None:
        on_output(state)

    dts = []
    show = sys.stderr.isatty() if progress is None else progress
    bar = tqdm(total=t_end, desc=description, disable=not show, unit="t",
               bar_format="{l_bar}{bar}| t={n:.4g}/{total:.4g} [{elapsed}<{remaining}]")
    next_output = 0
    while next_output < len(outputs):
        if n_steps is not None and state.step >= n_steps:
            break
        if state.step >= max_steps:
            raise RuntimeError(f"max_steps = {max_steps} reached at t = {state.time:.6g}")
        dt = _timestep(state, forces, acceleration_factor, dt_max)
        target = outputs[next_output]
        # Land exactly on the output time; stretch by at most 1e-6 rather than take a sliver.
        landing = state.time + dt * (1.0 + 1e-6) >= target
        if landing:
            dt = target - state.time
        if not dt > 0.0:
            raise RuntimeError(f"time step collapsed to {dt!r} at t = {state.time:.6g}")
        _step(state, forces, constraints, dt, adiabatic)
        if landing:
            state.time = target
        dts.append(dt)
        for m in measurements:
            m.record(state)
        if landing:
            if on_output is not None:
                on_output(state)
            next_output += 1
        if reorder_every and state.step % reorder_every == 0 and state.cell_order is not None:
            _reorder(state, terms)
        if callable(progress): progress(state)  # noqa: E701 (a reporter; its truth shows the bar)
        if show:
            bar.n = min(state.time, t_end)
            bar.refresh()
    bar.close()
    return RunResult(particles=state.particles, time=state.time, steps=state.step,
                     wall_s=wallclock.perf_counter() - start,
                     records={m.name: m.result() for m in measurements},
                     constraint_impulse=state.constraint_impulse.copy(),
                     dt_history=np.array(dts), neighbour_pairs=state.neighbour_pairs)


def _compute_forces(state, forces, velocity, internal_energy):
    n = state.particles.n
    state.acceleration = np.zeros((n, 3))
    state.dudt = np.zeros(n)
    for term in forces:
        term.add_forces(state, velocity, internal_energy)


def _timestep(state, forces, acceleration_factor, dt_max):
    dt = float(dt_max)
    a = np.sqrt(np.einsum("ij,ij->i", state.acceleration, state.acceleration))
    for term in forces:
        dt = min(dt, term.timestep(state))
        moving = a > 0.0
        if moving.any():
            length = term.length_scale(state)
            dt = min(dt, acceleration_factor * float(np.min(np.sqrt(length[moving] / a[moving]))))
    if not np.isfinite(dt):
        raise RuntimeError("no term limits the time step; pass dt_max")
    return dt


def _kick(state, constraints, half, adiabatic):
    """Half a kick of v (and u) from the current accelerations, then the constraints."""
    p = state.particles
    p.velocity += half * state.acceleration
    if adiabatic:
        p.internal_energy += half * state.dudt
        np.maximum(p.internal_energy, 0.0, out=p.internal_energy)
    for c in constraints:
        c.constrain(state, p.velocity, half, True)


def _step(state, forces, constraints, dt, adiabatic):
    p = state.particles
    half = 0.5 * dt
    _kick(state, constraints, half, adiabatic)
    p.position += dt * p.velocity
    wrap_positions(p.position, state.box)
    predicted_velocity = p.velocity + half * state.acceleration
    for c in constraints:
        c.constrain(state, predicted_velocity, half, False)
    if adiabatic:
        predicted_u = np.maximum(p.internal_energy + half * state.dudt, 0.0)
    else:
        predicted_u = p.internal_energy
    _compute_forces(state, forces, predicted_velocity, predicted_u)
    _kick(state, constraints, half, adiabatic)
    state.time += dt
    state.step += 1


def _reorder(state, terms):
    """Re-sort every particle array by cell for memory locality (order from the last search)."""
    order = state.cell_order
    state.particles = state.particles.take(order)
    state.acceleration = state.acceleration[order]
    state.dudt = state.dudt[order]
    for key, value in state.per_particle.items():
        state.per_particle[key] = value[order]
    state.cell_order = None
    for term in terms:
        if hasattr(term, "refresh"):
            term.refresh(state)
