"""Implementations of the physics specs in ``spf.physics``, one class per spec, in ``TERMS``.

Three roles, called by the step loop only when a scene asked for them:
- force terms (``add_forces``): add accelerations and du/dt, and give a time-step limit;
- constraints (``constrain``): act on velocities after each kick (and on predicted velocities);
- measurements (``record``/``result``): read the state after each step.
A term that carries state between steps beyond ``spf.integrator.State`` (a pair list, records)
has ``state_dict()``/``load_state_dict(d)`` (plain arrays and scalars), so that a checkpoint
holds it and a resumed run continues bit for bit; state derived from the particles alone (group
masks) is rebuilt by the constructor instead.
"""

import numpy as np

from . import physics
from .centres import GroupCoreMeasurement
from .density import (density_sum, exact_smoothing_lengths, grad_h_factors, h_floor,
                      hydra_update, velocity_divergence_curl)
from .hydro import balsara_factor, hydro_forces
from .hydro_active import start_divergence, subset_forces
from .kernels import kernel_id
from .neighbours import (kernel_lengths, neighbour_list, permute_pairs, row_pairs, skin_use,
                         widen_rows)
from .species import GasSubset
from .symmetrisation import symmetrisation_id

FORCE, CONSTRAINT, MEASUREMENT = "force", "constraint", "measurement"


# Room for a particle's pair row at its next query (individual time steps): its last count
# x 1.25 + 8 (a row rarely grows more between two of its steps; one that does is listed again),
# 1.25 N_SPH before its first.
ROW_ROOM_FACTOR = 1.25
ROW_ROOM_SPARE = 8
# When at most this many particles have outgrown the pair list's skin, their rows are widened
# (neighbours.widen_rows, O(rows x N)) instead of a rebuild (O(N) searches): the hydra update
# grows a re-expanding h by up to ~20 % in a step, beyond a 10 % skin, and in the drag scenes a
# handful of hot particles next to the clump did so almost every step (measured on drag_fixed,
# 13,100 particles: 1-9 such particles, and 97 rebuilds in 101 steps, each ~3x a force loop).
WIDEN_MAX_ROWS = 64

class HydroTerm:
    """SPH density and forces (spf.physics.Hydro) on the gas; collisionless particles (dark
    matter) are left to gravity: their hydro acceleration and du/dt are zero, their density,
    pressure and h untouched, and they do not limit the hydro time step (spf.species)."""

    role = FORCE
    name = "hydro"

    def __init__(self, spec, state):
        self.spec = spec
        self.symmetrisation = symmetrisation_id(spec.symmetrisation)
        self.kernel = kernel_id(spec.kernel)
        particles = state.particles
        self.gas = GasSubset(particles)
        if self.gas.n_gas == 0:
            raise ValueError("the hydro term needs gas particles (particle_type 0); every "
                             f"one of the {particles.n} particles is collisionless")
        gas = self.gas
        h = gas.take(particles.smoothing_length)
        if spec.smoothing == "exact" or np.any(h <= 0.0):
            # Start from the exact count solution whenever h is not given.
            gas.put(particles.smoothing_length, exact_smoothing_lengths(
                gas.take(particles.position), spec.n_sph, state.box,
                self.gas_floor(particles)))
            state.per_particle["n_neigh"] = gas.expand(np.full(gas.n_gas, float(spec.n_sph)))
        elif "n_neigh" not in state.per_particle:
            state.per_particle["n_neigh"] = gas.expand(np.full(gas.n_gas, float(spec.n_sph)))
        self.first = True
        self.pairs = None  # (offsets, index, build positions, build radii, build ids), of the gas
        self.row_cache = None  # the last neighbours() answer: (rows, positions, h, pairs)
        self.row_room = None  # per gas particle: the room its row gets at the next query
        self.handed_order = None  # the gas's cell order this term gave the integrator at its build
        self.builds = 0  # pair-list builds so far (the skin's effect, for diagnostics)
        self.widenings = 0  # lists widened at a few rows instead (WIDEN_MAX_ROWS)

    @property
    def conserves_energy(self):
        """Adiabatic SPH conserves K + U (Monaghan 1992 sec. 3); isothermal runs do not."""
        return self.spec.adiabatic

    def refresh(self, state):
        """Particles were re-sorted: permute the pair list if they were re-sorted by the order
        this term's last build handed out (the integrator's reordering), else drop it."""
        order, self.handed_order = self.handed_order, None
        self.gas = GasSubset(state.particles)
        self.row_cache = self.row_room = None
        if self.pairs is None:
            return
        offsets, index, built_at, radius, ids = self.pairs
        if order is None or len(order) != len(ids) or not np.array_equal(
                ids[order], self.gas.take(state.particles.ids)):
            self.pairs = None
            return
        offsets, index = permute_pairs(offsets, index, order)
        self.pairs = (offsets, index, built_at[order], radius[order], ids[order])

    def state_dict(self):
        pairs = None
        if self.pairs is not None:
            offsets, index, built_at, radius, ids = self.pairs
            pairs = {"offsets": offsets, "index": index, "built_at": built_at, "radius": radius,
                     "ids": ids}
        return {"first": self.first, "builds": self.builds, "widenings": self.widenings,
                "pairs": pairs,
                "handed_order": self.handed_order}

    def load_state_dict(self, d):
        self.first, self.builds = d["first"], d["builds"]
        self.widenings = int(d.get("widenings", 0))
        self.handed_order = d["handed_order"]
        pairs = d["pairs"]
        self.pairs = None if pairs is None else (pairs["offsets"], pairs["index"],
                                                 pairs["built_at"], pairs["radius"], pairs["ids"])

    def _pair_list(self, state, position, h):
        """The gas's pair list (R = 2 h (1 + skin) at its build), rebuilt only when the Verlet
        skin no longer covers the particles' relative motion (neighbours.skin_covers)."""
        if self.pairs is not None:
            offsets, index, built_at, radius, ids = self.pairs
            lengths = kernel_lengths(state.box)
            use = skin_use(position, built_at, lengths, h)
            outgrown = np.flatnonzero(~(use <= radius))
            if outgrown.size == 0:
                return offsets, index
            # the outgrown rows widened to what they need now plus a fresh skin, if few
            wider = use[outgrown] + 2.0 * h[outgrown] * self.spec.neighbour_skin
            if outgrown.size <= WIDEN_MAX_ROWS and self.spec.neighbour_skin > 0.0 and (
                    not state.box.periodic or wider.max() < 0.5 * state.box.lengths.min()):
                radius = radius.copy()
                radius[outgrown] = wider
                offsets, index = widen_rows(offsets, index, built_at, radius, outgrown, lengths)
                self.pairs = (offsets, index, built_at, radius, ids)
                self.widenings += 1
                return offsets, index
        radius = 2.0 * h * (1.0 + self.spec.neighbour_skin)
        offsets, index, _, order = neighbour_list(position, radius, state.box)
        state.cell_order = self.gas.full_order(order)
        self.handed_order = order
        self.pairs = (offsets, index, position.copy(), radius,
                      self.gas.take(state.particles.ids).copy())
        self.builds += 1
        return offsets, index

    def floor(self, particles):
        """The floor of h of every particle in its current order (spf.density.h_floor; a
        number when it is one). Made from the groups each time: the integrator re-sorts the
        particles."""
        return h_floor(self.spec.h_min, self.spec.h_min_groups, particles.group)

    def gas_floor(self, particles):
        """The floor of h of the gas particles, in their order (a number when it is one)."""
        floor = self.floor(particles)
        return floor if np.ndim(floor) == 0 else self.gas.take(floor)

    def add_forces(self, state, velocity, internal_energy):
        if state.active is not None:  # individual time steps: the active particles only
            subset_forces(self, state, velocity, internal_energy, state.active)
            return
        spec = self.spec
        p = state.particles
        gas = self.gas
        position = gas.take(p.position)
        if not self.first:
            if spec.smoothing == "hydra":
                gas.put(p.smoothing_length, hydra_update(
                    gas.take(p.smoothing_length), gas.take(state.per_particle["n_neigh"]),
                    spec.n_sph, self.gas_floor(p), spec.h_change_limit))
            else:
                gas.put(p.smoothing_length, exact_smoothing_lengths(position, spec.n_sph,
                                                                    state.box, self.gas_floor(p)))
        self.first = False
        h = gas.take(p.smoothing_length)
        offsets, index = self._pair_list(state, position, h)
        lengths = kernel_lengths(state.box)
        n = gas.n_gas
        mass = gas.take(p.mass)
        group = gas.take(p.group)
        velocity = gas.take(velocity)
        internal_energy = gas.take(internal_energy)
        density = gas.take(p.density)
        n_neigh = np.empty(n)  # N_neigh includes i itself
        density_dh = np.empty(n) if spec.equations == "grad_h" else None
        density_sum(position, mass, h, offsets, index, lengths,
                    self.symmetrisation, self.kernel, density, n_neigh,
                    spec.neighbour_count, spec.density_estimate, density_dh)
        factors = (grad_h_factors(h, density, density_dh) if density_dh is not None
                   else None)
        gas.put(p.density, density)
        state.per_particle["n_neigh"] = gas.expand(n_neigh)
        if factors is not None:  # what an inactive neighbour keeps (spf.hydro_active)
            state.per_particle["grad_h_factor"] = gas.expand(factors)
        gamma = spec.gamma
        pressure = (gamma - 1.0) * density * internal_energy
        if gas.all_gas:
            p.pressure = pressure
        else:
            gas.put(p.pressure, pressure)
        sound_speed = np.sqrt(gamma * (gamma - 1.0) * internal_energy)
        if spec.balsara:
            divergence = np.empty(n)
            curl = np.empty(n)
            velocity_divergence_curl(position, velocity, mass, density, h, offsets, index,
                                     lengths, self.symmetrisation, self.kernel,
                                     divergence, curl, group, spec.tc92_group)
            balsara = balsara_factor(divergence, curl, sound_speed, h)
            state.per_particle["balsara"] = gas.expand(balsara)
        else:
            balsara = None
        acceleration = np.empty((n, 3))
        dudt = np.empty(n)
        signal_speed = np.empty(n)
        viscous = np.empty((n, 3)) if spec.split_viscosity else np.empty((0, 3))
        hydro_forces(position, velocity, mass, h, density, pressure, sound_speed,
                     balsara, offsets, index, lengths, self.symmetrisation,
                     self.kernel, spec.alpha, spec.beta, spec.eta2, acceleration, dudt,
                     signal_speed, viscous, spec.split_viscosity, spec.viscosity_density,
                     group, spec.tc92_group, factors)
        gas.add(state.acceleration, acceleration)
        if spec.adiabatic:
            gas.add(state.dudt, dudt)
        state.per_particle["hydro_acceleration"] = gas.expand(acceleration)
        if spec.split_viscosity:
            state.per_particle["viscous_acceleration"] = gas.expand(viscous)
        state.per_particle["signal_speed"] = gas.expand(signal_speed)
        state.per_particle["hydro_dudt"] = gas.expand(dudt)
        state.neighbour_pairs = int(offsets[-1])

    def particle_timestep_limits(self, state, which):
        """{criterion: dt per particle of ``which``}: as ``timestep_limits`` (inf where u
        does not fall), for individual time steps (gas-only runs: spf.individual)."""
        p = state.particles
        limits = {"courant": self.spec.courant * (p.smoothing_length[which]
                                                  / state.per_particle["signal_speed"][which])}
        if self.spec.adiabatic:
            dudt = state.per_particle["hydro_dudt"][which]
            with np.errstate(divide="ignore"):
                ratio = np.where(dudt < 0.0, p.internal_energy[which] / -dudt, np.inf)
            limits["energy"] = self.spec.energy_factor * ratio
        return limits

    def start_individual(self, state):
        """Set up what individual time steps carry beyond the global step (div v for the
        continuity prediction of inactive neighbours; spf.hydro_active)."""
        start_divergence(self, state)

    def neighbours(self, state, rows):
        """The pair list's rows (offsets, index) of the particles ``rows`` at the current
        positions and h, the others empty (individual time steps, gas-only runs: the
        limiter's rows, and the active particles' in spf.hydro_active), from
        neighbours.row_pairs. The last answer is given again when the rows, the positions
        and h are all unchanged: a substep's limiter asks for the rows of the particles whose
        forces the previous substep found, where nothing has moved since."""
        p = state.particles
        cached = self.row_cache
        if cached is not None and np.array_equal(cached[0], rows) \
                and np.array_equal(cached[1], p.position) \
                and np.array_equal(cached[2], p.smoothing_length):
            return cached[3]
        if self.row_room is None:
            self.row_room = np.full(p.n, ROW_ROOM_FACTOR * self.spec.n_sph, dtype=np.int64)
        pairs = row_pairs(p.position, 2.0 * p.smoothing_length, state.box, rows,
                          capacity=self.row_room[rows])
        found = pairs[0][rows + 1] - pairs[0][rows]
        self.row_room[rows] = np.ceil(ROW_ROOM_FACTOR * found).astype(np.int64) + ROW_ROOM_SPARE
        self.row_cache = (np.array(rows), p.position.copy(), p.smoothing_length.copy(), pairs)
        return pairs

    def timestep_limits(self, state):
        """{criterion: (dt, particle)}: courant h_i/v_sig,i and, where u falls,
        energy_factor u_i/|du_i/dt|, each with the particle that sets it."""
        p = state.particles
        gas = self.gas
        rows = np.arange(p.n) if gas.rows is None else gas.rows  # gas index -> particle index
        courant = gas.take(p.smoothing_length) / gas.take(state.per_particle["signal_speed"])
        i = int(np.argmin(courant))
        limits = {"courant": (self.spec.courant * float(courant[i]), int(rows[i]))}
        if self.spec.adiabatic:
            dudt = gas.take(state.per_particle["hydro_dudt"])
            falling = np.flatnonzero(dudt < 0.0)
            if falling.size:
                ratio = gas.take(p.internal_energy)[falling] / -dudt[falling]
                k = int(np.argmin(ratio))
                limits["energy"] = (self.spec.energy_factor * float(ratio[k]),
                                    int(rows[falling[k]]))
        return limits

    def timestep(self, state):
        return min(dt for dt, _ in self.timestep_limits(state).values())

    def length_scale(self, state):
        """h on the gas; infinite on collisionless particles, whose acceleration limit is
        gravity's (its softening)."""
        return self.gas.expand(self.gas.take(state.particles.smoothing_length), fill=np.inf)


class GravityTerm:
    """Self-gravity (spf.physics.Gravity) through spf.gravity.accelerations."""

    role = FORCE
    name = "gravity"

    def __init__(self, spec, state):
        from . import gravity  # imported only by scenes that switch gravity on

        self.spec = spec
        self.solver = gravity.accelerations
        method = gravity.GRAVITY_METHODS.get(spec.method)
        if method is None:
            raise ValueError(f"unknown gravity method {spec.method!r}; valid: "
                             f"{', '.join(gravity.GRAVITY_METHODS)}")
        if method.periodic != state.box.periodic:
            raise ValueError(f"gravity method {spec.method!r} is for "
                             f"{'periodic' if method.periodic else 'isolated'} systems, but the "
                             f"box is {'periodic' if state.box.periodic else 'open'}")
        self.periodic = method.periodic

    def add_forces(self, state, velocity, internal_energy):
        spec = self.spec
        p = state.particles
        if self.periodic and not state.box.is_cubic:
            raise ValueError("periodic gravity needs a cubic box")
        box = state.box.lengths[0] if self.periodic else None
        background = (None if spec.background_group is None
                      else p.group == spec.background_group)
        acceleration = self.solver(p.position, p.mass, spec.softening, method=spec.method,
                                   softening_kernel=spec.softening_kernel, box=box, G=spec.G,
                                   background=background, **spec.options)
        acceleration = np.asarray(acceleration[0] if isinstance(acceleration, tuple)
                                  else acceleration)
        state.acceleration += acceleration
        state.per_particle["gravity_acceleration"] = acceleration

    def timestep(self, state):
        return np.inf

    def length_scale(self, state):
        return np.full(state.particles.n, max(self.spec.softening, 1e-300))


class GroupRepulsionTerm:
    """Short-range repulsion within a group (spf.physics.GroupRepulsion)."""

    role = FORCE
    name = "repulsion"

    def __init__(self, spec, state):
        self.spec = spec
        self.refresh(state)

    def refresh(self, state):
        self.members = np.flatnonzero(state.particles.group == self.spec.group)

    def add_forces(self, state, velocity, internal_energy):
        from .repulsion import group_repulsion

        p = state.particles
        group_repulsion(p.position, p.mass, self.members, self.spec.length, self.spec.strength,
                        self.spec.G, kernel_lengths(state.box), state.acceleration)

    def timestep(self, state):
        return np.inf

    def length_scale(self, state):
        return np.full(state.particles.n, 0.25 * self.spec.length)


class ConstantVelocityTerm:
    """Shift a group's velocities so that its centre of mass moves at the given velocity.

    With individual time steps the group steps as one (spf.individual: its members share one
    bin), so that the constraint always acts on velocities of one time."""

    role = CONSTRAINT
    individual_steps = True

    def __init__(self, spec, state):
        self.spec = spec
        self.target = np.asarray(spec.velocity, dtype=np.float64)
        self.mask = state.particles.group == spec.group
        if not self.mask.any():
            raise ValueError(f"ConstantVelocity: no particles in group {spec.group}")

    def refresh(self, state):
        self.mask = state.particles.group == self.spec.group

    def constrain(self, state, velocity, half_dt, record):
        m = state.particles.mass[self.mask]
        v = velocity[self.mask]
        centre = (m[:, None] * v).sum(axis=0) / m.sum()
        shift = self.target - centre
        velocity[self.mask] = v + shift
        if record:
            state.constraint_impulse += m.sum() * shift


class DampingTerm:
    """v <- v exp(-dt/timescale) per half-kick (exact integration of dv/dt = -v/timescale)."""

    role = CONSTRAINT
    # one factor exp(-dt/2 timescale) per kick for every damped particle: a kick of one step
    individual_steps = False

    def __init__(self, spec, state):
        self.spec = spec
        self.refresh(state)

    def refresh(self, state):
        self.mask = (None if self.spec.group is None
                     else state.particles.group == self.spec.group)

    def constrain(self, state, velocity, half_dt, record):
        if not record:
            return  # predicted velocities are not damped: damping acts through the kicks
        factor = np.exp(-half_dt / self.spec.timescale)
        if self.mask is None:
            velocity *= factor
        else:
            velocity[self.mask] *= factor


class GroupForceMeasurement:
    """Total force of a term on a group, each step: F = sum_group m a_term."""

    role = MEASUREMENT

    def __init__(self, spec, state):
        self.spec = spec
        self.name = spec.name or f"{spec.term}_force_group{spec.group}"
        self.key = {"hydro": "hydro_acceleration", "viscous": "viscous_acceleration",
                    "gravity": "gravity_acceleration"}[spec.term]
        self.time, self.force = [], []

    def record(self, state):
        p = state.particles
        mask = p.group == self.spec.group
        a = state.per_particle[self.key]
        self.time.append(state.time)
        self.force.append((p.mass[mask, None] * a[mask]).sum(axis=0))

    def result(self):
        return {"time": np.array(self.time), "force": np.array(self.force).reshape(-1, 3)}

    def state_dict(self):
        return {"time": np.array(self.time, dtype=np.float64),
                "force": np.array(self.force, dtype=np.float64).reshape(-1, 3)}

    def load_state_dict(self, d):
        self.time, self.force = [float(t) for t in d["time"]], list(d["force"])


class ConservationMeasurement:
    """Total momentum (with the constraint impulse), kinetic and thermal energy, each step at
    which every particle is at the same time (each step of a global-step run)."""

    role = MEASUREMENT

    def __init__(self, spec, state):
        self.name = spec.name
        self.rows = []

    def record(self, state):
        if not state.synchronised:
            # individual time steps: mid-step particles hold half-step velocities; the totals
            # mean what they say only when every particle is at the same time
            return
        p = state.particles
        momentum = (p.mass[:, None] * p.velocity).sum(axis=0)
        kinetic = 0.5 * float(np.sum(p.mass * np.einsum("ij,ij->i", p.velocity, p.velocity)))
        thermal = float(np.sum(p.mass * p.internal_energy))
        self.rows.append((state.time, *momentum, *state.constraint_impulse, kinetic, thermal))

    def result(self):
        a = np.array(self.rows).reshape(-1, 9)
        return {"time": a[:, 0], "momentum": a[:, 1:4], "constraint_impulse": a[:, 4:7],
                "kinetic": a[:, 7], "thermal": a[:, 8]}

    def state_dict(self):
        return {"rows": np.array(self.rows, dtype=np.float64).reshape(-1, 9)}

    def load_state_dict(self, d):
        self.rows = [tuple(row) for row in d["rows"]]


class TrackMeasurement:
    """Positions, velocities and accelerations of chosen particles (by id), each step."""

    role = MEASUREMENT

    def __init__(self, spec, state):
        self.name = spec.name
        self.ids = np.asarray(spec.ids, dtype=np.int64)
        self.time, self.rows = [], {}

    def record(self, state):
        p = state.particles
        where = np.searchsorted(np.sort(p.ids), self.ids)
        index = np.argsort(p.ids)[where]
        self.time.append(state.time)
        for key, value in (("position", p.position), ("velocity", p.velocity),
                           *state.per_particle.items()):
            if np.ndim(value) == 2 or key.endswith("acceleration"):
                self.rows.setdefault(key, []).append(np.array(value[index]))

    def result(self):
        return {"time": np.array(self.time), **{k: np.array(v) for k, v in self.rows.items()}}

    def state_dict(self):
        return {"time": np.array(self.time, dtype=np.float64),
                "rows": {k: np.array(v) for k, v in self.rows.items()}}

    def load_state_dict(self, d):
        self.time = [float(t) for t in d["time"]]
        self.rows = {k: list(v) for k, v in d["rows"].items()}


class GroupMotionMeasurement:
    """Centre of mass, its velocity, and the half-mass and rms radii of a group, each step."""

    role = MEASUREMENT

    def __init__(self, spec, state):
        self.spec = spec
        self.name = spec.name or f"motion_group{spec.group}"
        self.rows = []

    def record(self, state):
        p = state.particles
        mask = p.group == self.spec.group
        m = p.mass[mask]
        x = p.position[mask]
        if state.box.periodic:
            lengths = state.box.lengths
            # minimum image about the heaviest member, then about the centre found
            anchor = x[np.argmax(m)]
            d = x - anchor
            d -= lengths * np.round(d / lengths)
            centre = anchor + (m[:, None] * d).sum(axis=0) / m.sum()
            d = x - centre
            d -= lengths * np.round(d / lengths)
            centre = centre + (m[:, None] * d).sum(axis=0) / m.sum()
            d = x - centre
            d -= lengths * np.round(d / lengths)
            centre %= lengths
        else:
            centre = (m[:, None] * x).sum(axis=0) / m.sum()
            d = x - centre
        r = np.sqrt(np.einsum("ij,ij->i", d, d))
        order = np.argsort(r)
        cumulative = np.cumsum(m[order])
        half = r[order][np.searchsorted(cumulative, 0.5 * cumulative[-1])]
        rms = np.sqrt(np.sum(m * r * r) / m.sum())
        velocity = (m[:, None] * p.velocity[mask]).sum(axis=0) / m.sum()
        self.rows.append((state.time, *centre, *velocity, half, rms))

    def result(self):
        a = np.array(self.rows).reshape(-1, 9)
        return {"time": a[:, 0], "centre": a[:, 1:4], "velocity": a[:, 4:7],
                "half_mass_radius": a[:, 7], "rms_radius": a[:, 8]}

    def state_dict(self):
        return {"rows": np.array(self.rows, dtype=np.float64).reshape(-1, 9)}

    def load_state_dict(self, d):
        self.rows = [tuple(row) for row in d["rows"]]


class SamplesMeasurement:
    """Copies of the whole particle state at (the first step at or after) requested times."""

    role = MEASUREMENT

    def __init__(self, spec, state):
        self.name = spec.name
        self.times = sorted(float(t) for t in spec.times)
        self.samples = []

    def record(self, state):
        while self.times and state.time >= self.times[0]:
            self.times.pop(0)
            self.samples.append((state.time, state.particles.copy()))

    def result(self):
        return self.samples

    def state_dict(self):
        return {"times": np.array(self.times, dtype=np.float64),
                "samples": [{"time": t, "particles": particles} for t, particles in self.samples]}

    def load_state_dict(self, d):
        self.times = [float(t) for t in d["times"]]
        self.samples = [(s["time"], s["particles"]) for s in d["samples"]]


def minimum_image_centre(position, mass, lengths, periodic):
    """Centre of mass of a compact group; in a periodic box taken about its heaviest member by
    the minimum image (twice, so a group straddling a face is found whole), then wrapped."""
    if not periodic:
        return (mass[:, None] * position).sum(axis=0) / mass.sum()
    anchor = position[np.argmax(mass)]
    centre = anchor
    for _ in range(2):
        d = position - centre
        d -= lengths * np.round(d / lengths)
        centre = centre + (mass[:, None] * d).sum(axis=0) / mass.sum()
    return centre % lengths


class GroupNeighbourhoodMeasurement:
    """The particles near a group, and the pair-distance histogram, at requested times
    (spf.physics.GroupNeighbourhood). O(N) per sample plus members x nearby pairs."""

    role = MEASUREMENT

    def __init__(self, spec, state):
        self.spec = spec
        self.name = spec.name
        self.times = sorted(float(t) for t in spec.times)
        self.bins = np.asarray(spec.bins, dtype=np.float64)
        self.rows = []

    def record(self, state):
        if not self.times or state.time < self.times[0]:
            return
        while self.times and state.time >= self.times[0]:
            self.times.pop(0)
        p = state.particles
        periodic = state.box.periodic
        lengths = state.box.lengths if periodic else None
        members = p.group == self.spec.group
        x = p.position[members]
        m = p.mass[members]
        centre = minimum_image_centre(x, m, lengths, periodic)
        velocity = (m[:, None] * p.velocity[members]).sum(axis=0) / m.sum()
        others = np.flatnonzero(~members)
        d = p.position[others] - centre
        if periodic:
            d -= lengths * np.round(d / lengths)
        r = np.sqrt(np.einsum("ij,ij->i", d, d))
        near = r < self.spec.radius
        # pairs: only others within the outer bin edge of some member can count
        xm = x - centre
        if periodic:
            xm -= lengths * np.round(xm / lengths)
        reach = self.bins[-1] + float(np.sqrt(np.max(np.einsum("ij,ij->i", xm, xm))))
        candidates = d[r < reach]
        pair = candidates[None, :, :] - xm[:, None, :]
        if periodic:
            pair -= lengths * np.round(pair / lengths)
        counts, _ = np.histogram(np.sqrt(np.einsum("ijk,ijk->ij", pair, pair)), self.bins)
        self.rows.append((state.time, centre, velocity, p.ids[others[near]], d[near],
                          p.velocity[others[near]] - velocity, counts, int(members.sum()),
                          int(others.size)))

    def result(self):
        """Arrays over samples: time, centre, velocity (S, 3), pair_counts (S, bins - 1),
        n_members, n_others; and the neighbours of sample k at offsets[k]:offsets[k + 1] of
        ids, position and relative_velocity (relative to the centre and its velocity)."""
        sizes = [len(row[3]) for row in self.rows]
        offsets = np.concatenate([[0], np.cumsum(sizes)]).astype(np.int64)

        def stack(k, width):
            parts = [row[k] for row in self.rows]
            return np.concatenate(parts).reshape(-1, width) if parts else np.zeros((0, width))

        return {"time": np.array([row[0] for row in self.rows]),
                "centre": np.array([row[1] for row in self.rows]).reshape(-1, 3),
                "velocity": np.array([row[2] for row in self.rows]).reshape(-1, 3),
                "offsets": offsets,
                "ids": (np.concatenate([row[3] for row in self.rows]) if self.rows
                        else np.zeros(0, np.int64)),
                "position": stack(4, 3), "relative_velocity": stack(5, 3),
                "pair_counts": np.array([row[6] for row in self.rows]).reshape(
                    -1, len(self.bins) - 1),
                "bins": self.bins,
                "n_members": np.array([row[7] for row in self.rows], dtype=np.int64),
                "n_others": np.array([row[8] for row in self.rows], dtype=np.int64)}


TERMS = {
    physics.Hydro: HydroTerm,
    physics.Gravity: GravityTerm,
    physics.GroupRepulsion: GroupRepulsionTerm,
    physics.ConstantVelocity: ConstantVelocityTerm,
    physics.Damping: DampingTerm,
    physics.GroupForce: GroupForceMeasurement,
    physics.Conservation: ConservationMeasurement,
    physics.Track: TrackMeasurement,
    physics.GroupMotion: GroupMotionMeasurement,
    physics.Samples: SamplesMeasurement,
    physics.GroupNeighbourhood: GroupNeighbourhoodMeasurement,
    physics.GroupCore: GroupCoreMeasurement,
}


def build_term(spec, state):
    """Instantiate the implementation of one spec; an unknown spec lists the known ones."""
    try:
        implementation = TERMS[type(spec)]
    except KeyError:
        raise TypeError(f"unknown physics term {spec!r}; known: "
                        f"{', '.join(t.__name__ for t in TERMS)}") from None
    return implementation(spec, state)
