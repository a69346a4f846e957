"""What a run will cost before it starts: particles, memory and expected steps, and the limits
beyond which ``spf run`` refuses the work unless ``--force`` is given.

A scene states its particle count and expected step count in its optional ``cost(p)`` hook
(returning ``Cost``), usually through ``courant_steps``: the Courant limit of spf's time step,
dt = C h / v_sig (spf.terms.HydroTerm.timestep), with h from the kernel's neighbour count at the
scene's number density. The estimate is of the order of the measured step counts (within a
factor 2 for the scenes' defaults; tests/test_cli_contract.py holds it to that), which is what a
refusal needs: the runs it guards against are off by factors of thousands.

A cost hook estimates the steps at the default step controls; ``with_step_controls`` then
scales them by the controls a run was given (harness.runner.estimate_cost applies it to every
estimate): a Courant factor C below its default C0 as C0 / C times the steps (dt is
proportional to C), and an energy or acceleration factor below its default by a ratio r as up
to r times the steps (those limits do not set the step at the defaults, so a tighter one can at
most make every step r times shorter); the largest of these counts. Factors above their
defaults are not counted: the limits idle at the defaults may then set the step. ``--set
courant=1e-9`` is then 3e8 times the steps, and refused.
"""

import math
import os
from dataclasses import dataclass, fields, replace

from spf.physics import Hydro

# Memory per particle (bytes): peak RSS above the 512-particle run, per particle, measured
# 0.8 kB for a glass of 262,144 particles (a few steps) and 2.1 kB for Sod at 73,728 (122 steps
# with its reference and figure), at N_SPH = 52 (~70 stored int64 pairs per particle); the
# larger, rounded.
BYTES_PER_PARTICLE = 2000.0
# The interpreter with numpy, numba, scipy and the compiled kernels loaded (measured ~190 MB).
BASE_BYTES = 200e6
# Refuse a run whose estimated memory exceeds this fraction of the machine's physical memory:
# beyond it the run swaps or is killed by the kernel, after minutes of set-up.
MEMORY_FRACTION_LIMIT = 0.5
# Refuse a run expected to take more steps than this: the full tier's longest runs take
# ~1,500 steps, so a million is ~700x that and means a parameter is off by orders of magnitude.
STEP_LIMIT = 1e6
# Refuse more particle-steps than this: at the ~10 us per particle-step measured for the hydro
# scenes on one core of this machine, 1e10 is about a day; the full tier's largest run
# (Sod at 128: 589,824 particles, ~270 steps) is 1.6e8.
WORK_LIMIT = 1e10
DEFAULT_COURANT = next(f.default for f in fields(Hydro) if f.name == "courant")
DEFAULT_ENERGY_FACTOR = next(f.default for f in fields(Hydro) if f.name == "energy_factor")


# Stored neighbour pairs per particle at N_SPH = 52 with the 10 % skin (measured 70-73): what one
# particle-step of hydro iterates over, the unit in which other work is expressed.
PAIRS_PER_PARTICLE_STEP = 70.0


@dataclass(frozen=True)
class Cost:
    """particles: in the run; steps: expected time steps (an estimate, see the module doc);
    pairs_per_step: pair interactions per step where they are not ~70 per particle (direct
    gravity: N^2). A force comparison without steps counts as one evaluation."""

    particles: int
    steps: float
    pairs_per_step: float = None

    @property
    def memory_bytes(self):
        return BASE_BYTES + BYTES_PER_PARTICLE * self.particles

    @property
    def work(self):
        """Particle-steps, or their equivalent in pair interactions."""
        if self.pairs_per_step is None:
            return self.particles * max(self.steps, 1.0)
        return self.pairs_per_step * max(self.steps, 1.0) / PAIRS_PER_PARTICLE_STEP


def smoothing_length(number_density, n_sph):
    """h such that the sphere of radius 2h holds n_sph particles: (4 pi / 3)(2h)^3 n = n_sph."""
    return 0.5 * (3.0 * n_sph / (4.0 * math.pi * number_density)) ** (1.0 / 3.0)


def courant_steps(t_end, smoothing, signal_speed, courant=DEFAULT_COURANT):
    """Expected steps t_end / dt with dt = courant h / v_sig (Monaghan 1997 signal speed;
    v_sig = c_i + c_j - 3 min(0, v_ij.r_ij / r) is ~2c at rest, more in shocks)."""
    if not smoothing > 0.0:
        return math.inf
    return t_end * signal_speed / (courant * smoothing)


def step_control_factor(p):
    """How many times the steps at the default step controls a run with parameters ``p`` takes
    (1 for a scene without step controls); see the module docstring."""
    from spf.integrator import ACCELERATION_FACTOR

    factor = max(1.0, DEFAULT_COURANT / getattr(p, "courant", DEFAULT_COURANT))
    if not getattr(p, "courant_only", False):  # courant_only switches the other limits off
        for name, default in (("energy_factor", DEFAULT_ENERGY_FACTOR),
                              ("acceleration_factor", ACCELERATION_FACTOR)):
            factor = max(factor, default / getattr(p, name, default))
    return factor


def with_step_controls(cost, p):
    """``cost`` (estimated at the default step controls) for the step controls of ``p``."""
    factor = step_control_factor(p)
    return cost if factor == 1.0 else replace(cost, steps=cost.steps * factor)


def physical_memory_bytes():
    try:
        return float(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES"))
    except (ValueError, OSError, AttributeError):
        return math.nan


def _bytes(value):
    for unit in ("B", "kB", "MB", "GB", "TB", "PB"):
        if abs(value) < 1000.0 or unit == "PB":
            return f"{value:.3g} {unit}"
        value /= 1000.0
    return f"{value:.3g} PB"


def refusals(cost, scene_name, memory_limit=None):
    """One line per limit the estimate exceeds (empty when the run may start)."""
    memory_limit = (MEMORY_FRACTION_LIMIT * physical_memory_bytes() if memory_limit is None
                    else memory_limit)
    lines = []
    if math.isfinite(memory_limit) and cost.memory_bytes > memory_limit:
        lines.append(f"{scene_name}: {cost.particles:.3g} particles need about "
                     f"{_bytes(cost.memory_bytes)} of memory, more than the limit of "
                     f"{_bytes(memory_limit)} ({MEMORY_FRACTION_LIMIT:g} of this machine's); "
                     "use fewer particles, or --force to try anyway")
    if not cost.steps <= STEP_LIMIT:
        lines.append(f"{scene_name}: the run would take about {cost.steps:.3g} time steps, more "
                     f"than the limit of {STEP_LIMIT:.3g} (a time, speed or step-control "
                     "parameter is probably off by orders of magnitude); use --force to run it "
                     "anyway")
    elif not cost.work <= WORK_LIMIT:
        lines.append(f"{scene_name}: the run would take about {cost.work:.3g} particle-steps "
                     f"({cost.particles:.3g} particles x {max(cost.steps, 1):.3g} steps or their "
                     "equivalent in pair interactions), more than the "
                     f"limit of {WORK_LIMIT:.3g} (about a day on one core); use --force to run "
                     "it anyway")
    return lines


def summary(cost):
    """The estimate in one line, for the log."""
    return (f"estimated cost: {cost.particles:,} particles, ~{_bytes(cost.memory_bytes)} of "
            f"memory, ~{cost.steps:.3g} steps")


# The neighbour search reaches 2h (1 + skin) (spf.physics.Hydro.neighbour_skin) and a periodic
# box must hold that sphere within half of its shortest side (spf.neighbours: the minimum image).
# Uniform particles (a lattice, a relaxed glass) have h near the mean; particles placed at
# random have local counts scattered by Poisson noise, and the largest h of 64 random particles
# at N_SPH 52 was measured 1.14 x the mean, so random starts get a 1.2 margin.
NEIGHBOUR_SKIN = next(f.default for f in fields(Hydro) if f.name == "neighbour_skin")
UNIFORM_MARGIN = 1.05
RANDOM_MARGIN = 1.2


def periodic_fit_problem(box_lengths, number_density, n_sph, random=False):
    """Why N_SPH neighbours do not fit in half the periodic box (None if they do)."""
    reach = (2.0 * smoothing_length(number_density, n_sph) * (1.0 + NEIGHBOUR_SKIN)
             * (RANDOM_MARGIN if random else UNIFORM_MARGIN))
    half = 0.5 * min(box_lengths)
    if reach <= half:
        return None
    return (f"{n_sph} neighbours need a search radius of ~{reach:.3g}, more than half the "
            f"periodic box's shortest side ({half:.3g}): use more particles or a smaller n_sph")
