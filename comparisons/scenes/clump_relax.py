"""Scene ``clump_relax``: the paper's cold gas clump, relaxed in isolation.

Tittley et al. 2001 sec. 4: "The cold clump was created by randomly placing stationary gas
particles within a sphere of radius equal to the gravitational softening length then allowing
them to relax in isolation in response to both gravitational and hydrodynamic forces."
Set 1: 100 particles, 2e11 Msun, T = 1e4 K; softening 72 kpc, h_min = 36 kpc (sec. 2).
The paper does not say how the relaxation ended. Here the gas is held at 1e4 K (u fixed: the
collapse would otherwise heat it, and the paper's clumps are 1e4 K) and the artificial viscosity
alone dissipates the collapse (optional velocity damping, off by default), for 20 Gyr.

Kernel: the clump defaults to the Thomas & Couchman (1992) gradient. Measured (seed 0, no damping,
20 Gyr): with it the clump settles to a pressure-supported equilibrium with r_half = 5.0 kpc that
changes by 0.1 % over the next Gyr; with the plain M4 gradient, which vanishes as q -> 0, SPH
pressure cannot balance softened gravity (both forces are linear in r inside h, and gravity's
coefficient is larger), so the clump keeps collapsing (r_half 0.6 kpc after 20 Gyr, -23 % over
the next Gyr). The full tier of clump_stability shows both. Units: Mpc, 1e10 Msun, km/s (time
unit 977.8 Gyr).
"""

import sys
from dataclasses import dataclass

import numpy as np

from spf.gravity.softening import SOFTENING_KERNELS
from spf.kernels import KERNELS
from spf.particles import Box, Particles
from spf.physics import Damping, Gravity, GroupMotion, GroupRepulsion, Hydro
from spf.symmetrisation import SYMMETRISATIONS
from spf.units import (MPC_1E10MSUN_KMS, SOLAR_MASS_G, YEAR_S,
                       internal_energy_from_temperature)

from ..common import checks
from ..common.cost import Cost
from ..common.parameters import parameter

NAME = "clump_relax"
DESCRIPTION = "the paper's 100-particle 2e11 Msun 1e4 K gas clump relaxed in isolation (cached)"
CACHE_VERSION = 1

UNITS = MPC_1E10MSUN_KMS
GYR = 1e9 * YEAR_S / UNITS.time_s  # one Gyr in code time units
KPC = 1e-3  # code length unit is the Mpc
RELAXED_KINETIC_FRACTION = 0.01  # at rest: kinetic energy below 1 % of |potential energy|
CONTRACTION_LIMIT = 1.0  # r_half(end)/r_half(start): a dissipative collapse from rest contracts


@dataclass(frozen=True)
class Params:
    n_particles: int = parameter(100, "clump particles", units="particles", minimum=2)
    mass_msun: float = parameter(2e11, "clump mass", units="Msun", above=0.0)
    temperature_k: float = parameter(1e4, "clump temperature (held fixed while it relaxes)",
                                     units="K", above=0.0)
    mu: float = parameter(0.59, "mean molecular weight", units="m_u", above=0.0)
    # initial placement radius = the softening length (paper sec. 4)
    radius_kpc: float = parameter(72.0, "radius of the sphere the particles start in",
                                  units="kpc", above=0.0)
    softening_kpc: float = parameter(72.0, "gravitational softening length (Plummer-equivalent)",
                                     units="kpc", above=0.0)
    # compact, Newtonian beyond 2.8 eps (hydra's is compact too)
    softening_kernel: str = parameter("spline", "softening law", choices=SOFTENING_KERNELS)
    h_min_kpc: float = parameter(36.0, "smallest smoothing length", units="kpc", minimum=0.0)
    n_sph: int = parameter(52, "neighbours within 2h (N_SPH), counting the particle itself",
                           units="particles", minimum=2)
    symmetrisation: str = parameter("arithmetic", "force symmetrisation of the SPH pair terms",
                                    choices=SYMMETRISATIONS)
    # see module docstring: M4 has no equilibrium clump
    kernel: str = parameter("cubic_spline_tc92", "SPH kernel", choices=KERNELS)
    seed: int = parameter(0, "random seed of the initial positions", minimum=0)
    # 0 = no damping (the paper mentions none)
    damping_time_gyr: float = parameter(0.0, "velocity damping time (0: none)", units="Gyr",
                                        minimum=0.0)
    # the collapse settles in ~10 Gyr (measured, seed 0)
    relax_time_gyr: float = parameter(20.0, "relaxation time", units="Gyr", above=0.0)
    # > 0: set 6's short-range repulsion of this range (spf.repulsion)
    repulsion_kpc: float = parameter(0.0, "range of set 6's short-range repulsion (0: none)",
                                     units="kpc", minimum=0.0)
    # resolve the ~1 Gyr/rad dynamics of the softened core (50 steps/Gyr)
    dt_max_gyr: float = parameter(0.02, "largest time step", units="Gyr", above=0.0)
    output_times: tuple = parameter((), "extra snapshot times", units="code time", minimum=0.0)

    @property
    def t_end(self):
        return self.relax_time_gyr * GYR


def parameter_problems(p):
    if p.n_sph > p.n_particles:
        return [f"n_sph = {p.n_sph} exceeds n_particles = {p.n_particles}: an isolated "
                f"clump cannot give a particle more neighbours than it has particles; valid: "
                f"n_sph <= {p.n_particles}"]
    return []


def cost(p):
    """Particles: n_particles. Steps: t_end / dt_max (the cold clump's Courant and acceleration
    limits are longer; measured 1000 steps at the default, estimated 1000)."""
    return Cost(p.n_particles, p.t_end / (p.dt_max_gyr * GYR))


def box(p):
    return Box(None, periodic=False)


def clump_particles(p, group=0, ids_start=0):
    """The unrelaxed clump: n particles uniform at random in a sphere, at rest, at T."""
    rng = np.random.default_rng(p.seed)
    n = p.n_particles
    direction = rng.standard_normal((n, 3))
    direction /= np.linalg.norm(direction, axis=1)[:, None]
    radius = p.radius_kpc * KPC * rng.random(n) ** (1.0 / 3.0)
    position = direction * radius[:, None]
    mass = np.full(n, p.mass_msun * SOLAR_MASS_G / UNITS.mass_g / n)
    u = internal_energy_from_temperature(p.temperature_k, p.mu) / UNITS.specific_energy_erg_g
    return Particles(position, np.zeros((n, 3)), mass, np.full(n, u),
                     ids=np.arange(ids_start, ids_start + n), group=np.full(n, group, np.int32),
                     group_names={group: "clump"})


def initial_conditions(p):
    return clump_particles(p), box(p), UNITS


def gravity(p):
    return Gravity(softening=p.softening_kpc * KPC, method="direct",
                   softening_kernel=p.softening_kernel, G=UNITS.gravitational_constant)


def hydro(p, adiabatic):
    return Hydro(symmetrisation=p.symmetrisation, kernel=p.kernel, n_sph=p.n_sph,
                 h_min=p.h_min_kpc * KPC, adiabatic=adiabatic)


def repulsion(repulsion_kpc, group=0):
    """Set 6's short-range repulsion within the clump, if switched on (else an empty list)."""
    if repulsion_kpc <= 0.0:
        return []
    return [GroupRepulsion(group, repulsion_kpc * KPC, G=UNITS.gravitational_constant)]


def physics(p):
    damping = [Damping(p.damping_time_gyr * GYR)] if p.damping_time_gyr > 0.0 else []
    return [hydro(p, adiabatic=False), gravity(p), *repulsion(p.repulsion_kpc), *damping,
            GroupMotion(0, name="clump")]


TIERS = {"quick": {}, "full": {}}  # a utility scene: its end state is checked by clump_stability


def run_options(p):
    return {"dt_max": p.dt_max_gyr * GYR}


def reference(p, t):
    return None


def energies(particles, p):
    """(kinetic, thermal, potential) in code units, the potential softened as in the run."""
    from spf.gravity import accelerations

    g = gravity(p)
    _, potential = accelerations(particles.position, particles.mass, g.softening,
                                 softening_kernel=g.softening_kernel, G=g.G,
                                 return_potential=True)
    v = particles.velocity - np.average(particles.velocity, axis=0, weights=particles.mass)
    kinetic = 0.5 * np.sum(particles.mass * np.einsum("ij,ij->i", v, v))
    thermal = np.sum(particles.mass * particles.internal_energy)
    return kinetic, thermal, 0.5 * np.sum(particles.mass * potential)


def metrics(result, p):
    kinetic, thermal, potential = energies(result.particles, p)
    motion = result.records["clump"]
    return [
        checks.upper_bound("kinetic / |potential| energy at end", kinetic / abs(potential),
                           RELAXED_KINETIC_FRACTION, "fraction", "a relaxed clump is at rest"),
        checks.upper_bound("total energy (bound if < 0)", (kinetic + thermal + potential),
                           0.0, "1e10 Msun (km/s)^2", "self-gravitating clump is bound"),
        checks.upper_bound("half-mass radius at end / at start",
                           motion["half_mass_radius"][-1] / motion["half_mass_radius"][0],
                           CONTRACTION_LIMIT, "",
                           "released at rest, bound, losing energy to viscosity and never "
                           "heated (u fixed): the clump ends more compact than it started"),
        checks.info("half-mass radius at end", motion["half_mass_radius"][-1] / KPC, "kpc",
                    "recorded for the report (paper: R ~ 70 kpc, sec. 4)"),
    ]


def relaxed_clump(progress=None, **overrides):
    """The relaxed clump (centre of mass at the origin, at rest), cached: (particles, hit)."""
    from ..common.cache import cached_end_state

    particles, _, hit = cached_end_state(sys.modules[__name__], overrides, progress)
    centre = np.average(particles.position, axis=0, weights=particles.mass)
    particles.position -= centre
    particles.velocity[:] = 0.0
    return particles, hit
