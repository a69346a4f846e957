"""Kick-drift-kick leapfrog with a global time step, calling only the terms a scene asked for.

One step (dt chosen from the state at its start):
    v += a dt/2, u += (du/dt) dt/2          then constraints (constant velocity, damping)
    x += v dt (wrapped into a periodic box)
    forces at the new positions with predicted v + a dt/2 and u + (du/dt) dt/2
    v += a dt/2, u += (du/dt) dt/2          then constraints
This is the second-order scheme that hydra's predictor-corrector is equivalent to.
Time step: dt = min(term limits, acceleration_factor * sqrt(l_i / |a_i|), dt_max, time to the
next output), with l_i the term's length scale (h for gas, the softening for gravity); the
criterion and particle that set each step are recorded (``RunResult.dt_limiter``).

Everything a run carries between steps lives in ``State`` plus each term's ``state_dict()``:
that is what a checkpoint stores (spf.checkpoint), and a resumed run continues bit for bit.
After every step the state is checked (spf.stability): a NaN or inf in x, v, u, rho or h, or a
negative u, raises ``spf.errors.NumericalBreakdown`` before any measurement records it or any
snapshot is written; so do a time step that collapsed, the step budget spent, a force term
refusing the state mid-run, and, in an energy-conserving run, a total energy twice its
initial value (spf.stability.ENERGY_RUNAWAY_FACTOR). The check is
one serial pass over the particles; measured for Sod at resolution 32 (9,216 particles, one
thread, min of 2000 checks and of 12 steps, 3 repeats, load average 4.8 on 2 cores): 40 us
against 51-65 ms for one step, 6-8e-4 of a step.
"""

import sys
import time as wallclock
from dataclasses import dataclass, field

import numpy as np
from tqdm import tqdm

from . import individual
from .checkpoint import Checkpointing, read_checkpoint
from .errors import NumericalBreakdown
from .particles import Box, Particles, wrap_positions
from .stability import check_energy, check_state, total_energy
from .terms import CONSTRAINT, FORCE, MEASUREMENT, build_term

ACCELERATION_FACTOR = 0.25  # dt <= 0.25 sqrt(h/|a|): GADGET-2's eta = 0.025 with h ~ 2.8 eps
MAX_STEPS = 10_000_000  # the step budget: beyond it a run is stopped as a breakdown
# A step below this fraction of t_end means the run would need > 1e12 steps, beyond any budget;
# float64 time would also lose 4 of its 16 digits per step. Landing on an output is exempt.
DT_COLLAPSE_FRACTION = 1e-12
# Land exactly on the output time; stretch a step by at most this factor rather than take a
# sliver after it.
LANDING_STRETCH = 1e-6
# run(time_stepping=...): hydra's one step for all particles, or power-of-two bins (spf.individual)
TIME_STEPPING = ("global", "individual")


@dataclass
class State:
    """Everything the step loop carries; per_particle arrays are permuted on re-sorting.

    next_output: index of the next output time; output_count: outputs made so far (the initial
    one included), which names snapshots; dt_history, dt_limiter: each step's dt and what set
    it; wall_s: wall time spent before this process resumed the run (0 for a fresh run)."""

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
    next_output: int = 0
    output_count: int = 0
    dt_history: list = field(default_factory=list)
    dt_limiter: list = field(default_factory=list)
    wall_s: float = 0.0
    initial_energy: float = None  # K + U at t = 0 of an energy-conserving run, else None
    particle_updates: int = 0  # force evaluations of one particle, summed over the steps
    # individual time steps (spf.individual): the time line's scalars (segment start, end and
    # length, the current tick, what set the last steps; the per-particle bins live in
    # per_particle), the count of woken particles, and whether every particle is at `time`
    time_bins: dict = field(default_factory=dict)
    woken: int = 0
    synchronised: bool = True
    active: np.ndarray = None  # the particles a force evaluation is for (None: all); transient
    since_force: np.ndarray = None  # per particle, time since its last force evaluation; transient

    def state_dict(self):
        """Plain data (arrays, scalars, Particles) for spf.checkpoint; copies nothing."""
        return {"particles": self.particles,
                "box": {"size": None if self.box.size is None else np.array(self.box.size),
                        "periodic": bool(self.box.periodic)},
                "time": float(self.time), "step": int(self.step),
                "acceleration": self.acceleration, "dudt": self.dudt,
                "per_particle": dict(self.per_particle),
                "constraint_impulse": self.constraint_impulse, "cell_order": self.cell_order,
                "neighbour_pairs": int(self.neighbour_pairs),
                "next_output": int(self.next_output), "output_count": int(self.output_count),
                "dt_history": np.array(self.dt_history, dtype=np.float64),
                "dt_limiter": np.array(self.dt_limiter, dtype="S"), "wall_s": float(self.wall_s),
                "initial_energy": self.initial_energy,
                "particle_updates": int(self.particle_updates),
                "time_bins": dict(self.time_bins), "woken": int(self.woken),
                "synchronised": bool(self.synchronised)}

    @classmethod
    def from_state_dict(cls, d):
        size = d["box"]["size"]
        box = Box(None if size is None else tuple(float(s) for s in size),
                  periodic=d["box"]["periodic"])
        return cls(particles=d["particles"], box=box, time=d["time"], step=d["step"],
                   acceleration=d["acceleration"], dudt=d["dudt"],
                   per_particle=dict(d["per_particle"]),
                   constraint_impulse=d["constraint_impulse"], cell_order=d["cell_order"],
                   neighbour_pairs=d["neighbour_pairs"], next_output=d["next_output"],
                   output_count=d["output_count"], dt_history=[float(x) for x in d["dt_history"]],
                   dt_limiter=[x.decode() for x in d["dt_limiter"]], wall_s=d["wall_s"],
                   initial_energy=d.get("initial_energy"),
                   particle_updates=int(d.get("particle_updates", 0)),
                   time_bins=dict(d.get("time_bins") or {}), woken=int(d.get("woken", 0)),
                   synchronised=bool(d.get("synchronised", True)))


@dataclass
class Terms:
    """The implementations of a run's physics specs, by role, in the order the scene gave."""

    specs: list
    all: list
    forces: list
    constraints: list
    measurements: list
    adiabatic: bool

    @property
    def conserve_energy(self):
        """True when K + U is a constant of the motion: every force term conserves it (adiabatic
        hydro; gravity's potential is not tracked) and nothing constrains the velocities."""
        return (bool(self.forces) and not self.constraints
                and all(getattr(t, "conserves_energy", False) for t in self.forces))

    @classmethod
    def build(cls, physics, state):
        terms = [build_term(spec, state) for spec in physics]
        forces = [t for t in terms if t.role == FORCE]
        return cls(list(physics), terms, forces, [t for t in terms if t.role == CONSTRAINT],
                   [t for t in terms if t.role == MEASUREMENT],
                   any(getattr(t.spec, "adiabatic", False) for t in forces))

    def state_dicts(self):
        return [{"spec": repr(spec), "state": term.state_dict() if hasattr(term, "state_dict")
                 else {}} for spec, term in zip(self.specs, self.all)]

    def load_state_dicts(self, stored):
        for term, saved in zip(self.all, stored):
            if hasattr(term, "load_state_dict"):
                term.load_state_dict(saved["state"])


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
    dt_limiter: np.ndarray = None
    checkpoints_written: int = 0
    resumed_from_step: int = None
    particle_updates: int = 0  # force evaluations of one particle (N per global step)
    time_stepping: str = "global"
    woken: int = 0  # particles whose steps the wake-up cut short (individual steps)


def output_schedule(t_end, output_times):
    """The output times after t = 0: those of ``output_times`` inside (0, t_end), and t_end."""
    return sorted({float(t) for t in output_times if 0.0 < t < t_end}
                  | ({float(t_end)} if t_end > 0.0 else set()))


def run(particles, box, physics, t_end, *, output_times=(), on_output=None,
        acceleration_factor=ACCELERATION_FACTOR, dt_max=np.inf, max_steps=MAX_STEPS,
        reorder_every=20, progress=None, description="spf", n_steps=None, checkpoint=None,
        resume=None, fingerprint=None, time_stepping="global"):
    """Integrate ``particles`` to ``t_end`` with the given physics specs.

    time_stepping: "global" (one step for all particles, the minimum of every particle's limits:
        hydra's, the default) or "individual" (hierarchical power-of-two bins with a limiter,
        spf.individual; a step is then one substep, and ``RunResult.particle_updates`` counts
        the force evaluations).

    n_steps: stop after exactly this many steps (at whatever time that is) instead of at t_end.
    on_output(state) is called at t = 0, at each of ``output_times`` and at t_end (each once);
    ``state.output_count`` is the number of outputs made before this one.
    progress: None shows a tqdm bar only when stderr is a terminal; a callable is also called
        with the state after every step (a progress reporter).
    checkpoint: a ``spf.checkpoint.Checkpointing`` (when and where to write restart files).
    resume: a checkpoint file to continue from. Its run must have had the same physics, t_end,
        outputs, step controls and particle count, and the same ``fingerprint`` (a dict the
        caller adds, e.g. the scene and its parameters), else CheckpointError says what
        differs; the particles passed in are then not used. Outputs made before the checkpoint
        are not made again. max_steps may differ (it changes where a run stops, not its steps).
    Raises spf.errors.NumericalBreakdown when the numerics break down (see the module doc).
    """
    start = wallclock.perf_counter()
    if not t_end >= 0.0:
        raise ValueError(f"t_end must be >= 0, got {t_end!r}")
    if not acceleration_factor > 0.0:
        raise ValueError(f"acceleration_factor must be > 0 (inf switches the limit off), "
                         f"got {acceleration_factor!r}")
    if time_stepping not in TIME_STEPPING:
        raise ValueError(f"unknown time_stepping {time_stepping!r}; valid: "
                         f"{', '.join(TIME_STEPPING)}")
    individual_steps = time_stepping == "individual"
    outputs = output_schedule(t_end, output_times)
    fingerprint = {"physics": [repr(spec) for spec in physics], "t_end": float(t_end),
                   "outputs": outputs, "acceleration_factor": float(acceleration_factor),
                   "dt_max": float(dt_max), "reorder_every": reorder_every, "n_steps": n_steps,
                   "n_particles": particles.n, "box": [box.size, box.periodic],
                   # (global runs leave it out, so that their earlier checkpoints still match)
                   **({"time_stepping": time_stepping} if individual_steps else {}),
                   **(fingerprint or {})}
    resumed_from = None
    if resume is None:
        state, terms = _start(particles, box, physics)
        _check_individual(terms, individual_steps)
        if individual_steps:
            individual.start(state, terms, acceleration_factor, dt_max, outputs[-1]
                             if outputs else t_end)
        if on_output is not None:
            on_output(state)
        state.output_count += 1
    else:
        state, terms = _resume(resume, physics, fingerprint)
        _check_individual(terms, individual_steps)
        resumed_from = state.step

    show = sys.stderr.isatty() if progress is None else progress
    bar = tqdm(total=t_end, initial=min(state.time, t_end), desc=description, disable=not show,
               unit="t", bar_format="{l_bar}{bar}| t={n:.4g}/{total:.4g} [{elapsed}<{remaining}]")
    while state.next_output < len(outputs):
        if n_steps is not None and state.step >= n_steps:
            break
        if state.step >= max_steps:
            last = (f" (last dt {state.dt_history[-1]:.3g}, set by {state.dt_limiter[-1]})"
                    if state.dt_history else "")
            raise NumericalBreakdown(
                f"step budget spent: max_steps = {max_steps} reached at t = {state.time:.6g} "
                f"of t_end = {t_end:.6g}{last}", quantity="step budget", step=state.step,
                time=float(state.time))
        target = outputs[state.next_output]
        if individual_steps:
            dt, limiter, landing = individual.substep(state, terms, outputs, acceleration_factor,
                                                      dt_max, outputs[-1])
        else:
            dt, limiter = _timestep(state, terms.forces, acceleration_factor, dt_max,
                                    outputs[-1])
            landing = state.time + dt * (1.0 + LANDING_STRETCH) >= target
            if landing:
                dt, limiter = target - state.time, "output"
            _step(state, terms, dt)
            state.particle_updates += state.particles.n
            if landing:
                state.time = target
        state.dt_history.append(dt)
        state.dt_limiter.append(limiter)
        check_state(state)  # before anything records or writes the new state
        if state.initial_energy is not None:
            check_energy(state, state.initial_energy)
        for m in terms.measurements:
            m.record(state)
        if landing:
            if on_output is not None:
                on_output(state)
            state.output_count += 1
            state.next_output += 1
        if reorder_every and state.step % reorder_every == 0 and state.cell_order is not None:
            _reorder(state, terms.all)
        if checkpoint is not None and state.next_output < len(outputs) \
                and checkpoint.due(state.step):
            state.wall_s += wallclock.perf_counter() - start
            start = wallclock.perf_counter()
            checkpoint.write(state.state_dict(), terms.state_dicts(), fingerprint, state.step,
                             state.time)
        if callable(progress): progress(state)  # noqa: E701 (a reporter; its truth shows the bar)
        if show:
            bar.n = min(state.time, t_end)
            bar.refresh()
    bar.close()
    return RunResult(particles=state.particles, time=state.time, steps=state.step,
                     wall_s=state.wall_s + wallclock.perf_counter() - start,
                     records={m.name: m.result() for m in terms.measurements},
                     constraint_impulse=state.constraint_impulse.copy(),
                     dt_history=np.array(state.dt_history), neighbour_pairs=state.neighbour_pairs,
                     dt_limiter=np.array(state.dt_limiter),
                     checkpoints_written=checkpoint.written if checkpoint is not None else 0,
                     resumed_from_step=resumed_from, particle_updates=state.particle_updates,
                     time_stepping=time_stepping, woken=state.woken)


def _check_individual(terms, individual_steps):
    problem = individual.unsupported(terms) if individual_steps else None
    if problem is not None:
        raise ValueError(f"time_stepping='individual': {problem}")


def _start(particles, box, physics):
    """A fresh state: validated particles, terms built, constraints set up, forces at t = 0."""
    particles = particles.copy()
    wrap_positions(particles.position, box)
    particles.validate(box)
    state = State(particles=particles, box=box)
    terms = Terms.build(physics, state)
    for c in terms.constraints:
        c.constrain(state, particles.velocity, 0.0, False)  # set up, not counted as impulse
    _compute_forces(state, terms.forces, particles.velocity, particles.internal_energy)
    check_state(state, "at the start, after the first force evaluation")
    if terms.conserve_energy:
        state.initial_energy = total_energy(state.particles)
    for m in terms.measurements:
        m.record(state)
    return state, terms


def _resume(path, physics, fingerprint):
    """The state and terms of a checkpoint, exactly as they were when it was written."""
    saved_state, saved_terms, _ = read_checkpoint(path, fingerprint)
    state = State.from_state_dict(saved_state)
    terms = Terms.build(physics, state)
    # Building a term may touch the state (e.g. the hydro term sets up neighbour counts):
    # restore the saved arrays over whatever it did, then each term's own state.
    restored = State.from_state_dict(saved_state)
    state.particles, state.per_particle = restored.particles, restored.per_particle
    terms.load_state_dicts(saved_terms)
    return state, terms


def _compute_forces(state, forces, velocity, internal_energy):
    n = state.particles.n
    state.acceleration = np.zeros((n, 3))
    state.dudt = np.zeros(n)
    for term in forces:
        term.add_forces(state, velocity, internal_energy)


def _timestep(state, forces, acceleration_factor, dt_max, t_end):
    """(dt, what set it): the smallest of dt_max, each force term's limits and the acceleration
    criterion; raises NumericalBreakdown if it collapsed (not > 0, below DT_COLLAPSE_FRACTION
    of t_end, or too small to advance the time)."""
    dt, limiter, particle = float(dt_max), "dt_max", None
    a = np.sqrt(np.einsum("ij,ij->i", state.acceleration, state.acceleration))
    moving = np.flatnonzero(a > 0.0)
    for term in forces:
        limits = (term.timestep_limits(state) if hasattr(term, "timestep_limits")
                  else {"timestep": (term.timestep(state), None)})
        for criterion, (dt_term, i) in limits.items():
            if dt_term < dt or not dt_term == dt_term:
                dt, limiter, particle = dt_term, f"{term.name}.{criterion}", i
        if moving.size:
            ratio = np.sqrt(term.length_scale(state)[moving] / a[moving])
            k = int(np.argmin(ratio))
            dt_acceleration = acceleration_factor * float(ratio[k])
            if dt_acceleration < dt:
                dt, limiter, particle = dt_acceleration, f"{term.name}.acceleration", int(moving[k])
    if dt == np.inf:
        raise RuntimeError("no term limits the time step; pass dt_max")
    if not (dt > 0.0 and np.isfinite(dt)) or state.time + dt == state.time \
            or dt < DT_COLLAPSE_FRACTION * t_end:
        where = ""
        if particle is not None:
            p = state.particles
            where = (f" at particle {particle} (id {int(p.ids[particle])}, h = "
                     f"{p.smoothing_length[particle]:.3g}, u = {p.internal_energy[particle]:.3g})")
        raise NumericalBreakdown(
            f"time step collapsed to {dt!r} at step {state.step}, t = {state.time:.6g}: set by "
            f"{limiter}{where}", quantity="time step", particle=particle, step=state.step,
            time=float(state.time),
            particle_id=None if particle is None else int(state.particles.ids[particle]))
    return dt, limiter


def _kick(state, constraints, half, adiabatic):
    """Half a kick of v (and u) from the current accelerations, then the constraints.

    A u driven below 0 is left so: the state check stops the run there (the energy limiter
    dt <= energy_factor u/|du/dt| keeps u > 0 unless du/dt changes sign violently within a step,
    which is the breakdown it reports)."""
    p = state.particles
    p.velocity += half * state.acceleration
    if adiabatic:
        p.internal_energy += half * state.dudt
    for c in constraints:
        c.constrain(state, p.velocity, half, True)


def _step(state, terms, dt):
    """One KDK step of every particle by dt (forces at the end of it are left in the state)."""
    p = state.particles
    half = 0.5 * dt
    _kick(state, terms.constraints, half, terms.adiabatic)
    p.position += dt * p.velocity
    wrap_positions(p.position, state.box)
    predicted_velocity, predicted_u = individual.predict(state, terms, half, half)
    try:
        _compute_forces(state, terms.forces, predicted_velocity, predicted_u)
    except ValueError as error:
        # The inputs were validated at the start, so a term refusing the state mid-run (e.g. a
        # smoothing length grown past half the periodic box) means the numerics broke down.
        raise NumericalBreakdown(
            f"numerical breakdown at step {state.step + 1}, t = {state.time + dt:.6g}: the "
            f"force evaluation refused the state: {error}", quantity="force evaluation",
            step=state.step + 1, time=float(state.time + dt)) from error
    _kick(state, terms.constraints, half, terms.adiabatic)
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
